# A component whose fault policy stops the pipeline (used by test_cli).
components:
  - name: thrower
    component: example_thrower
    params: {fail_after: 5}
    on_error: {policy: stop}
  - {name: counter, component: example_counter, remap: {out: count}}
