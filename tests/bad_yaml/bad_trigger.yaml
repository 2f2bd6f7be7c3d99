# expect: 5:14 trigger: give either periodic_hz or on_message, not both
components:
  - name: c
    component: example_counter
    trigger: {periodic_hz: 10, on_message: in}
