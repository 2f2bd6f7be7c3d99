# expect: 5:28 periodic_hz must be > 0
components:
  - name: c
    component: example_counter
    trigger: {periodic_hz: -3}
