# Example pipeline: exercises the runtime with the example plugins (plugins/examples).
# Deterministic scheduler on simulated time: `onestack run configs/example_pipeline.yaml
# --duration 10` runs 10 simulated seconds as fast as the CPU allows, bit-identically.
pipeline: example
clock: simulated
scheduler: {mode: deterministic}
log_level: info
diagnostics: {rate_hz: 1}
topics:
  counter/value: {rate_hz: 10, timeout_ms: 500}
components:
  # Stage chain: pose -> planner -> guard -> controller, on the fixed topics.
  - name: localization
    component: example_pose_source
    params: {speed: 5.0}
  - name: planner
    component: example_line_planner     # swap the planner by editing this line
    params: {points: 60, spacing: 0.5, speed: 8.0}
  - name: speed_guard
    component: example_speed_cap_guard
    params: {max_speed: 6.0}
  - name: controller
    component: example_echo_controller
    priority: 10
  # Generic components: a counter feeding an on-message accumulator, and large loaned blobs.
  - name: counter
    component: example_counter
    trigger: {periodic_hz: 10}
    remap: {out: counter/value}
    params: {seed: 7, noise_std: 0.5}
  - name: accumulator
    component: example_accumulator
    remap: {in: counter/value, out: counter/total}
  - name: blobs
    component: example_blob_source
    remap: {out: blobs}
    params: {size: 1048576}
  - name: blob_check
    component: example_blob_sink
    remap: {in: blobs}
