#include "topic_spec.hpp"

#include <sstream>
#include <stdexcept>

#include "onestack/dds/participant.hpp"
#include "onestack/runtime/numbers.hpp"
#include "onestack/topics.hpp"

namespace onestack::plugins::dds_bridge {

BridgedTopic parse_bridged_topic(const std::string& entry, const std::string& param, std::size_t index) {
  const std::string where = param + "[" + std::to_string(index) + "] '" + entry + "'";
  std::istringstream in(entry);
  BridgedTopic t;
  if (!(in >> t.topic)) throw std::invalid_argument(where + ": empty entry, expected '<topic> [options]'");
  if (const auto* spec = topics::find_topic(t.topic)) {
    t.transient_local = spec->latched;
    t.depth = spec->latched ? 1 : spec->rate_hz == 0 ? 8 : 2;
  }
  t.dds_name = dds::edge_dds_name(t.topic);  // the map on rt/map/info, diagnostics on rt/diagnostics
  std::string opt;
  while (in >> opt) {
    if (opt == "reliable") t.reliable = true;
    else if (opt == "best_effort") t.reliable = false;
    else if (opt == "transient_local") t.transient_local = true;
    else if (opt == "volatile") t.transient_local = false;
    else if (opt.rfind("depth=", 0) == 0) {
      const std::string v = opt.substr(6);
      const auto d = runtime::parse_int(v);
      if (!d || *d < 1 || *d > 1000)
        throw std::invalid_argument(where + ": depth must be a whole number in 1..1000, got '" + v + "'");
      t.depth = static_cast<int>(*d);
    } else if (opt.rfind("as=", 0) == 0) {
      t.dds_name = opt.substr(3);
      if (t.dds_name.empty()) throw std::invalid_argument(where + ": as= needs a topic name");
      if (t.dds_name.front() == '/') t.dds_name = "rt" + t.dds_name;  // the ROS 2 form /a/b
    } else {
      throw std::invalid_argument(where + ": unknown option '" + opt +
                                  "' (reliable, best_effort, transient_local, volatile, depth=N, as=NAME)");
    }
  }
  if (const std::string why = dds::dds_name_problem(t.dds_name); !why.empty())
    throw std::invalid_argument(where + ": the DDS topic '" + t.dds_name + "' " + why +
                                " (as=/ros/name or as=rt/ros/name gives a valid one)");
  if (t.transient_local && !t.reliable)
    throw std::invalid_argument(where + ": transient_local needs reliable delivery");
  return t;
}

}  // namespace onestack::plugins::dds_bridge
