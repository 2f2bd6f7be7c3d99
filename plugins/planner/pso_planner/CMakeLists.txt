# The PSO planner's core (no runtime) and its plugin.
add_library(onestack_pso STATIC src/scene.cpp src/costs.cpp src/planner.cpp src/capture.cpp)
add_library(onestack::pso ALIAS onestack_pso)
target_include_directories(onestack_pso PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(onestack_pso PUBLIC onestack::interfaces Threads::Threads)
set_target_properties(onestack_pso PROPERTIES POSITION_INDEPENDENT_CODE ON)

onestack_add_plugin(pso_planner SOURCES src/pso_planner.cpp LIBRARIES onestack::pso onestack::vehicles)

if(ONESTACK_BUILD_TESTS)
  add_executable(test_pso_planner test/test_pso.cpp ${CMAKE_SOURCE_DIR}/tests/support/catch_main.cpp)
  target_link_libraries(test_pso_planner PRIVATE onestack::pso Catch2::Catch2)
  catch_discover_tests(test_pso_planner PROPERTIES TIMEOUT 120)  # a work-pool deadlock fails, not hangs
endif()
