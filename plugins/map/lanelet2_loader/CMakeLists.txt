onestack_add_plugin(lanelet2_loader SOURCES src/lanelet2_loader.cpp LIBRARIES onestack::map)

if(ONESTACK_BUILD_TESTS)
  add_executable(test_lanelet2_loader test/test_lanelet2_loader.cpp ${CMAKE_SOURCE_DIR}/tests/support/catch_main.cpp)
  target_link_libraries(test_lanelet2_loader PRIVATE onestack::interfaces onestack::map Catch2::Catch2)
  target_compile_definitions(test_lanelet2_loader PRIVATE ONESTACK_PLUGIN_DIR="${ONESTACK_PLUGIN_OUTPUT_DIR}"
    ONESTACK_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  add_dependencies(test_lanelet2_loader lanelet2_loader)
  catch_discover_tests(test_lanelet2_loader)
endif()
