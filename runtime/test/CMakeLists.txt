add_executable(onestack_runtime_tests
  catch_main.cpp
  test_topics.cpp
  test_loans.cpp
  test_params.cpp
  test_pipeline.cpp
  test_schedulers.cpp
  test_faults.cpp
  test_diagnostics.cpp
  test_drop_oldest_ring.cpp)
target_link_libraries(onestack_runtime_tests PRIVATE onestack::runtime Catch2::Catch2)
catch_discover_tests(onestack_runtime_tests)

# The allocation test replaces the global operator new: its own executable.
add_executable(onestack_runtime_alloc_test catch_main.cpp test_zero_alloc.cpp)
target_link_libraries(onestack_runtime_alloc_test PRIVATE onestack::runtime Catch2::Catch2)
catch_discover_tests(onestack_runtime_alloc_test)
