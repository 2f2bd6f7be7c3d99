onestack_add_plugin(sim_embedded
  SOURCES src/plugin.cpp src/sim_vehicle.cpp src/sim_world.cpp src/sim_sensors.cpp src/judge.cpp src/judge_metrics.cpp src/savgol.cpp src/raycast.cpp
    src/perception_eval.cpp
  LIBRARIES onestack::vehicles onestack::map onestack::scenario)

if(ONESTACK_BUILD_TESTS)
  add_executable(test_sim_embedded test/test_sim.cpp test/test_judge.cpp src/savgol.cpp src/perception_eval.cpp src/judge_metrics.cpp ${CMAKE_SOURCE_DIR}/tests/support/catch_main.cpp)
  target_link_libraries(test_sim_embedded PRIVATE onestack::interfaces onestack::vehicles onestack::map onestack::scenario Catch2::Catch2 nlohmann_json::nlohmann_json)
  target_compile_definitions(test_sim_embedded PRIVATE ONESTACK_PLUGIN_DIR="${ONESTACK_PLUGIN_OUTPUT_DIR}"
    ONESTACK_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  add_dependencies(test_sim_embedded sim_embedded lanelet2_loader)
  catch_discover_tests(test_sim_embedded)
endif()
