onestack_add_library(interfaces SOURCES src/topics.cpp src/maneuver/resolver.cpp src/mission/behavior_tree.cpp PUBLIC onestack::runtime)

# The HD map library (model, Lanelet2 OSM loader, traffic rules, routing, driving area).
find_package(PkgConfig REQUIRED)
pkg_check_modules(PUGIXML REQUIRED IMPORTED_TARGET pugixml)
find_library(GEOGRAPHICLIB_LIBRARY NAMES Geographic GeographicLib REQUIRED)
onestack_add_library(map
  SOURCES src/map/lanelet_map.cpp src/map/osm_loader.cpp src/map/traffic_rules.cpp src/map/routing_graph.cpp
          src/map/driving_area.cpp src/map/map_queries.cpp src/map/projector.cpp
  PUBLIC onestack::runtime
  PRIVATE PkgConfig::PUGIXML ${GEOGRAPHICLIB_LIBRARY})

# Scenario files (shared by the simulator plugin, the judge and `onestack scenario`).
# CommonRoad XML import (docs/commonroad.md) lives with it.
onestack_add_library(scenario SOURCES src/scenario/scenario.cpp src/scenario/commonroad.cpp PUBLIC onestack::runtime
  PRIVATE PkgConfig::PUGIXML)

install(DIRECTORY include/onestack DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp")

if(ONESTACK_BUILD_TESTS)
  add_subdirectory(test)
endif()
add_subdirectory(dds)
add_subdirectory(mcap)
