# expect: 2:27 watchdog.exit_grace_ms must be in [100, 1500]
watchdog: {exit_grace_ms: 5000}
components:
  - {name: c, component: example_counter}
