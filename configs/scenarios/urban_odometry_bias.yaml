scenario: urban_odometry_bias
description: "narrow street and junctions with wheel odometry 3 % fast and a 0.01 rad/s gyro bias"
map: ../maps/urban_right.osm
rules: de
vehicles: [cocar, ez10_shuttle]
duration_s: 60
seed: 47
ego: {start: {x: -98.5, y: 18, yaw_deg: 90}, goals: [{x: -98.5, y: 200}]}
actors:
  - {id: p0, type: parked_car, start: {x: -95.75, y: 26, yaw_deg: 90}, length: 4.5, width: 1.8}
  - {id: p1, type: parked_car, start: {x: -104.25, y: 35, yaw_deg: 90}, length: 4.5, width: 1.8}
  - {id: p2, type: parked_car, start: {x: -95.75, y: 44, yaw_deg: 90}, length: 4.5, width: 1.8}
sensors: {odometry_speed_scale: 1.03, odometry_yaw_rate_bias: 0.01, gnss_outages_s: [10, 14]}
expect: {min_score: 0.6, must_complete: true}
