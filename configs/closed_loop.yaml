# The closed loop on the embedded simulator: map, simulator, the first stage plugins.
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
  - {name: sim_gnss_imu, component: sim_gnss_imu, params: {scenario: scenarios/lane_follow_curve.yaml, vehicle: ../vehicles/cocar.yaml}}
  - {name: mission_request, component: sim_mission_request, params: {scenario: scenarios/lane_follow_curve.yaml}}
  # the driving stack: one line per stage
  - {name: localization, component: ekf_gnss_odom, params: {vehicle: ../vehicles/cocar.yaml}}
  - {name: perception, component: ground_truth_perception}
  - {name: prediction, component: constant_velocity_prediction}
  - {name: mission, component: route_mission}
  - {name: maneuver, component: route_area}
  - {name: planner, component: centerline_planner, params: {vehicle: ../vehicles/cocar.yaml}}
  - {name: guard, component: collision_guard}
  - {name: controller, component: pure_pursuit, params: {vehicle: ../vehicles/cocar.yaml}, priority: 10}
  - {name: judge, component: sim_judge, params: {scenario: scenarios/lane_follow_curve.yaml, vehicle: ../vehicles/cocar.yaml, report_dir: ../scenario-reports/manual}}
