# The closed loop in real time taking its missions over MQTT (docs/mission.md): the stack
# idles until a JSON request arrives on onestack/mission/request and reports every status
# on onestack/mission/status. With a broker on this host (mosquitto -p 1883 -v):
#   onestack run configs/mqtt_demo.yaml
#   mosquitto_sub -t onestack/mission/status
#   mosquitto_pub -q 1 -t onestack/mission/request -m '{"mission_id": "demo", "goals": [{"x": 150, "y": 118.25}]}'
pipeline: mqtt_demo
clock: system
scheduler: {mode: realtime, threads: 2}
log_level: warn
diagnostics: {rate_hz: 1}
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
  - {name: missions, component: mqtt_mission, params: {host: 127.0.0.1, port: 1883}}
