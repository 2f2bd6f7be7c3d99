# Real-time settings (used by test_cli: refused with a clear error without the privilege).
clock: system
scheduler:
  mode: realtime
  realtime: {fifo_priority: 20}
components:
  - {name: counter, component: example_counter, remap: {out: count}}
