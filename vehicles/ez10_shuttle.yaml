# A dual-axle-steering shuttle like the EasyMile EZ10 Gen2 of the FZI shuttles (Sec. III-B):
# reference point = centre between the axles, both axles steer (opposite phase), a low
# steering-rate limit and a low top speed, six 16-layer LiDARs around the body.
name: ez10_shuttle
description: dual-axle-steering shuttle (EasyMile EZ10 class)
dimensions: {length: 4.02, width: 2.00, height: 2.75, wheelbase: 2.80, front_overhang: 0.61, rear_overhang: 0.61}
reference_point: axles_center
steering: {kind: dual_axle, max_angle_deg: 18, max_rate_deg_s: 8, time_constant_s: 0.25}
limits: {max_speed: 5.6, max_reverse_speed: 1.0, max_acceleration: 1.0, max_deceleration: 3.0, max_jerk: 2.0}
actuator_delay_s: 0.20
sensors:
  - {name: gnss, type: gnss_ins, pose: {x: 0.0, y: 0.0, z: 2.80}, rate_hz: 10, noise_m: 0.02}
  - {name: imu, type: imu, pose: {x: 0.0, y: 0.0, z: 1.00}, rate_hz: 100, noise: 0.01}
  - {name: lidar_front, type: lidar, pose: {x: 2.05, y: 0.0, z: 0.90, yaw_deg: 0},
     layers: 16, vertical_fov_deg: [-15, 15], horizontal_fov_deg: 360, resolution_deg: 0.2, range_m: 100, rate_hz: 10, noise_m: 0.03}
  - {name: lidar_rear, type: lidar, pose: {x: -2.05, y: 0.0, z: 0.90, yaw_deg: 180},
     layers: 16, vertical_fov_deg: [-15, 15], horizontal_fov_deg: 360, resolution_deg: 0.2, range_m: 100, rate_hz: 10, noise_m: 0.03}
  - {name: lidar_front_left, type: lidar, pose: {x: 1.90, y: 1.00, z: 2.60, yaw_deg: 45},
     layers: 16, vertical_fov_deg: [-15, 15], horizontal_fov_deg: 360, resolution_deg: 0.2, range_m: 100, rate_hz: 10, noise_m: 0.03}
  - {name: lidar_front_right, type: lidar, pose: {x: 1.90, y: -1.00, z: 2.60, yaw_deg: -45},
     layers: 16, vertical_fov_deg: [-15, 15], horizontal_fov_deg: 360, resolution_deg: 0.2, range_m: 100, rate_hz: 10, noise_m: 0.03}
  - {name: lidar_rear_left, type: lidar, pose: {x: -1.90, y: 1.00, z: 2.60, yaw_deg: 135},
     layers: 16, vertical_fov_deg: [-15, 15], horizontal_fov_deg: 360, resolution_deg: 0.2, range_m: 100, rate_hz: 10, noise_m: 0.03}
  - {name: lidar_rear_right, type: lidar, pose: {x: -1.90, y: -1.00, z: 2.60, yaw_deg: -135},
     layers: 16, vertical_fov_deg: [-15, 15], horizontal_fov_deg: 360, resolution_deg: 0.2, range_m: 100, rate_hz: 10, noise_m: 0.03}
