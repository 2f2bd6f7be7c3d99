# Recorder benchmark (docs/performance.md, "Recorder"): the shuttle's closed loop with its six
# 16-layer LiDARs in real time (system clock, realtime scheduler), every trip topic recorded
# (drop mode: a message the recorder cannot keep up with is dropped and counted).
# build/release/bin/onestack run benchmarks/record_shuttle_realtime.yaml --duration 60 --json
pipeline: record_shuttle
clock: system
scheduler: {mode: realtime, threads: 2}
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
  - name: recorder
    component: mcap_recorder
    params:
      file: ../build/bench/shuttle_trip.mcap
      lidar_count: 6
      topics: [sensors/lidar/*, localization/pose, vehicle/state, mission/request, map, perception/objects,
               perception/costmap, prediction/objects, mission/route, mission/status, maneuver/driving_area,
               planning/trajectory, guards/trajectory, control/command]
