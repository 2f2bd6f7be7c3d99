# A component that blocks in step() for ever (used by test_cli: the watchdog and Ctrl-C).
clock: system
scheduler: {mode: realtime, threads: 2}
watchdog: {exit_grace_ms: 1000}
components:
  - {name: stuck, component: example_hang, params: {hang_at: 3}, hung_ms: 300, remap: {out: stuck/count}}
  - {name: counter, component: example_counter, remap: {out: count}}
