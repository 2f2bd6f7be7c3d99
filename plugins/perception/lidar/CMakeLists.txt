# The LiDAR perception library (also used by `onestack lidar`) and its plugin.
add_library(onestack_lidar STATIC src/scan.cpp src/range_image.cpp src/ground.cpp src/clustering.cpp src/lshape.cpp src/gmphd.cpp src/costmap.cpp src/pipeline.cpp)
add_library(onestack::lidar ALIAS onestack_lidar)
target_include_directories(onestack_lidar PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(onestack_lidar PUBLIC onestack::interfaces PUBLIC Eigen3::Eigen)
set_target_properties(onestack_lidar PROPERTIES POSITION_INDEPENDENT_CODE ON)

if(ONESTACK_BUILD_TESTS)
  add_executable(test_lidar test/test_kitti.cpp test/test_lidar_units.cpp ${CMAKE_SOURCE_DIR}/tests/support/catch_main.cpp)
  target_link_libraries(test_lidar PRIVATE onestack::lidar Catch2::Catch2)
  target_compile_definitions(test_lidar PRIVATE ONESTACK_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  catch_discover_tests(test_lidar)
  add_executable(test_lidar_alloc test/test_lidar_alloc.cpp ${CMAKE_SOURCE_DIR}/tests/support/catch_main.cpp)
  target_link_libraries(test_lidar_alloc PRIVATE onestack::lidar Catch2::Catch2)
  catch_discover_tests(test_lidar_alloc)
endif()

onestack_add_plugin(lidar_perception SOURCES src/plugin.cpp LIBRARIES onestack::lidar onestack::vehicles)
