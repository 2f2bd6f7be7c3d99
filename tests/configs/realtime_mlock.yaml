# Locked memory (used by test_cli: refused with a clear error without the privilege).
clock: system
scheduler:
  mode: realtime
  realtime: {lock_memory: true}
components:
  - {name: counter, component: example_counter, remap: {out: count}}
