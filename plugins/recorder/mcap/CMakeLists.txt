# The trip recorder and the replay source (docs/recording.md).
onestack_add_plugin(mcap_recorder SOURCES src/mcap_recorder.cpp src/mcap_player.cpp
  LIBRARIES onestack::dds onestack::mcap)
