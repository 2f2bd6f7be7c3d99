# expect: 3:5 remap names port 'output', which it does not have (ports: out)
components:
  - name: c
    component: example_counter
    remap: {output: x}
