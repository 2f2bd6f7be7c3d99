# Mission provider over MQTT (docs/mission.md): libmosquitto from Debian (libmosquitto-dev).
find_package(PkgConfig REQUIRED)
pkg_check_modules(MOSQUITTO REQUIRED IMPORTED_TARGET libmosquitto)
onestack_add_plugin(mqtt_mission SOURCES src/mqtt_mission.cpp src/mission_json.cpp
  LIBRARIES PkgConfig::MOSQUITTO nlohmann_json::nlohmann_json)
target_include_directories(mqtt_mission PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
if(ONESTACK_BUILD_TESTS)
  add_executable(test_mqtt_mission_json test/test_mission_json.cpp src/mission_json.cpp ${CMAKE_SOURCE_DIR}/tests/support/catch_main.cpp)
  target_include_directories(test_mqtt_mission_json PRIVATE src)
  target_link_libraries(test_mqtt_mission_json PRIVATE onestack::interfaces nlohmann_json::nlohmann_json Catch2::Catch2)
  catch_discover_tests(test_mqtt_mission_json)
endif()
