onestack_add_plugin(sim_embedded
  SOURCES src/plugin.cpp src/sim_vehicle.cpp src/sim_world.cpp src/sim_sensors.cpp src/judge.cpp
  LIBRARIES onestack::vehicles onestack::map onestack::scenario)
