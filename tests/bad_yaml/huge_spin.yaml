# expect: 5:12 scheduler.spin_us must be in [0, 1000000] (microseconds)
clock: system
scheduler:
  mode: realtime
  spin_us: 5e7
components:
  - {name: c, component: example_counter}
