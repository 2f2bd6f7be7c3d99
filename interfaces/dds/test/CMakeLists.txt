add_executable(test_dds test_convert.cpp test_discovery.cpp test_schema.cpp ${CMAKE_SOURCE_DIR}/tests/support/catch_main.cpp)
target_link_libraries(test_dds PRIVATE onestack::dds Catch2::Catch2)
target_include_directories(test_dds PRIVATE ${CMAKE_SOURCE_DIR}/tests/support)
target_compile_definitions(test_dds PRIVATE ONESTACK_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
catch_discover_tests(test_dds)

# Wire check by an independent ROS 2 CDR decoder (npm packages installed by tools/install-deps
# into tests/dds/wire/node_modules). Where Node.js or the packages are missing the test fails
# and says so (cmake/OnestackNodeCheck.cmake).
add_executable(dds_wire_samples wire_samples.cpp)
target_link_libraries(dds_wire_samples PRIVATE onestack::dds)
onestack_add_node_check(dds_wire_check_ros2_decoder SAMPLES $<TARGET_FILE:dds_wire_samples>
  SCRIPT ${CMAKE_SOURCE_DIR}/tests/dds/wire/wire_check.js ARGS ${CMAKE_SOURCE_DIR}/interfaces/dds/msg)
