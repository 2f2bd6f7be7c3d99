# expect: 4:5 deadline_ms (1500.000000) exceeds hung_ms (1000.000000)
watchdog: {hung_ms: 1000}
components:
  - name: c
    component: example_counter
    deadline_ms: 1500
