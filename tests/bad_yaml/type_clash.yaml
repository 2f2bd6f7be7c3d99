# expect: 4:5 topic 'numbers': component 'labels' port 'in' uses onestack.examples.Label
components:
  - {name: c, component: example_counter, remap: {out: numbers}}
  - name: labels
    component: example_label_sink
    remap: {in: numbers}
