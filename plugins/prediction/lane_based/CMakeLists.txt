# Map-based prediction (docs/prediction.md): the predictor as a static library (tested
# without a pipeline) and the stage plugin around it.
find_package(Eigen3 REQUIRED NO_MODULE)
add_library(onestack_lane_predictor STATIC src/lane_predictor.cpp)
target_include_directories(onestack_lane_predictor PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(onestack_lane_predictor PUBLIC onestack::interfaces onestack::map Eigen3::Eigen)
set_target_properties(onestack_lane_predictor PROPERTIES POSITION_INDEPENDENT_CODE ON)
onestack_add_plugin(lane_prediction SOURCES src/lane_prediction.cpp LIBRARIES onestack_lane_predictor)

if(ONESTACK_BUILD_TESTS)
  add_executable(test_lane_prediction test/test_lane_prediction.cpp ${CMAKE_SOURCE_DIR}/tests/support/catch_main.cpp)
  target_link_libraries(test_lane_prediction PRIVATE onestack_lane_predictor Catch2::Catch2)
  target_compile_definitions(test_lane_prediction PRIVATE ONESTACK_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  catch_discover_tests(test_lane_prediction)
endif()
