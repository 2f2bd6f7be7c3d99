# Maneuver traits and the resolver (docs/maneuver.md): the traits and their situation as a
# static library (tested without a pipeline) and the stage plugin around them.
add_library(onestack_maneuver_traits STATIC src/situation.cpp src/traits.cpp)
target_include_directories(onestack_maneuver_traits PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(onestack_maneuver_traits PUBLIC onestack::interfaces onestack::map)
set_target_properties(onestack_maneuver_traits PROPERTIES POSITION_INDEPENDENT_CODE ON)
onestack_add_plugin(trait_maneuver SOURCES src/trait_maneuver.cpp LIBRARIES onestack_maneuver_traits onestack::vehicles)

if(ONESTACK_BUILD_TESTS)
  add_executable(test_maneuver_traits test/test_traits.cpp ${CMAKE_SOURCE_DIR}/tests/support/catch_main.cpp)
  target_link_libraries(test_maneuver_traits PRIVATE onestack_maneuver_traits Catch2::Catch2)
  target_compile_definitions(test_maneuver_traits PRIVATE ONESTACK_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  catch_discover_tests(test_maneuver_traits)
endif()
