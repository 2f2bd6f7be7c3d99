onestack_add_plugin(dds_bridge SOURCES src/dds_bridge.cpp src/topic_spec.cpp LIBRARIES onestack::dds)
