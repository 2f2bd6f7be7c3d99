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
  int max_restarts = 10;  // restarts in a row, then disabled
  // Running this long since the last (re)start without a fault ends a row of faults:
  // the back-off and the restart count start over.
  Duration reset_after{std::chrono::seconds(10)};
};

// The step watchdog (docs/architecture.md, Faults).
struct WatchdogConfig {
  Duration hung{std::chrono::seconds(1)};             // default hung_ms of every component
  Duration check{std::chrono::milliseconds(20)};      // how often steps in progress are looked at
  Duration exit_grace{std::chrono::milliseconds(1000)};  // after a stop request: how long a step may hold up the end
};

// For fault tests: from `after` past the pipeline's start, every step of the component
// either throws (`kThrow`: a fault under its on_error policy) or does nothing (`kSilence`:
// the component keeps running but stops publishing). YAML: inject_fault: {after_ms, mode}.
struct FaultInjection {
  enum class Mode { kNone, kThrow, kSilence };
  Mode mode = Mode::kNone;
  Duration after{0};
};

struct ComponentConfig {
  std::string name;       // instance name, unique in the pipeline
  std::string component;  // factory name
  bool has_trigger = false;
  Trigger trigger;
  int priority = 0;       // realtime scheduler: higher runs first
  FaultConfig fault;
  FaultInjection inject;
  // A step longer than the deadline is an overrun (WARN; measured on the pipeline's clock,
  // so never in simulated time); one not returned after `hung` is hung (ERROR).
  // Unset: the deadline is a periodic trigger's period (none for on-message), hung the
  // pipeline's watchdog.hung. 0 turns either off.
  bool has_deadline = false, has_hung = false;
  Duration deadline{0};
  Duration hung{0};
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
  // Real-time settings of the realtime scheduler's threads (workers and timer), applied
  // when a run starts; without the privilege the run refuses to start, naming the key.
  int fifo_priority = 0;    // SCHED_FIFO priority 1..99; 0: normal scheduling
  std::vector<int> cpus;    // CPU affinity; empty: any CPU
  bool lock_memory = false; // mlockall(MCL_CURRENT | MCL_FUTURE) for the run
  SourceLocation realtime_where;  // the scheduler.realtime section, for errors
};

struct PipelineConfig {
  std::filesystem::path file;
  std::string name;
  std::string clock = "simulated";  // simulated | system
  SchedulerConfig scheduler;
  std::vector<std::filesystem::path> plugin_path;  // resolved relative to the file
  std::string log_level = "info";
  double diagnostics_rate_hz = 1.0;
  WatchdogConfig watchdog;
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
