// Strict parsing of pipeline files.
#include "onestack/runtime/pipeline_config.hpp"

#include "onestack/runtime/numbers.hpp"

#include <climits>
#include <cmath>
#include <cstdint>
#include <type_traits>
#include <fstream>
#include <map>
#include <sstream>

namespace onestack::runtime {

const char* to_string(FaultPolicy p) {
  switch (p) {
    case FaultPolicy::kRestart: return "restart";
    case FaultPolicy::kDisable: return "disable";
    case FaultPolicy::kStop: return "stop";
  }
  return "?";
}

SourceLocation location_of(const YAML::Node& node, const std::string& file) {
  SourceLocation loc{file, 0, 0};
  if (node.IsDefined()) {
    const YAML::Mark m = node.Mark();
    if (m.line >= 0) {
      loc.line = m.line + 1;
      loc.column = m.column + 1;
    }
  }
  return loc;
}

void require_map(const YAML::Node& node, const std::string& file, const std::string& what) {
  if (!node.IsMap()) throw ConfigError(location_of(node, file), what + " must be a map");
}

void check_keys(const YAML::Node& map, const std::vector<std::string>& allowed, const std::string& file,
                const std::string& what) {
  for (const auto& kv : map) {
    const std::string key = kv.first.Scalar();
    bool ok = false;
    for (const auto& a : allowed) ok = ok || a == key;
    if (!ok) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      throw ConfigError(location_of(kv.first, file), "unknown key '" + key + "' in " + what + " (allowed: " + list + ")");
    }
  }
}

namespace {
// yaml-cpp keeps both entries of a key given twice and finds the first: refuse the second,
// at its place, in every map of the document.
void refuse_duplicate_keys(const YAML::Node& n, const std::string& file) {
  if (n.IsMap()) {
    std::map<std::string, YAML::Mark> seen;
    for (const auto& kv : n) {
      if (kv.first.IsScalar()) {
        const auto [it, fresh] = seen.emplace(kv.first.Scalar(), kv.first.Mark());
        if (!fresh)
          throw ConfigError(location_of(kv.first, file), "duplicate key '" + kv.first.Scalar() + "' (first at line " +
                                                            std::to_string(it->second.line + 1) + ")");
      }
      refuse_duplicate_keys(kv.second, file);
    }
  } else if (n.IsSequence()) {
    for (const auto& e : n) refuse_duplicate_keys(e, file);
  }
}
}  // namespace

YAML::Node load_yaml_string(const std::string& text, const std::string& file_name) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw ConfigError({file_name, e.mark.line + 1, e.mark.column + 1}, "YAML syntax error: " + e.msg);
  }
  refuse_duplicate_keys(root, file_name);
  return root;
}

YAML::Node load_yaml_file(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw ConfigError({file.string(), 0, 0}, "cannot open file");
  std::stringstream ss;
  ss << in.rdbuf();
  return load_yaml_string(ss.str(), file.string());
}

double yaml_number(const YAML::Node& n, const std::string& file, const std::string& what, double lo, double hi) {
  if (!n || !n.IsScalar()) throw ConfigError(location_of(n, file), what + " must be a number");
  const auto parsed = parse_double(n.Scalar());
  if (!parsed) throw ConfigError(location_of(n, file), what + ": '" + n.Scalar() + "' is not a finite number");
  const double v = *parsed;
  if (v < lo || v > hi)
    throw ConfigError(location_of(n, file), what + " = " + n.Scalar() + " is out of range [" + std::to_string(lo) + ", " +
                                                std::to_string(hi) + "]");
  return v;
}

std::string yaml_string(const YAML::Node& n, const std::string& file, const std::string& what) {
  if (!n || !n.IsScalar()) throw ConfigError(location_of(n, file), what + " must be a string");
  return n.Scalar();
}

