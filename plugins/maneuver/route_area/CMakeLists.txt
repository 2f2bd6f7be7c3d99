onestack_add_plugin(route_area SOURCES src/route_area.cpp LIBRARIES onestack::map)
