// Fuzz target for the Lanelet2 OSM loader. Built two ways:
//  - with clang -fsanitize=fuzzer (tools/fuzz-map): libFuzzer explores inputs;
//  - with ONESTACK_FUZZ_REPLAY (ctest): replays the corpus, so every input ever found
//    interesting stays a regression test.
// Any outcome but a map or a MapError is a bug: a crash, a hang or another exception.
#include <cstddef>
#include <cstdint>
#include <string>

#include "onestack/map/osm_loader.hpp"
#include "onestack/map/routing_graph.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  for (auto projection : {onestack::map::LoadOptions::Projection::kAuto, onestack::map::LoadOptions::Projection::kUtm}) {
    onestack::map::LoadOptions opts;
    opts.projection = projection;
    opts.origin = onestack::msgs::GeoPoint{49.0, 8.4, 0};
    try {
      auto map = onestack::map::load_osm_string(text, "fuzz.osm", opts);
      onestack::map::RoutingGraph graph(*map, onestack::map::TrafficRules("de", onestack::map::Participant::kVehicle));
      if (graph.size() > 1) (void)graph.shortest_path(0, graph.size() - 1);
    } catch (const onestack::map::MapError&) {
    }
  }
  return 0;
}

#ifdef ONESTACK_FUZZ_REPLAY
#include "replay_main.hpp"
#endif
