collision_guard: {vehicle: "", horizon: 3.0, ego_radius: 1.1, ego_length: 4.6, margin: 0.3, brake_decel: 4.0, recover_accel: 1.0, max_input_age: 0.5, use_costmap: true}
