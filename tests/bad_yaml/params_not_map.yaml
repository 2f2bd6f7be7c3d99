# expect: 5:13 'params' must be a map of parameter names to values
components:
  - name: c
    component: example_counter
    params: [1, 2]
