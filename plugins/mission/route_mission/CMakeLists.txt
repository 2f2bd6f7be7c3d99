onestack_add_plugin(route_mission SOURCES src/route_mission.cpp LIBRARIES onestack::map)