namespace {

template <class T>
T scalar_as(const YAML::Node& n, const std::string& file, const std::string& what) {
  if (!n.IsScalar()) throw ConfigError(location_of(n, file), what + " must be a scalar");
  if constexpr (std::is_same_v<T, double>) {
    const auto v = parse_double(n.Scalar());
    if (!v) throw ConfigError(location_of(n, file), what + ": '" + n.Scalar() + "' is not a finite number");
    return *v;
  } else if constexpr (std::is_same_v<T, int>) {
    const auto v = parse_int(n.Scalar());
    if (!v || *v < INT32_MIN || *v > INT32_MAX)
      throw ConfigError(location_of(n, file), what + ": '" + n.Scalar() + "' is not a 32-bit integer");
    return static_cast<int>(*v);
  } else {
    try {
      return n.as<T>();
    } catch (const YAML::Exception&) {
      throw ConfigError(location_of(n, file), what + ": '" + n.Scalar() + "' has the wrong type");
    }
  }
}

// Rates in Hz: finite, > 0 and at most kMaxRateHz (a period of 0.1 ms; an infinite rate
// would be a period of 0 ns and hang the scheduler).
constexpr double kMaxRateHz = 10000;
double positive(const YAML::Node& n, const std::string& file, const std::string& what) {
  double v = scalar_as<double>(n, file, what);
  if (!(v > 0)) throw ConfigError(location_of(n, file), what + " must be > 0");
  if (!(v <= kMaxRateHz)) throw ConfigError(location_of(n, file), what + " must be finite and at most 10000 (Hz)");
  return v;
}

// Durations in ms (spin in us): finite, >= 0 and at most a day.
constexpr double kMaxMillis = 86400e3;
Duration millis(const YAML::Node& n, const std::string& file, const std::string& what) {
  double v = scalar_as<double>(n, file, what);
  if (!(v >= 0)) throw ConfigError(location_of(n, file), what + " must be >= 0");
  if (!(v <= kMaxMillis)) throw ConfigError(location_of(n, file), what + " must be finite and at most 86400000 (one day)");
  const Duration d(static_cast<std::int64_t>(v * 1e6));
  if (v > 0 && d.count() == 0)  // would silently mean "off" where 0 does
    throw ConfigError(location_of(n, file), what + " = " + n.Scalar() + " is below a nanosecond: give 0 or at least 1e-6");
  return d;
}

std::string one_of(const YAML::Node& n, const std::string& file, const std::string& what,
                   const std::vector<std::string>& choices) {
  std::string v = scalar_as<std::string>(n, file, what);
  std::string list;
  for (const auto& c : choices) {
    if (c == v) return v;
    list += (list.empty() ? "" : ", ") + c;
  }
  throw ConfigError(location_of(n, file), what + ": '" + v + "' is not one of " + list);
}

const std::vector<std::string> kLogLevels = {"trace", "debug", "info", "warn", "error", "critical", "off"};

ComponentConfig parse_component(const YAML::Node& n, const std::string& file) {
  require_map(n, file, "a component entry");
  check_keys(n, {"name", "component", "trigger", "priority", "on_error", "inject_fault", "deadline_ms", "hung_ms", "log_level",
                 "remap", "params"},
             file, "component entry");
  ComponentConfig c;
  c.where = location_of(n, file);
  if (!n["name"]) throw ConfigError(c.where, "component entry has no 'name'");
  if (!n["component"]) throw ConfigError(c.where, "component entry has no 'component' (the factory name)");
  c.name = scalar_as<std::string>(n["name"], file, "name");
  c.component = scalar_as<std::string>(n["component"], file, "component");
  c.component_where = location_of(n["component"], file);
  if (const auto t = n["trigger"]) {
    require_map(t, file, "trigger");
    check_keys(t, {"periodic_hz", "on_message", "timeout_ms"}, file, "trigger");
    if (t["periodic_hz"] && t["on_message"])
      throw ConfigError(location_of(t, file), "trigger: give either periodic_hz or on_message, not both");
    c.has_trigger = true;
    if (t["periodic_hz"]) c.trigger = Trigger::periodic(positive(t["periodic_hz"], file, "periodic_hz"));
    else if (t["on_message"]) c.trigger = Trigger::on_message(scalar_as<std::string>(t["on_message"], file, "on_message"));
    else throw ConfigError(location_of(t, file), "trigger: give periodic_hz or on_message");
    if (t["timeout_ms"]) {
      if (!t["on_message"]) throw ConfigError(location_of(t["timeout_ms"], file), "trigger: timeout_ms goes with on_message");
      c.trigger.timeout = millis(t["timeout_ms"], file, "timeout_ms");
      if (c.trigger.timeout.count() <= 0) throw ConfigError(location_of(t["timeout_ms"], file), "trigger: timeout_ms must be > 0");
    }
  }
  if (n["priority"]) c.priority = scalar_as<int>(n["priority"], file, "priority");
  if (const auto f = n["inject_fault"]) {
    require_map(f, file, "inject_fault");
    check_keys(f, {"after_ms", "mode"}, file, "inject_fault");
    if (!f["after_ms"] || !f["mode"]) throw ConfigError(location_of(f, file), "inject_fault: give after_ms and mode (throw or silence)");
    c.inject.after = millis(f["after_ms"], file, "inject_fault.after_ms");
    c.inject.mode = one_of(f["mode"], file, "inject_fault.mode", {"throw", "silence"}) == "throw" ? FaultInjection::Mode::kThrow
                                                                                              : FaultInjection::Mode::kSilence;
  }
  if (const auto e = n["on_error"]) {
    require_map(e, file, "on_error");
    check_keys(e, {"policy", "backoff_ms", "max_backoff_ms", "max_restarts", "reset_after_ms"}, file, "on_error");
    if (e["policy"]) {
      std::string p = one_of(e["policy"], file, "on_error.policy", {"restart", "disable", "stop"});
      c.fault.policy = p == "restart" ? FaultPolicy::kRestart : p == "disable" ? FaultPolicy::kDisable : FaultPolicy::kStop;
    }
    if (e["backoff_ms"]) c.fault.backoff = millis(e["backoff_ms"], file, "backoff_ms");
    if (e["max_backoff_ms"]) c.fault.max_backoff = millis(e["max_backoff_ms"], file, "max_backoff_ms");
    if (e["max_restarts"]) {
      c.fault.max_restarts = scalar_as<int>(e["max_restarts"], file, "max_restarts");
      if (c.fault.max_restarts < 0) throw ConfigError(location_of(e["max_restarts"], file), "max_restarts must be >= 0");
    }
    if (e["reset_after_ms"]) c.fault.reset_after = millis(e["reset_after_ms"], file, "reset_after_ms");
  }
  if (n["deadline_ms"]) {
    c.has_deadline = true;
    c.deadline = millis(n["deadline_ms"], file, "deadline_ms");
  }
  if (n["hung_ms"]) {
    c.has_hung = true;
    c.hung = millis(n["hung_ms"], file, "hung_ms");
  }
  if (c.has_deadline && c.has_hung && c.hung.count() > 0 && c.deadline > c.hung)
    throw ConfigError(location_of(n["deadline_ms"], file), "deadline_ms must not exceed hung_ms (an overrun comes before a hang)");
  if (n["log_level"]) c.log_level = one_of(n["log_level"], file, "log_level", kLogLevels);
  if (const auto r = n["remap"]) {
    require_map(r, file, "remap");
    for (const auto& kv : r) c.remap[kv.first.Scalar()] = scalar_as<std::string>(kv.second, file, "remap target");
  }
  if (const auto p = n["params"]) c.params.reset(p);
  return c;
}

}  // namespace

