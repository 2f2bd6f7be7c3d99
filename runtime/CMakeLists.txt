configure_file(include/onestack/runtime/version.hpp.in
  ${CMAKE_CURRENT_BINARY_DIR}/include/onestack/runtime/version.hpp @ONLY)

add_library(onestack_runtime SHARED
  src/basics.cpp
  src/params.cpp
  src/numbers.cpp
  src/pipeline_config.cpp
  src/plugin_loader.cpp
  src/pipeline.cpp
  src/scheduler_deterministic.cpp
  src/scheduler_realtime.cpp
)
add_library(onestack::runtime ALIAS onestack_runtime)
set_target_properties(onestack_runtime PROPERTIES OUTPUT_NAME onestack_runtime EXPORT_NAME runtime
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
target_include_directories(onestack_runtime PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_definitions(onestack_runtime PRIVATE ONESTACK_PLUGIN_RELDIR="${ONESTACK_PLUGIN_SUBDIR}")
target_link_libraries(onestack_runtime
  PUBLIC yaml-cpp spdlog::spdlog fmt::fmt Threads::Threads
  PRIVATE ${CMAKE_DL_LIBS})

install(TARGETS onestack_runtime EXPORT onestackTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/onestack DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp")
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/include/onestack/runtime/version.hpp
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/onestack/runtime)

if(ONESTACK_BUILD_TESTS)
  add_subdirectory(test)
endif()
