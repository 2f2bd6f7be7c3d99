onestack_add_plugin(pure_pursuit SOURCES src/pure_pursuit.cpp LIBRARIES onestack::vehicles)
