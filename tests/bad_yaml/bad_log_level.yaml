# expect: 5:16 log_level: 'loud' is not one of trace
components:
  - name: c
    component: example_counter
    log_level: loud
