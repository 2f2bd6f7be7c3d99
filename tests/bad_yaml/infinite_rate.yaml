# expect: 5:28 periodic_hz must be finite and at most 10000
components:
  - name: c
    component: example_counter
    trigger: {periodic_hz: .inf}
