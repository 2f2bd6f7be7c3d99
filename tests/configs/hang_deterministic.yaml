# The same in simulated time: the hung step runs on the scheduler's own thread.
watchdog: {exit_grace_ms: 1000}
components:
  - {name: stuck, component: example_hang, params: {hang_at: 3}, hung_ms: 300, remap: {out: stuck/count}}
  - {name: counter, component: example_counter, remap: {out: count}}
