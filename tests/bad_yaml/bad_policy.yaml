# expect: 5:24 on_error.policy: 'retry' is not one of restart, disable, stop
components:
  - name: c
    component: example_counter
    on_error: {policy: retry}
