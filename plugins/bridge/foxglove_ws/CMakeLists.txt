# The live view's Foxglove WebSocket server (docs/recording.md): Boost.Beast (header-only,
# Debian's libboost-dev), the edge's forms from onestack::dds.
find_package(Boost REQUIRED)
find_package(Threads REQUIRED)
onestack_add_plugin(foxglove_ws SOURCES src/foxglove_ws.cpp LIBRARIES onestack::dds Boost::boost Threads::Threads nlohmann_json::nlohmann_json)
