# Vehicle descriptions and the kinematic models every layer shares.
onestack_add_library(vehicles SOURCES src/vehicle.cpp PUBLIC onestack::interfaces)
install(DIRECTORY include/onestack DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp")
install(FILES cocar.yaml ez10_shuttle.yaml DESTINATION ${CMAKE_INSTALL_DATADIR}/onestack/vehicles)

if(ONESTACK_BUILD_TESTS)
  add_executable(onestack_vehicles_tests test/test_vehicles.cpp ${CMAKE_SOURCE_DIR}/tests/support/catch_main.cpp)
  target_link_libraries(onestack_vehicles_tests PRIVATE onestack::vehicles Catch2::Catch2)
  target_compile_definitions(onestack_vehicles_tests PRIVATE ONESTACK_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  catch_discover_tests(onestack_vehicles_tests)
endif()
