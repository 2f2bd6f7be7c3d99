# Integration tests: plugins, CLI, determinism, shipped configs, bad-YAML corpus, SDK.
set(ONESTACK_BAD_PLUGIN_DIR ${CMAKE_BINARY_DIR}/tests/plugins_bad)
onestack_add_plugin(bad_abi SOURCES plugins_bad/bad_abi.cpp OUTPUT_DIRECTORY ${ONESTACK_BAD_PLUGIN_DIR})
onestack_add_plugin(bad_version SOURCES plugins_bad/bad_version.cpp OUTPUT_DIRECTORY ${ONESTACK_BAD_PLUGIN_DIR})

add_library(onestack_test_support INTERFACE)
target_include_directories(onestack_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_compile_definitions(onestack_test_support INTERFACE
  ONESTACK_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  ONESTACK_PLUGIN_DIR="${ONESTACK_PLUGIN_OUTPUT_DIR}"
  ONESTACK_BAD_PLUGIN_DIR="${ONESTACK_BAD_PLUGIN_DIR}"
  ONESTACK_BINARY="$<TARGET_FILE:onestack>")
target_link_libraries(onestack_test_support INTERFACE Catch2::Catch2 onestack::interfaces onestack::scenario onestack_example_msgs nlohmann_json::nlohmann_json)

add_executable(onestack_integration_tests
  support/catch_main.cpp
  test_plugins.cpp
  test_determinism.cpp
  test_cli.cpp
  test_configs.cpp
  test_bad_yaml.cpp
  test_map_cli.cpp
  test_lidar_cli.cpp
  test_scenarios.cpp
  test_recording.cpp
  test_live_view.cpp
  test_guards.cpp
  test_mission_control.cpp
  test_maneuver.cpp)
target_link_libraries(onestack_integration_tests PRIVATE onestack_test_support onestack::dds onestack::mcap)
find_program(NODE_EXECUTABLE NAMES node nodejs)
if(NOT NODE_EXECUTABLE)
  set(NODE_EXECUTABLE "")  # the live-view test then fails and says why
endif()
target_compile_definitions(onestack_integration_tests PRIVATE ONESTACK_NODE="${NODE_EXECUTABLE}"
  ONESTACK_NODE_MODULES="${CMAKE_SOURCE_DIR}/tests/dds/wire/node_modules")
add_dependencies(onestack_integration_tests onestack example_plugins example_stages bad_abi bad_version
  sim_embedded lanelet2_loader ekf_gnss_odom constant_velocity_prediction route_mission route_area trait_maneuver centerline_planner
  collision_guard constraint_guards pso_planner pure_pursuit trajectory_controller lidar_perception mcap_recorder foxglove_ws)
# The whole scenario suite runs inside one of these (about 6.5 min on 2 cores with the
# LiDAR stack): above the presets' 300 s default.
catch_discover_tests(onestack_integration_tests PROPERTIES TIMEOUT 1500)

# The operator page in headless Chromium (Debian's chromium, driven by the npm playwright-core)
# against a running closed loop. Serial: it measures how soon a fault shows on the page.
find_program(CHROMIUM_EXECUTABLE NAMES chromium chromium-browser)
if(NOT CHROMIUM_EXECUTABLE)
  set(CHROMIUM_EXECUTABLE "")  # the test then fails and says why
endif()
add_executable(onestack_operator_page_tests support/catch_main.cpp test_operator_page.cpp)
target_link_libraries(onestack_operator_page_tests PRIVATE onestack_test_support)
target_compile_definitions(onestack_operator_page_tests PRIVATE ONESTACK_NODE="${NODE_EXECUTABLE}"
  ONESTACK_CHROMIUM="${CHROMIUM_EXECUTABLE}" ONESTACK_NODE_MODULES="${CMAKE_SOURCE_DIR}/tests/dds/wire/node_modules")
add_dependencies(onestack_operator_page_tests onestack example_plugins sim_embedded lanelet2_loader ekf_gnss_odom
  constant_velocity_prediction route_mission route_area centerline_planner collision_guard pure_pursuit foxglove_ws)
catch_discover_tests(onestack_operator_page_tests PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)

# A recorded scenario run decoded as Foxglove does: @mcap/core and @foxglove/rosmsg2-serialization
# (tests/mcap/decode_trip.js); every channel of scenario run --record, every message.
file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/record_trip.sh
  CONTENT "#!/bin/sh\n# exit 1 of scenario run is a failed check of the judge, not of the recording\n\"$<TARGET_FILE:onestack>\" scenario run \"${CMAKE_SOURCE_DIR}/configs/scenarios/slower_lead.yaml\" --vehicle cocar --record --out \"$1\" >/dev/null\n[ $? -le 1 ] && [ -f \"$1/slower_lead/cocar/trip.mcap\" ]\n"
  FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
onestack_add_node_check(recorded_run_decoded_as_foxglove_does SAMPLES ${CMAKE_CURRENT_BINARY_DIR}/record_trip.sh
  SCRIPT ${CMAKE_SOURCE_DIR}/tests/mcap/decode_trip.js
  ARGS /sensors/lidar_0 /sensors/lidar_4 /tf_static /localization/pose /localization/odometry /tf /vehicle/state /mission/request
       /map/info /perception/objects /perception/costmap /prediction/objects /mission/route /mission/status
       /maneuver/driving_area /planning/trajectory /guards/trajectory /control/command)

# The DDS edge across processes (the stack and the tools on loopback).
add_executable(onestack_ros2_node_probe support/ros2_node_probe.cpp)
target_link_libraries(onestack_ros2_node_probe PRIVATE onestack::dds)
add_executable(onestack_dds_edge_tests support/catch_main.cpp test_dds_edge.cpp)
target_link_libraries(onestack_dds_edge_tests PRIVATE onestack_test_support onestack::dds)
target_compile_definitions(onestack_dds_edge_tests PRIVATE ROS2_NODE_PROBE="$<TARGET_FILE:onestack_ros2_node_probe>")
add_dependencies(onestack_dds_edge_tests onestack onestack_ros2_node_probe dds_bridge sim_embedded lanelet2_loader ekf_gnss_odom lidar_perception
  constant_velocity_prediction route_mission route_area centerline_planner collision_guard pure_pursuit trajectory_controller)
catch_discover_tests(onestack_dds_edge_tests PROPERTIES TIMEOUT 900)

# Missions over MQTT: the stack, a mosquitto broker on loopback and this test as the client.
find_program(MOSQUITTO_EXECUTABLE NAMES mosquitto PATHS /usr/sbin /usr/local/sbin)
if(NOT MOSQUITTO_EXECUTABLE)
  set(MOSQUITTO_EXECUTABLE "")  # the test then fails and says why
endif()
find_package(PkgConfig REQUIRED)
pkg_check_modules(MOSQUITTO_CLIENT REQUIRED IMPORTED_TARGET libmosquitto)
add_executable(onestack_mqtt_tests support/catch_main.cpp test_mqtt_mission.cpp)
target_link_libraries(onestack_mqtt_tests PRIVATE onestack_test_support PkgConfig::MOSQUITTO_CLIENT)
target_compile_definitions(onestack_mqtt_tests PRIVATE ONESTACK_MOSQUITTO="${MOSQUITTO_EXECUTABLE}")
add_dependencies(onestack_mqtt_tests onestack mqtt_mission sim_embedded lanelet2_loader ekf_gnss_odom lidar_perception
  constant_velocity_prediction route_mission route_area centerline_planner collision_guard pure_pursuit)
catch_discover_tests(onestack_mqtt_tests PROPERTIES TIMEOUT 600)

# The partner SDK: install to a scratch prefix, build the template plugin out of tree, load it.
add_test(NAME sdk_template_builds_out_of_tree
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR} -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
          -DWORK_DIR=${CMAKE_BINARY_DIR}/sdk_test -P ${CMAKE_CURRENT_SOURCE_DIR}/sdk_test.cmake)
