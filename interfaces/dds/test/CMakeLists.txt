add_executable(test_dds test_convert.cpp ${CMAKE_SOURCE_DIR}/tests/support/catch_main.cpp)
target_link_libraries(test_dds PRIVATE onestack::dds Catch2::Catch2)
catch_discover_tests(test_dds)
