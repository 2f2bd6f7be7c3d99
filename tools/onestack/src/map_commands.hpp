#pragma once
// `onestack map info | route | render`.
#include <iosfwd>
#include <string>
#include <vector>

namespace onestack::cli {

struct MapOptions {
  bool json = false;
  std::string origin;        // "lat,lon"
  std::string rules;         // de | gb | jp; default: the map's region tag
  std::string participant = "vehicle";
  std::string cost = "distance";  // distance | travel_time | centerline (Lanelet2's first two)
  double lane_change_cost = -1;   // m or s; < 0: Lanelet2's default for the cost (10 m, 5 s)
  bool no_lane_changes = false;
  std::string output;        // render: SVG file
  std::string route;         // render: comma-separated lanelet ids FROM,[VIA,...,]TO
  std::vector<std::string> args;  // MAP [FROM TO VIA...]
};

int cmd_map(const std::string& sub, const MapOptions& o, std::ostream& out, std::ostream& err);
int map_main(int argc, char** argv, std::ostream& out, std::ostream& err);

}  // namespace onestack::cli
