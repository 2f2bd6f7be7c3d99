# The closed loop in real time with the operator page: the stack idles until a mission comes
# from the page.
#   onestack run configs/operator_demo.yaml      (until Ctrl-C)
# then open the address it prints, "operator page: http://127.0.0.1:8765/#token=..." (the
# token lets the page command: pause, resume, stop, missions). Foxglove or Lichtblick connect
# to ws://127.0.0.1:8765 and see the same server's channels.
pipeline: operator_demo
clock: system
scheduler: {mode: realtime, threads: 2}
log_level: warn
# Four summaries a second: a fault shows on the page within a quarter second plus its refresh.
diagnostics: {rate_hz: 4}
components:
  - {name: map, component: lanelet2_map_loader, params: {file: maps/town_right.osm}}
  - {name: sim_vehicle, component: sim_vehicle, params: {scenario: scenarios/lane_follow_curve.yaml, vehicle: ../vehicles/cocar.yaml}}
  - {name: sim_world, component: sim_world, params: {scenario: scenarios/lane_follow_curve.yaml}}
  - {name: sim_lidar, component: sim_lidar, params: {scenario: scenarios/lane_follow_curve.yaml, vehicle: ../vehicles/cocar.yaml}}
  - {name: sim_gnss_imu, component: sim_gnss_imu, params: {scenario: scenarios/lane_follow_curve.yaml, vehicle: ../vehicles/cocar.yaml}}
  - {name: localization, component: ekf_gnss_odom, params: {vehicle: ../vehicles/cocar.yaml}}
  - {name: perception, component: lidar_perception, params: {vehicle: ../vehicles/cocar.yaml, lidar_count: 5}}
  - {name: prediction, component: constant_velocity_prediction}
  - {name: mission, component: route_mission}
  - {name: maneuver, component: route_area}
  - {name: planner, component: centerline_planner, params: {vehicle: ../vehicles/cocar.yaml}}
  - {name: guard, component: collision_guard, params: {vehicle: ../vehicles/cocar.yaml}}
  - {name: controller, component: pure_pursuit, params: {vehicle: ../vehicles/cocar.yaml}, priority: 10}
  - name: live
    component: foxglove_ws
    params:
      vehicle: ../vehicles/cocar.yaml       # the ego's footprint on the page
      commands: [operator/command, mission/request]   # the page's requests (this pipeline takes none over DDS)
      topics: [localization/pose, vehicle/state, perception/objects, planning/trajectory, guards/trajectory,
               maneuver/driving_area, mission/status, diagnostics/summary, map]   # CDR for Foxglove
