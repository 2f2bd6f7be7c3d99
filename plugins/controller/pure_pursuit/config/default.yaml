pure_pursuit: {vehicle: "", lookahead_time: 0.9, min_lookahead: 3.0, speed_gain: 0.8, delay: -1, max_accel: 2.0, max_decel: 5.0, max_jerk: 2.5}
