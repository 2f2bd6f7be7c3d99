add_library(onestack_interfaces SHARED src/topics.cpp)

# The HD map library (model, Lanelet2 OSM loader, traffic rules, routing, driving area).
find_package(PkgConfig REQUIRED)
pkg_check_modules(PUGIXML REQUIRED IMPORTED_TARGET pugixml)
find_library(GEOGRAPHICLIB_LIBRARY NAMES Geographic GeographicLib REQUIRED)
add_library(onestack_map SHARED
  src/map/lanelet_map.cpp
  src/map/osm_loader.cpp
  src/map/traffic_rules.cpp
  src/map/routing_graph.cpp
  src/map/driving_area.cpp
  src/map/map_queries.cpp
  src/map/projector.cpp)
add_library(onestack::map ALIAS onestack_map)
set_target_properties(onestack_map PROPERTIES EXPORT_NAME map
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
target_include_directories(onestack_map PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(onestack_map PUBLIC onestack::runtime PRIVATE PkgConfig::PUGIXML ${GEOGRAPHICLIB_LIBRARY})
install(TARGETS onestack_map EXPORT onestackTargets LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})

# Scenario files (shared by the simulator plugin, the judge and `onestack scenario`).
add_library(onestack_scenario SHARED src/scenario/scenario.cpp)
add_library(onestack::scenario ALIAS onestack_scenario)
set_target_properties(onestack_scenario PROPERTIES EXPORT_NAME scenario
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
target_include_directories(onestack_scenario PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(onestack_scenario PUBLIC onestack::runtime)
install(TARGETS onestack_scenario EXPORT onestackTargets LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
add_library(onestack::interfaces ALIAS onestack_interfaces)
set_target_properties(onestack_interfaces PROPERTIES EXPORT_NAME interfaces
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
target_include_directories(onestack_interfaces PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(onestack_interfaces PUBLIC onestack::runtime)

install(TARGETS onestack_interfaces EXPORT onestackTargets LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/onestack DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp")

if(ONESTACK_BUILD_TESTS)
  add_subdirectory(test)
endif()
