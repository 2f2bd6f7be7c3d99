# An Ackermann passenger car like the paper's CoCar (Audi Q5 class, Sec. III-A):
# reference point = centre of the rear axle, OxTS-class GNSS/INS, five 4-layer LiDARs
# (Ibeo Lux class: about 110 deg horizontal field of view, 0.25 deg steps, about 200 m).
name: cocar
description: Ackermann passenger car (CoCar, Audi Q5 class)
dimensions: {length: 4.63, width: 1.89, height: 1.66, wheelbase: 2.81, front_overhang: 0.92, rear_overhang: 0.90}
reference_point: rear_axle_center
steering: {kind: front_ackermann, max_angle_deg: 33, max_rate_deg_s: 40, time_constant_s: 0.12}
limits: {max_speed: 16.7, max_reverse_speed: 2.0, max_acceleration: 2.5, max_deceleration: 6.0, max_jerk: 5.0}
actuator_delay_s: 0.10
sensors:
  - {name: gnss, type: gnss_ins, pose: {x: 1.4, y: 0.0, z: 1.70}, rate_hz: 10, noise_m: 0.02}
  - {name: imu, type: imu, pose: {x: 1.4, y: 0.0, z: 0.50}, rate_hz: 100, noise: 0.01}
  - {name: lidar_front, type: lidar, pose: {x: 3.70, y: 0.0, z: 0.45, yaw_deg: 0},
     layers: 4, vertical_fov_deg: [-1.6, 1.6], horizontal_fov_deg: 110, resolution_deg: 0.25, range_m: 200, rate_hz: 12.5, noise_m: 0.04}
  - {name: lidar_front_left, type: lidar, pose: {x: 3.40, y: 0.85, z: 0.45, yaw_deg: 60},
     layers: 4, vertical_fov_deg: [-1.6, 1.6], horizontal_fov_deg: 110, resolution_deg: 0.25, range_m: 200, rate_hz: 12.5, noise_m: 0.04}
  - {name: lidar_front_right, type: lidar, pose: {x: 3.40, y: -0.85, z: 0.45, yaw_deg: -60},
     layers: 4, vertical_fov_deg: [-1.6, 1.6], horizontal_fov_deg: 110, resolution_deg: 0.25, range_m: 200, rate_hz: 12.5, noise_m: 0.04}
  - {name: lidar_rear_left, type: lidar, pose: {x: -0.80, y: 0.85, z: 0.50, yaw_deg: 150},
     layers: 4, vertical_fov_deg: [-1.6, 1.6], horizontal_fov_deg: 110, resolution_deg: 0.25, range_m: 200, rate_hz: 12.5, noise_m: 0.04}
  - {name: lidar_rear_right, type: lidar, pose: {x: -0.80, y: -0.85, z: 0.50, yaw_deg: -150},
     layers: 4, vertical_fov_deg: [-1.6, 1.6], horizontal_fov_deg: 110, resolution_deg: 0.25, range_m: 200, rate_hz: 12.5, noise_m: 0.04}
