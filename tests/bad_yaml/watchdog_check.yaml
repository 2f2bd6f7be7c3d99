# expect: 2:22 watchdog.check_ms must be in [1, 1000]
watchdog: {check_ms: 0}
components:
  - {name: c, component: example_counter}
