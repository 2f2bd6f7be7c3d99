// HD map: load, routing-graph build and route query times on a Lanelet2 map.
//   onestack_bench_map [MAP.osm] [--repeat N]    (default: ../shared/data/lanelet2/mapping_example.osm)
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "onestack/map/osm_loader.hpp"
#include "onestack/map/routing_graph.hpp"

using Clock = std::chrono::steady_clock;
using namespace onestack::map;

namespace {
double ms(Clock::duration d) { return std::chrono::duration<double, std::milli>(d).count(); }
double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}
}  // namespace

int main(int argc, char** argv) {
  std::filesystem::path file = std::filesystem::path(ONESTACK_SOURCE_DIR) / ".." / "shared" / "data" / "lanelet2" / "mapping_example.osm";
  int repeat = 50;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--repeat" && i + 1 < argc) repeat = std::stoi(argv[++i]);
    else file = a;
  }
  if (!std::filesystem::exists(file)) {
    std::printf("skipped: %s is absent\n", file.c_str());
    return 0;
  }
  LoadOptions opts;
  opts.origin = onestack::msgs::GeoPoint{49.0, 8.4, 0};
  TrafficRules rules("de", Participant::kVehicle);
  std::vector<double> load, graph, query;
  std::size_t lanelets = 0, route_len = 0;
  for (int k = 0; k < repeat; ++k) {
    const auto t0 = Clock::now();
    auto map = load_osm_file(file, opts);
    const auto t1 = Clock::now();
    RoutingGraph g(*map, rules);
    const auto t2 = Clock::now();
    lanelets = map->lanelets.size();
    // Route queries between many pairs; the reported figure is per query.
    const auto from = g.vertex(4984315), to = g.vertex(2925017);
    const auto q0 = Clock::now();
    int n = 0;
    if (from && to) {
      for (; n < 100; ++n) route_len = g.shortest_path(*from, *to)->steps.size();
    } else {
      for (std::size_t v = 0; v + 1 < g.size() && n < 100; v += 3, ++n) (void)g.shortest_path(v, g.size() - 1 - v);
    }
    const auto q1 = Clock::now();
    load.push_back(ms(t1 - t0));
    graph.push_back(ms(t2 - t1));
    query.push_back(ms(q1 - q0) / std::max(1, n));
  }
  std::printf("map %s: %zu lanelets, route of %zu lanelets, %d repetitions (median)\n", file.c_str(), lanelets, route_len, repeat);
  std::printf("  load          %8.3f ms\n  routing graph %8.3f ms\n  route query   %8.4f ms\n", median(load), median(graph),
              median(query));
  return 0;
}
