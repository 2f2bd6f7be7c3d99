# Vehicle descriptions and the kinematic models every layer shares.
add_library(onestack_vehicles SHARED src/vehicle.cpp)
add_library(onestack::vehicles ALIAS onestack_vehicles)
set_target_properties(onestack_vehicles PROPERTIES EXPORT_NAME vehicles
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
target_include_directories(onestack_vehicles PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(onestack_vehicles PUBLIC onestack::interfaces)
install(TARGETS onestack_vehicles EXPORT onestackTargets LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/onestack DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp")
install(FILES cocar.yaml ez10_shuttle.yaml DESTINATION ${CMAKE_INSTALL_DATADIR}/onestack/vehicles)

if(ONESTACK_BUILD_TESTS)
  add_executable(onestack_vehicles_tests test/test_vehicles.cpp ${CMAKE_SOURCE_DIR}/tests/support/catch_main.cpp)
  target_link_libraries(onestack_vehicles_tests PRIVATE onestack::vehicles Catch2::Catch2)
  target_compile_definitions(onestack_vehicles_tests PRIVATE ONESTACK_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  catch_discover_tests(onestack_vehicles_tests)
endif()
