add_executable(test_mcap test_mcap.cpp ${CMAKE_SOURCE_DIR}/tests/support/catch_main.cpp)
target_link_libraries(test_mcap PRIVATE onestack::mcap Catch2::Catch2)
catch_discover_tests(test_mcap)

# Read back by an independent reader: the npm @mcap/core (installed by tools/install-deps
# into tests/dds/wire/node_modules with its zstd and lz4 decoders). Fails, saying why,
# where Node.js or the packages are missing.
add_executable(mcap_samples mcap_samples.cpp)
target_link_libraries(mcap_samples PRIVATE onestack::mcap nlohmann_json::nlohmann_json)
onestack_add_node_check(mcap_read_back_by_mcap_core SAMPLES $<TARGET_FILE:mcap_samples>
  SCRIPT ${CMAKE_SOURCE_DIR}/tests/mcap/read_mcap.js)
