# expect: 5:47 max_restarts: '2.5' is not a 32-bit integer
components:
  - name: c
    component: example_counter
    on_error: {policy: restart, max_restarts: 2.5}
