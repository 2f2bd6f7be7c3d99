#pragma once
// CommonRoad XML scenarios (versions 2018b and 2020a; docs/commonroad.md) to the project's
// own inputs: the lanelet network as a Lanelet2 OSM map (local coordinates), and a scenario
// file — static obstacles, dynamic obstacles replayed along their recorded trajectories,
// the first planning problem as the ego's start and goal regions (time, speed and heading
// intervals), traffic lights' cycles. Parsed with pugixml. Every element the import does
// not carry over is named in a warning with its file line; a file it cannot read is refused
// with a runtime::ConfigError at file:line.
#include <filesystem>
#include <string>
#include <vector>

namespace onestack::scenario {

struct CommonRoadImport {
  std::string name;           // benchmarkID
  std::string version;        // 2018b | 2020a
  double dt = 0.1;            // timeStepSize, s
  std::string osm;            // the Lanelet2 map
  std::string scenario_yaml;  // the scenario file; its map: is `map_file` as given
  std::vector<std::string> warnings;  // "file:line: message"
};

// `map_file`: how the scenario file names the map (relative to where it will be written).
CommonRoadImport import_commonroad(const std::filesystem::path& file, const std::string& map_file);
CommonRoadImport import_commonroad_text(const std::string& text, const std::string& file_name, const std::string& map_file);

}  // namespace onestack::scenario
