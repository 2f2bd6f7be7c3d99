# Benchmarks (not tests): run by hand, results recorded in docs/performance.md.
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
add_executable(onestack_bench_hop runtime_hop_bench.cpp)
target_link_libraries(onestack_bench_hop PRIVATE onestack::runtime onestack::dds fastrtps fastcdr)
add_executable(onestack_bench_map map_bench.cpp)
target_link_libraries(onestack_bench_map PRIVATE onestack::map)
target_compile_definitions(onestack_bench_map PRIVATE ONESTACK_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_executable(onestack_bench_bridge bridge_bench.cpp)
target_link_libraries(onestack_bench_bridge PRIVATE onestack::interfaces nlohmann_json::nlohmann_json)
target_compile_definitions(onestack_bench_bridge PRIVATE ONESTACK_PLUGIN_DIR="${ONESTACK_PLUGIN_OUTPUT_DIR}"
  ONESTACK_BINARY="$<TARGET_FILE:onestack>")
add_dependencies(onestack_bench_bridge dds_bridge mcap_recorder onestack)
# LiDAR: onestack's ground + clusters against PCL (PCL only here, never in a public header).
# PCL's own CMake config drags in VTK (and MPI); the few libraries the baseline needs are
# found directly.
find_path(PCL_INCLUDE_DIR pcl/segmentation/sac_segmentation.h PATH_SUFFIXES pcl-1.15 pcl-1.14 pcl-1.13 pcl-1.12 pcl-1.11 REQUIRED)
set(ONESTACK_PCL_LIBS)
foreach(lib common search kdtree segmentation filters sample_consensus)
  find_library(PCL_${lib}_LIBRARY pcl_${lib} REQUIRED)
  list(APPEND ONESTACK_PCL_LIBS ${PCL_${lib}_LIBRARY})
endforeach()
find_package(Boost REQUIRED)
add_executable(onestack_bench_lidar lidar_bench.cpp)
target_include_directories(onestack_bench_lidar PRIVATE ${CMAKE_SOURCE_DIR}/plugins/perception/lidar/test)
target_include_directories(onestack_bench_lidar SYSTEM PRIVATE ${PCL_INCLUDE_DIR})
target_link_libraries(onestack_bench_lidar PRIVATE onestack::lidar ${ONESTACK_PCL_LIBS} Boost::boost nlohmann_json::nlohmann_json)
target_compile_definitions(onestack_bench_lidar PRIVATE ONESTACK_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
