# The onestack command line: run / check / plugins / describe.
add_library(onestack_cli STATIC src/commands.cpp src/json_report.cpp src/map_commands.cpp src/scenario_commands.cpp src/dds_commands.cpp src/lidar_commands.cpp src/bag_commands.cpp)
target_include_directories(onestack_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(onestack_cli PUBLIC onestack::interfaces onestack::map onestack::scenario onestack::dds onestack::vehicles onestack::lidar onestack::mcap nlohmann_json::nlohmann_json)

add_executable(onestack src/main.cpp)
target_link_libraries(onestack PRIVATE onestack_cli)
install(TARGETS onestack RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
