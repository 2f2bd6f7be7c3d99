input_guard: {vehicle: "", max_input_age: 0.5, max_offset: 5.0, brake_decel: 4.0, brake_jerk: 4.0, recover_accel: 1.0, recover_jerk: 2.0, max_trajectory_age: 0.25}
area_guard: {vehicle: "", horizon: 3.0, tolerance: 0.2, max_input_age: 1.0, brake_decel: 4.0, brake_jerk: 4.0, recover_accel: 1.0, recover_jerk: 2.0, max_trajectory_age: 0.25}
limits_guard: {vehicle: "", horizon: 3.0, max_lateral_acceleration: 4.0, tolerance: 0.1, rate_window: 2.0, brake_decel: 4.0, brake_jerk: 4.0, recover_accel: 1.0, recover_jerk: 2.0, max_trajectory_age: 0.25}
