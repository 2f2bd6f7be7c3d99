cmake_minimum_required(VERSION 3.25)
project(onestack VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

include(GNUInstallDirs)
option(ONESTACK_BUILD_TESTS "Build the test suite" ON)
option(ONESTACK_BUILD_BENCHMARKS "Build the benchmarks" ON)

# One layout for the build tree and the install tree: binaries in bin/, plugins in
# lib/onestack/plugins, so the binary finds its plugins at <exe>/../lib/onestack/plugins.
set(ONESTACK_PLUGIN_SUBDIR ${CMAKE_INSTALL_LIBDIR}/onestack/plugins)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR})
set(ONESTACK_PLUGIN_OUTPUT_DIR ${CMAKE_BINARY_DIR}/${ONESTACK_PLUGIN_SUBDIR})
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")

add_compile_options(-Wall -Wextra -Wpedantic -Wno-unused-parameter)

find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(fmt REQUIRED)
find_package(Threads REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_SOURCE_DIR}/cmake)
include(OnestackPlugin)
include(OnestackLibrary)
include(OnestackNodeCheck)

if(ONESTACK_BUILD_TESTS)
  enable_testing()
  find_package(Catch2 2 REQUIRED)
  include(Catch)
endif()

add_subdirectory(runtime)
add_subdirectory(interfaces)
add_subdirectory(vehicles)
add_subdirectory(plugins)
add_subdirectory(tools)
if(ONESTACK_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(ONESTACK_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()

# Partner SDK: headers, libraries and a CMake package with onestack_add_plugin().
include(CMakePackageConfigHelpers)
install(EXPORT onestackTargets NAMESPACE onestack:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/onestack)
configure_package_config_file(cmake/onestackConfig.cmake.in
  ${CMAKE_BINARY_DIR}/onestackConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/onestack)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/onestackConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/onestackConfig.cmake ${CMAKE_BINARY_DIR}/onestackConfigVersion.cmake
  cmake/OnestackPlugin.cmake DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/onestack)
install(DIRECTORY tools/templates/ DESTINATION ${CMAKE_INSTALL_DATADIR}/onestack/templates)
