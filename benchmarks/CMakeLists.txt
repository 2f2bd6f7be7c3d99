# Benchmarks (not tests): run by hand, results recorded in docs/performance.md.
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
add_executable(onestack_bench_hop runtime_hop_bench.cpp)
target_link_libraries(onestack_bench_hop PRIVATE onestack::runtime fastrtps fastcdr)
add_executable(onestack_bench_map map_bench.cpp)
target_link_libraries(onestack_bench_map PRIVATE onestack::map)
target_compile_definitions(onestack_bench_map PRIVATE ONESTACK_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_executable(onestack_bench_bridge bridge_bench.cpp)
target_link_libraries(onestack_bench_bridge PRIVATE onestack::interfaces nlohmann_json::nlohmann_json)
target_compile_definitions(onestack_bench_bridge PRIVATE ONESTACK_PLUGIN_DIR="${ONESTACK_PLUGIN_OUTPUT_DIR}"
  ONESTACK_BINARY="$<TARGET_FILE:onestack>")
add_dependencies(onestack_bench_bridge dds_bridge onestack)
