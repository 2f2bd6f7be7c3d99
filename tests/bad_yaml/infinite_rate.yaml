# expect: 5:28 periodic_hz: '.inf' is not a finite number
components:
  - name: c
    component: example_counter
    trigger: {periodic_hz: .inf}
