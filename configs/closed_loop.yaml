# The closed loop on the embedded simulator: map, simulator (with ray-cast LiDARs), one line
# per stage. Perception is the LiDAR pipeline (lidar_perception); the simulator's
# ground-truth stand-in is the one-line swap: {name: perception, component: ground_truth_perception}.
# `onestack scenario run` fills in `scenario`, `vehicle` and the map `file` per run;
# run it by hand with: onestack run configs/closed_loop.yaml --duration 30
pipeline: closed_loop
clock: simulated
scheduler: {mode: deterministic}
log_level: warn
diagnostics: {rate_hz: 1}
components:
  - {name: map, component: lanelet2_map_loader, params: {file: maps/town_right.osm}}
  # simulator
  - {name: sim_vehicle, component: sim_vehicle, params: {scenario: scenarios/lane_follow_curve.yaml, vehicle: ../vehicles/cocar.yaml}}
  - {name: sim_world, component: sim_world, params: {scenario: scenarios/lane_follow_curve.yaml}}
  - {name: sim_lidar, component: sim_lidar, params: {scenario: scenarios/lane_follow_curve.yaml, vehicle: ../vehicles/cocar.yaml}}
  - {name: sim_gnss_imu, component: sim_gnss_imu, params: {scenario: scenarios/lane_follow_curve.yaml, vehicle: ../vehicles/cocar.yaml}}
  - {name: mission_request, component: sim_mission_request, params: {scenario: scenarios/lane_follow_curve.yaml}}
  # the driving stack: one line per stage
  - {name: localization, component: ekf_gnss_odom, params: {vehicle: ../vehicles/cocar.yaml}}
  - {name: perception, component: lidar_perception, params: {vehicle: ../vehicles/cocar.yaml, lidar_count: 5}}
  - {name: prediction, component: constant_velocity_prediction}
  - {name: mission, component: route_mission}
  - {name: maneuver, component: route_area}
  - {name: planner, component: centerline_planner, params: {vehicle: ../vehicles/cocar.yaml}}
  - {name: guard, component: collision_guard, params: {vehicle: ../vehicles/cocar.yaml}}
  - {name: controller, component: pure_pursuit, params: {vehicle: ../vehicles/cocar.yaml}, priority: 10}
  - {name: judge, component: sim_judge, params: {scenario: scenarios/lane_follow_curve.yaml, vehicle: ../vehicles/cocar.yaml, report_dir: ../scenario-reports/manual}}
