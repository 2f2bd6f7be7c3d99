# expect: 6:18 parameter 'increment' = 5000 is out of range [-1000, 1000]
components:
  - name: counter
    component: example_counter
    params:
      increment: 5000