PipelineConfig PipelineConfig::parse(const std::string& text, const std::string& file,
                                     const std::vector<std::string>& extra_sections) {
  PipelineConfig cfg;
  cfg.file = file;
  cfg.extra_sections = extra_sections;
  YAML::Node root = load_yaml_string(text, file);
  cfg.root = root;
  if (!root.IsMap()) throw ConfigError(location_of(root, file), "a pipeline file must be a YAML map");
  std::vector<std::string> allowed = {"pipeline", "clock", "scheduler", "plugin_path", "log_level",
                                      "diagnostics", "watchdog", "topics", "components"};
  allowed.insert(allowed.end(), extra_sections.begin(), extra_sections.end());
  check_keys(root, allowed, file, "the pipeline file");
  if (root["pipeline"]) cfg.name = scalar_as<std::string>(root["pipeline"], file, "pipeline");
  if (root["clock"]) cfg.clock = one_of(root["clock"], file, "clock", {"simulated", "system"});
  if (const auto s = root["scheduler"]) {
    require_map(s, file, "scheduler");
    check_keys(s, {"mode", "threads", "spin_us", "realtime"}, file, "scheduler");
    if (s["mode"]) cfg.scheduler.mode = one_of(s["mode"], file, "scheduler.mode", {"deterministic", "realtime"});
    if (s["threads"]) {
      cfg.scheduler.threads = scalar_as<int>(s["threads"], file, "scheduler.threads");
      if (cfg.scheduler.threads < 1 || cfg.scheduler.threads > 64)
        throw ConfigError(location_of(s["threads"], file), "scheduler.threads must be in [1, 64]");
    }
    if (s["spin_us"]) {  // microseconds: finite, in [0, 1e6] (a worker spinning longer is a busy loop)
      const double us = scalar_as<double>(s["spin_us"], file, "scheduler.spin_us");
      if (!(us >= 0 && us <= 1e6))
        throw ConfigError(location_of(s["spin_us"], file), "scheduler.spin_us must be in [0, 1000000] (microseconds)");
      cfg.scheduler.spin = Duration(static_cast<std::int64_t>(us * 1e3));
    }
    if (const auto r = s["realtime"]) {
      require_map(r, file, "scheduler.realtime");
      check_keys(r, {"fifo_priority", "cpus", "lock_memory"}, file, "scheduler.realtime");
      cfg.scheduler.realtime_where = location_of(r, file);
      if (r["fifo_priority"]) {
        cfg.scheduler.fifo_priority = scalar_as<int>(r["fifo_priority"], file, "scheduler.realtime.fifo_priority");
        if (cfg.scheduler.fifo_priority < 0 || cfg.scheduler.fifo_priority > 99)
          throw ConfigError(location_of(r["fifo_priority"], file),
                            "scheduler.realtime.fifo_priority must be in [1, 99] (0: normal scheduling)");
      }
      if (const auto c = r["cpus"]) {
        if (!c.IsSequence() || c.size() == 0)
          throw ConfigError(location_of(c, file), "scheduler.realtime.cpus must be a non-empty list of CPU numbers");
        for (const auto& e : c) {
          const int cpu = scalar_as<int>(e, file, "scheduler.realtime.cpus entry");
          if (cpu < 0 || cpu >= 1024) throw ConfigError(location_of(e, file), "a CPU number must be in [0, 1023]");
          cfg.scheduler.cpus.push_back(cpu);
        }
      }
      if (r["lock_memory"]) cfg.scheduler.lock_memory = scalar_as<bool>(r["lock_memory"], file, "scheduler.realtime.lock_memory");
    }
  }
  if (cfg.scheduler.mode == "deterministic" && cfg.clock != "simulated")
    throw ConfigError(location_of(root["clock"] ? root["clock"] : root, file),
                      "the deterministic scheduler needs clock: simulated");
  if (cfg.scheduler.mode != "realtime" && root["scheduler"] && root["scheduler"]["realtime"])
    throw ConfigError(location_of(root["scheduler"]["realtime"], file),
                      "scheduler.realtime settings apply to the realtime scheduler only (mode: realtime)");
  if (cfg.scheduler.mode == "realtime" && cfg.clock != "system")
    throw ConfigError(location_of(root["clock"] ? root["clock"] : root, file),
                      "the realtime scheduler needs clock: system");
  const std::filesystem::path base = std::filesystem::path(file).parent_path();
  if (const auto pp = root["plugin_path"]) {
    if (!pp.IsSequence()) throw ConfigError(location_of(pp, file), "plugin_path must be a list of directories");
    for (const auto& e : pp) {
      std::filesystem::path p = scalar_as<std::string>(e, file, "plugin_path entry");
      cfg.plugin_path.push_back(p.is_absolute() ? p : base / p);
    }
  }
  if (root["log_level"]) cfg.log_level = one_of(root["log_level"], file, "log_level", kLogLevels);
  if (const auto d = root["diagnostics"]) {
    require_map(d, file, "diagnostics");
    check_keys(d, {"rate_hz"}, file, "diagnostics");
    if (d["rate_hz"]) cfg.diagnostics_rate_hz = positive(d["rate_hz"], file, "diagnostics.rate_hz");
  }
  if (const auto w = root["watchdog"]) {
    require_map(w, file, "watchdog");
    check_keys(w, {"hung_ms", "check_ms", "exit_grace_ms"}, file, "watchdog");
    if (w["hung_ms"]) cfg.watchdog.hung = millis(w["hung_ms"], file, "watchdog.hung_ms");
    if (w["check_ms"]) {
      cfg.watchdog.check = millis(w["check_ms"], file, "watchdog.check_ms");
      if (cfg.watchdog.check < std::chrono::milliseconds(1) || cfg.watchdog.check > std::chrono::seconds(1))
        throw ConfigError(location_of(w["check_ms"], file), "watchdog.check_ms must be in [1, 1000]");
    }
    if (w["exit_grace_ms"]) {
      cfg.watchdog.exit_grace = millis(w["exit_grace_ms"], file, "watchdog.exit_grace_ms");
      // At most 1.5 s: with the watchdog's 0.3 s margin a stop still ends within 2 s.
      if (cfg.watchdog.exit_grace < std::chrono::milliseconds(100) || cfg.watchdog.exit_grace > std::chrono::milliseconds(1500))
        throw ConfigError(location_of(w["exit_grace_ms"], file), "watchdog.exit_grace_ms must be in [100, 1500]");
    }
  }
  if (const auto t = root["topics"]) {
    require_map(t, file, "topics");
    for (const auto& kv : t) {
      require_map(kv.second, file, "topic '" + kv.first.Scalar() + "'");
      check_keys(kv.second, {"rate_hz", "timeout_ms", "max_delay_ms"}, file, "topic expectations");
      TopicExpectation e;
      if (kv.second["rate_hz"]) e.min_rate_hz = positive(kv.second["rate_hz"], file, "rate_hz");
      if (kv.second["timeout_ms"]) e.timeout = millis(kv.second["timeout_ms"], file, "timeout_ms");
      if (kv.second["max_delay_ms"]) e.max_delay = millis(kv.second["max_delay_ms"], file, "max_delay_ms");
      cfg.topics[kv.first.Scalar()] = e;
    }
  }
  const auto comps = root["components"];
  if (!comps) throw ConfigError({file, 1, 1}, "the pipeline file has no 'components' list");
  if (!comps.IsSequence()) throw ConfigError(location_of(comps, file), "'components' must be a list");
  for (const auto& c : comps) {
    ComponentConfig cc = parse_component(c, file);
    for (const auto& other : cfg.components)
      if (other.name == cc.name)
        throw ConfigError(location_of(c["name"], file), "component name '" + cc.name + "' is used twice (first at " +
                                                            other.where.str() + ")");
    cfg.components.push_back(std::move(cc));
  }
  return cfg;
}

PipelineConfig PipelineConfig::load(const std::filesystem::path& file, const std::vector<std::string>& extra) {
  std::ifstream in(file);
  if (!in) throw ConfigError({file.string(), 0, 0}, "cannot open pipeline file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse(ss.str(), file.string(), extra);
}

}  // namespace onestack::runtime
