# expect: 6:40 scheduler.realtime.fifo_priority must be in [1, 99]
clock: system
scheduler:
  mode: realtime
  threads: 1
  realtime: {cpus: [0], fifo_priority: 120}
components:
  - {name: c, component: example_counter}
