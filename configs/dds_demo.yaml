# The closed loop in real time with the DDS edge: the stack idles until a mission comes in
# over DDS, and external tools watch and command it from other processes:
#   onestack run configs/dds_demo.yaml            (this pipeline, until Ctrl-C)
#   onestack topics | onestack monitor | onestack echo localization/pose
#   onestack send mission --id demo --goal 150,118.25
#   onestack send pause | resume | stop
# The DDS domain is $ROS_DOMAIN_ID (default 0); traffic stays on this host.
pipeline: dds_demo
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
  - name: dds
    component: dds_bridge
    params:
      vehicle: ../vehicles/cocar.yaml    # LiDAR mounts on rt/tf_static (base_link -> lidar_<i>)
      command_sources: [onestack-cli]    # whose mission requests and operator commands are obeyed
      outbound:
        - map                          # onestack_msgs/MapInfo on rt/map/info (latched)
        - localization/pose            # geometry_msgs/PoseStamped, nav_msgs/Odometry (localization/odometry), tf map -> base_link
        - vehicle/state
        - perception/objects
        - prediction/objects
        - mission/status               # reliable, transient_local (latched)
        - mission/route
        - maneuver/driving_area
        - planning/trajectory
        - guards/trajectory
        - control/command
        - diagnostics/summary          # diagnostic_msgs/DiagnosticArray
      inbound:
        - mission/request
        - operator/command
