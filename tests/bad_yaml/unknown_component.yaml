# expect: 4:16 unknown component 'example_countr'
components:
  - name: counter
    component: example_countr
