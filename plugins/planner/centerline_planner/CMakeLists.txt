onestack_add_plugin(centerline_planner SOURCES src/centerline_planner.cpp LIBRARIES onestack::map onestack::vehicles)
