add_executable(onestack_interfaces_tests catch_main.cpp test_messages.cpp test_stage_adapters.cpp test_map.cpp test_commonroad.cpp test_resolver.cpp test_guard_profile.cpp test_behavior_tree.cpp)
target_link_libraries(onestack_interfaces_tests PRIVATE onestack::interfaces onestack::map onestack::scenario Catch2::Catch2)
target_compile_definitions(onestack_interfaces_tests PRIVATE ONESTACK_PLUGIN_DIR="${ONESTACK_PLUGIN_OUTPUT_DIR}"
  ONESTACK_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(onestack_interfaces_tests example_stages)
catch_discover_tests(onestack_interfaces_tests)
