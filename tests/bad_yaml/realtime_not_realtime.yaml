# expect: 2:56 scheduler.realtime settings apply to the realtime scheduler only
scheduler: {mode: deterministic, threads: 1, realtime: {fifo_priority: 10}}
components:
  - {name: c, component: example_counter}
