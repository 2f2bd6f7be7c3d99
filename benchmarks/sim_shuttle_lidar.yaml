# Simulation-speed benchmark: the closed loop plus six 16-layer LiDARs on the shuttle (~170k rays a frame).
# build/release/bin/onestack run benchmarks/sim_shuttle_lidar.yaml --duration 60 --json
pipeline: closed_loop
clock: simulated
scheduler: {mode: deterministic}
log_level: warn
diagnostics: {rate_hz: 1}
components:
  - {name: map, component: lanelet2_map_loader, params: {file: ../configs/maps/town_right.osm}}
  # simulator
  - {name: sim_vehicle, component: sim_vehicle, params: {scenario: ../configs/scenarios/parked_car_block.yaml, vehicle: ../vehicles/ez10_shuttle.yaml}}
  - {name: sim_world, component: sim_world, params: {scenario: ../configs/scenarios/parked_car_block.yaml}}
  - {name: sim_lidar, component: sim_lidar, params: {scenario: ../configs/scenarios/parked_car_block.yaml, vehicle: ../vehicles/ez10_shuttle.yaml}}
  - {name: sim_gnss_imu, component: sim_gnss_imu, params: {scenario: ../configs/scenarios/parked_car_block.yaml, vehicle: ../vehicles/ez10_shuttle.yaml}}
  - {name: mission_request, component: sim_mission_request, params: {scenario: ../configs/scenarios/parked_car_block.yaml}}
  # the driving stack: one line per stage
  - {name: localization, component: ekf_gnss_odom, params: {vehicle: ../vehicles/ez10_shuttle.yaml}}
  - {name: perception, component: lidar_perception, params: {vehicle: ../vehicles/ez10_shuttle.yaml, lidar_count: 6}}
  - {name: prediction, component: constant_velocity_prediction}
  - {name: mission, component: route_mission}
  - {name: maneuver, component: route_area}
  - {name: planner, component: centerline_planner, params: {vehicle: ../vehicles/ez10_shuttle.yaml}}
  - {name: guard, component: collision_guard, params: {vehicle: ../vehicles/ez10_shuttle.yaml}}
  - {name: controller, component: pure_pursuit, params: {vehicle: ../vehicles/ez10_shuttle.yaml}, priority: 10}
  - {name: judge, component: sim_judge, params: {scenario: ../configs/scenarios/parked_car_block.yaml, vehicle: ../vehicles/ez10_shuttle.yaml, report_dir: ""}}
