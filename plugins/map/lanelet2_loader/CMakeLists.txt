onestack_add_plugin(lanelet2_loader SOURCES src/lanelet2_loader.cpp LIBRARIES onestack::map)
