# expect: 5:30 parameter 'seed': 'abc' is not a valid integer
components:
  - name: counter
    component: example_counter
    params: {start: 0, seed: abc}
