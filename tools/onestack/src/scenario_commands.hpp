#pragma once
// `onestack scenario run FILE... | DIR`: closed-loop runs on the embedded simulator.
#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

#include "onestack/runtime/pipeline_config.hpp"
#include "onestack/runtime/plugin_loader.hpp"
#include "onestack/scenario/scenario.hpp"

namespace onestack::cli {
int scenario_main(int argc, char** argv, std::ostream& out, std::ostream& err);
// What scenario run sets in the pipeline template for one run: the scenario, vehicle, rules,
// map file, LiDAR count and report folder of every component that has such a parameter.
void fill_scenario_run(runtime::PipelineConfig& cfg, runtime::PluginRegistry& reg,
                       const std::filesystem::path& scenario_file, const scenario::Scenario& s,
                       const std::filesystem::path& vehicle_file, const std::filesystem::path& report_dir);
// Where vehicle names of scenario files are looked up (beside the pipeline, install tree).
std::vector<std::filesystem::path> vehicle_search_dirs(const std::filesystem::path& pipeline);
// The topics `scenario run --record` records (sensors/lidar/* for every scan).
std::vector<std::string> trip_topics();
}  // namespace onestack::cli
