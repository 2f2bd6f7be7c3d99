#pragma once
// One bridged topic as the pipeline file writes it: "<topic> [option...]" with options
// reliable | best_effort, transient_local | volatile, depth=N, as=<dds topic name>.
#include <string>

namespace onestack::plugins::dds_bridge {

struct BridgedTopic {
  std::string topic;     // in-process name
  std::string dds_name;  // "rt/<topic>" unless as= gives one
  bool reliable = true;
  bool transient_local = false;
  int depth = 1;
};

// Parses one entry; defaults come from the topic table (latched topics are reliable +
// transient_local). Throws std::invalid_argument naming the entry and the bad option.
BridgedTopic parse_bridged_topic(const std::string& entry, const std::string& param, std::size_t index);

}  // namespace onestack::plugins::dds_bridge
