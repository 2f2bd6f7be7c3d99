onestack_add_plugin(dds_bridge SOURCES src/dds_bridge.cpp src/topic_spec.cpp src/authority.cpp LIBRARIES onestack::dds onestack::vehicles)

if(ONESTACK_BUILD_TESTS)
  add_executable(test_dds_bridge test/test_topic_spec.cpp test/test_authority.cpp src/topic_spec.cpp src/authority.cpp ${CMAKE_SOURCE_DIR}/tests/support/catch_main.cpp)
  target_link_libraries(test_dds_bridge PRIVATE onestack::dds Catch2::Catch2)
  catch_discover_tests(test_dds_bridge)
endif()