set_tests_properties(sdk_template_builds_out_of_tree PROPERTIES TIMEOUT 600)

# Replays the loader's fuzz corpus (tests/fuzz/osm_corpus) as a regression test.
add_executable(onestack_fuzz_replay_osm fuzz/fuzz_osm_loader.cpp)
target_compile_definitions(onestack_fuzz_replay_osm PRIVATE ONESTACK_FUZZ_REPLAY)
target_link_libraries(onestack_fuzz_replay_osm PRIVATE onestack::map)
add_test(NAME osm_loader_fuzz_corpus COMMAND onestack_fuzz_replay_osm ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/osm_corpus)
# The same for the CommonRoad import (tests/fuzz/commonroad_corpus).
add_executable(onestack_fuzz_replay_commonroad fuzz/fuzz_commonroad.cpp)
target_compile_definitions(onestack_fuzz_replay_commonroad PRIVATE ONESTACK_FUZZ_REPLAY)
target_link_libraries(onestack_fuzz_replay_commonroad PRIVATE onestack::map onestack::scenario)
add_test(NAME commonroad_import_fuzz_corpus COMMAND onestack_fuzz_replay_commonroad ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/commonroad_corpus)

# The closed loop's per-component heap allocations in its steady state (docs/performance.md).
# Own executable: it replaces the global operator new.
add_executable(onestack_alloc_tests support/catch_main.cpp test_closed_loop_alloc.cpp)
target_link_libraries(onestack_alloc_tests PRIVATE onestack_test_support onestack::vehicles)
set_target_properties(onestack_alloc_tests PROPERTIES ENABLE_EXPORTS ON)  # names in ONESTACK_ALLOC_TRACE stacks
add_dependencies(onestack_alloc_tests sim_embedded lanelet2_loader ekf_gnss_odom constant_velocity_prediction route_mission
  route_area centerline_planner collision_guard pure_pursuit lidar_perception)
catch_discover_tests(onestack_alloc_tests PROPERTIES TIMEOUT 600)

# Every Catch2 test name must survive CMake's list splitting (cmake/check_test_names.cmake).
add_test(NAME test_names_have_no_semicolons
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -P ${CMAKE_SOURCE_DIR}/cmake/check_test_names.cmake)
