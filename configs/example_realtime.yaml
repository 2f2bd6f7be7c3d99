# The same stage chain on the realtime scheduler and the system clock, as on a vehicle.
# `onestack run configs/example_realtime.yaml` runs until Ctrl-C.
pipeline: example_realtime
clock: system
scheduler: {mode: realtime, threads: 2, spin_us: 50}
log_level: info
diagnostics: {rate_hz: 1}
components:
  - {name: localization, component: example_pose_source}
  - {name: planner, component: example_line_planner, priority: 3}
  - {name: speed_guard, component: example_speed_cap_guard, priority: 5}
  - name: controller
    component: example_echo_controller
    priority: 10
    on_error: {policy: restart, backoff_ms: 50, max_restarts: 100}
