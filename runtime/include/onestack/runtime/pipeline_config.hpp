#pragma once
// The pipeline file: clock, scheduler, plugin search path, topic expectations, and one
// entry per component (factory name, trigger, priority, fault policy, log level, port
// remapping, parameters). Parsing checks every key and reports file:line:column.
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "onestack/runtime/component.hpp"
#include "onestack/runtime/diagnostics.hpp"
#include "onestack/runtime/error.hpp"

namespace onestack::runtime {

enum class FaultPolicy { kRestart, kDisable, kStop };
const char* to_string(FaultPolicy p);

struct FaultConfig {
  FaultPolicy policy = FaultPolicy::kRestart;
  Duration backoff{std::chrono::milliseconds(100)};
  Duration max_backoff{std::chrono::seconds(5)};
  int max_restarts = 10;  // then disabled
};

struct ComponentConfig {
  std::string name;       // instance name, unique in the pipeline
  std::string component;  // factory name
  bool has_trigger = false;
  Trigger trigger;
  int priority = 0;       // realtime scheduler: higher runs first
  FaultConfig fault;
  std::string log_level;  // empty = pipeline default
  std::map<std::string, std::string> remap;  // port -> topic
  YAML::Node params;      // validated later against the factory's schema
  SourceLocation where;
  SourceLocation component_where;
};

struct SchedulerConfig {
  std::string mode = "deterministic";  // deterministic | realtime
  int threads = 2;                     // realtime workers
  Duration spin{std::chrono::microseconds(50)};  // realtime: busy-wait before sleeping
};

struct PipelineConfig {
  std::filesystem::path file;
  std::string name;
  std::string clock = "simulated";  // simulated | system
  SchedulerConfig scheduler;
  std::vector<std::filesystem::path> plugin_path;  // resolved relative to the file
  std::string log_level = "info";
  double diagnostics_rate_hz = 1.0;
  std::map<std::string, TopicExpectation> topics;
  std::vector<ComponentConfig> components;
  YAML::Node root;  // kept for sections owned by higher layers (vehicle, bridge, ...)
  std::vector<std::string> extra_sections;  // top-level keys left to higher layers

  // Top-level keys a higher layer (tools/) accepts in addition to the runtime's own.
  static PipelineConfig load(const std::filesystem::path& file,
                             const std::vector<std::string>& extra_sections = {});
  static PipelineConfig parse(const std::string& text, const std::string& file_name,
                              const std::vector<std::string>& extra_sections = {});
};

// Helpers shared by every strict YAML reader of the project.
SourceLocation location_of(const YAML::Node& node, const std::string& file);
void require_map(const YAML::Node& node, const std::string& file, const std::string& what);
void check_keys(const YAML::Node& map, const std::vector<std::string>& allowed,
                const std::string& file, const std::string& what);
YAML::Node load_yaml_file(const std::filesystem::path& file);
// A finite number in [lo, hi], or ConfigError at the node ("what = v is out of range ...").
double yaml_number(const YAML::Node& node, const std::string& file, const std::string& what, double lo, double hi);
// A scalar as text, or ConfigError "what must be a string".
std::string yaml_string(const YAML::Node& node, const std::string& file, const std::string& what);
YAML::Node load_yaml_string(const std::string& text, const std::string& file_name);

}  // namespace onestack::runtime
