ekf_gnss_odom: {vehicle: "", process_pos_std: 0.05, process_yaw_std: 0.02, process_speed_std: 0.5, odometry_speed_std: 0.05, max_gnss_gap: 1.0}
