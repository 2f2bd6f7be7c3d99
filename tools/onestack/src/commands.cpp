#include "commands.hpp"

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "dds_commands.hpp"
#include "json_report.hpp"
#include "map_commands.hpp"
#include "bag_commands.hpp"
#include "lidar_commands.hpp"
#include "scenario_commands.hpp"
#include "onestack/runtime/numbers.hpp"
#include "onestack/runtime/pipeline.hpp"
#include "onestack/runtime/plugin_loader.hpp"
#include "onestack/runtime/scheduler.hpp"
#include "onestack/runtime/version.hpp"
#include "onestack/topics.hpp"

namespace onestack::cli {

using nlohmann::json;
namespace rt = onestack::runtime;

namespace {

std::atomic<rt::Pipeline*> g_running{nullptr};
std::atomic<bool> g_interrupted{false};

extern "C" void on_signal(int) {
  g_interrupted.store(true);
  if (rt::Pipeline* p = g_running.load()) p->request_stop(0);
}

const char* kUsage =
    "usage: onestack <command> [options]\n"
    "  run PIPELINE.yaml [--duration SEC]   run a pipeline (Ctrl-C stops cleanly)\n"
    "  check PIPELINE.yaml                  validate YAML, plugins, parameters, wiring\n"
    "  plugins                              list plugins found and their components\n"
    "  describe NAME                        parameters of a component (or of a plugin's components)\n"
    "  map info|route|render MAP ...        HD map: counts and issues, routes, SVG (onestack map for usage)\n"
    "  scenario run FILE...|DIR [--jobs N]  closed-loop scenarios on the simulator, scores and reports\n"
    "  lidar segment|bench SCAN.bin ...     ground and clusters of KITTI-format scans (onestack lidar for usage)\n"
    "  bag info|echo FILE.mcap ...          recordings: channels, counts, rates; messages as JSON\n"
    "  replay FILE.mcap --pipeline P ...    re-run components on a recording and compare (onestack replay for usage)\n"
    "  topics | echo TOPIC | monitor | send external tools over DDS (onestack topics --help)\n"
    "options: --json  --plugin-path DIR (repeatable)  --duration SEC\n";

void print_error(const Options& o, std::ostream& out, std::ostream& err, const std::exception& e) {
  err << "error: " << e.what() << "\n";
  if (o.json) out << json{{"ok", false}, {"error", error_json(e)}}.dump(2) << "\n";
}

// Loads plugins from --plugin-path, the pipeline's plugin_path, the environment and the prefix.
void scan(rt::PluginRegistry& reg, const Options& o, const std::vector<std::filesystem::path>& from_yaml) {
  std::vector<std::filesystem::path> extra = o.plugin_path;
  extra.insert(extra.end(), from_yaml.begin(), from_yaml.end());
  reg.scan(rt::PluginRegistry::default_search_path(extra));
}

std::unique_ptr<rt::Pipeline> build(const Options& o, rt::PluginRegistry& reg) {
  if (o.args.empty()) throw rt::ConfigError({}, "missing PIPELINE.yaml");
  rt::PipelineConfig cfg = rt::PipelineConfig::load(o.args[0]);
  scan(reg, o, cfg.plugin_path);
  auto p = std::make_unique<rt::Pipeline>(std::move(cfg), reg);
  topics::apply_topic_table(*p);
  return p;
}

std::string pad(const std::string& s, std::size_t n) { return s.size() >= n ? s + " " : s + std::string(n - s.size(), ' '); }

}  // namespace

int cmd_check(const Options& o, std::ostream& out, std::ostream& err) {
  rt::PluginRegistry reg;
  try {
    auto p = build(o, reg);
    if (o.json) {
      json j = pipeline_json(*p);
      j["ok"] = true;
      out << j.dump(2) << "\n";
    } else {
      out << "ok: " << o.args[0] << " (" << p->slots().size() - 1 << " components, " << p->topics().size()
          << " topics, scheduler " << p->config().scheduler.mode << ", clock " << p->config().clock << ")\n";
      for (const auto& s : p->slots())
        out << "  " << pad(s->name(), 24) << pad(s->factory_name(), 24) << pad(s->stage(), 14) << s->trigger().str()
            << (s->trigger().kind == rt::Trigger::Kind::kOnMessage ? " <- " + s->input_topic(s->trigger().port) : "")
            << "\n";
      for (const auto& w : p->report().warnings) out << "warning: " << w << "\n";
    }
    return 0;
  } catch (const std::exception& e) {
    print_error(o, out, err, e);
    return 2;
  }
}

int cmd_run(const Options& o, std::ostream& out, std::ostream& err) {
  // From the start: building a large pipeline takes a while, and a Ctrl-C then must count.
  InterruptScope signals;
  rt::PluginRegistry reg;
  std::unique_ptr<rt::Pipeline> p;
  try {
    p = build(o, reg);
  } catch (const std::exception& e) {
    print_error(o, out, err, e);
    return 2;
  }
  for (const auto& w : p->report().warnings) err << "warning: " << w << "\n";
  auto sched = rt::make_scheduler(p->config().scheduler);
  // The watchdog's last resort: a stop was asked for, but a hung step keeps the
  // scheduler from ending the run (deterministic: it runs on this thread).
  p->set_hang_handler([](const std::string& why) {
    std::fprintf(stderr, "error: %s; exiting (exit 3)\n", why.c_str());
    std::fflush(nullptr);
    std::_Exit(3);
  });
  signals.stop_on_interrupt(p.get());
  rt::RunStats stats;
  try {
    stats = sched->run(*p, rt::from_seconds(o.duration_s));
  } catch (const std::exception& e) {
    signals.stop_on_interrupt(nullptr);
    print_error(o, out, err, e);
    return 2;
  }
  signals.stop_on_interrupt(nullptr);
  const rt::DiagnosticSummary diag = p->diagnostics(p->clock().now());
  const int code = stats.abandoned.empty() ? p->exit_code() : 3;
  if (o.json) {
    json j = pipeline_json(*p);
    j["ok"] = code == 0;
    j["exit_code"] = code;
    j["events"] = stats.events;
    j["missed_ticks"] = stats.missed_ticks;
    j["wall_s"] = stats.wall_seconds;
    j["end_time_s"] = rt::to_seconds(stats.end_time);
    j["abandoned"] = stats.abandoned;
    j["diagnostics"] = to_json(diag);
    out << j.dump(2) << "\n";
  } else {
    out << "ran " << o.args[0] << ": " << stats.events << " steps in " << std::fixed << std::setprecision(3)
        << stats.wall_seconds << " s wall, pipeline time " << rt::to_seconds(stats.end_time) << " s; overall "
        << rt::to_string(diag.overall) << "\n";
    for (const auto& c : diag.components)
      out << "  " << pad(c.name, 24) << pad(rt::to_string(c.level), 7) << c.message << "\n";
    if (code != 0 && stats.abandoned.empty()) err << "error: pipeline stopped by a fault policy (exit " << code << ")\n";
  }
  if (!stats.abandoned.empty()) {
    // Their threads are still inside step(): destroying the pipeline or unloading the
    // plugins would pull memory and code from under them. End the process here.
    std::string names;
    for (const auto& n : stats.abandoned) names += (names.empty() ? "" : ", ") + n;
    err << "error: still inside step() at the end of the run (hung): " << names << "; exiting (exit 3)\n";
    out.flush();
    err.flush();
    std::fflush(nullptr);
    std::_Exit(3);
  }
  return code;
}

int cmd_plugins(const Options& o, std::ostream& out, std::ostream& err) {
  rt::PluginRegistry reg;
  scan(reg, o, {});
  if (o.json) {
    json plugins = json::array();
    for (const auto& p : reg.plugins()) plugins.push_back(to_json(p));
    json searched = json::array();
    for (const auto& s : reg.searched()) searched.push_back(s.string());
    out << json{{"runtime_version", ONESTACK_VERSION}, {"search_path", searched}, {"plugins", plugins}}.dump(2) << "\n";
    return 0;
  }
  out << "search path:\n";
  for (const auto& s : reg.searched()) out << "  " << s.string() << "\n";
  for (const auto& p : reg.plugins()) {
    out << (p.accepted ? "plugin " : "REFUSED ") << p.name << "  (" << p.file.string() << ")\n";
    if (!p.accepted) out << "  reason: " << p.refusal << "\n";
    for (const auto* f : p.factories) out << "  " << pad(f->name, 28) << pad(f->stage, 14) << f->description << "\n";
  }
  return 0;
}

int cmd_describe(const Options& o, std::ostream& out, std::ostream& err) {
  if (o.args.empty()) {
    err << "error: describe needs a component or plugin name\n";
    return 2;
  }
  rt::PluginRegistry reg;
  scan(reg, o, {});
  std::vector<std::pair<const rt::ComponentFactory*, const rt::PluginInfo*>> chosen;
  for (const auto& p : reg.plugins())
    for (const auto* f : p.factories)
      if (o.args[0] == f->name || o.args[0] == p.name) chosen.emplace_back(f, &p);
  if (chosen.empty()) {
    try {
      reg.find(o.args[0]);
    } catch (const std::exception& e) {
      print_error(o, out, err, e);
    }
    return 2;
  }
  json all = json::array();
  for (const auto& [f, p] : chosen) {
    const rt::ParamSchema schema = f->schema();
    if (o.json) {
      json params = json::array();
      for (const auto& s : schema.specs()) params.push_back(to_json(s));
      all.push_back({{"component", f->name}, {"stage", f->stage}, {"description", f->description},
                     {"plugin", p->name}, {"file", p->file.string()}, {"params", params}});
      continue;
    }
    out << f->name << "  [" << f->stage << "]  from " << p->name << " (" << p->file.string() << ")\n  "
        << f->description << "\n";
    if (schema.specs().empty()) out << "  (no parameters)\n";
    for (const auto& s : schema.specs()) {
      out << "  " << pad(s.name, 22) << pad(rt::to_string(s.type), 10) << "default " << rt::to_string(s.default_value);
      if (!s.unit.empty()) out << " " << s.unit;
      if (s.min || s.max)
        out << "  range [" << (s.min ? std::to_string(*s.min) : "-inf") << ", "
            << (s.max ? std::to_string(*s.max) : "inf") << "]";
      out << "\n      " << s.description << "\n";
    }
  }
  if (o.json) out << (all.size() == 1 ? all[0] : all).dump(2) << "\n";
  return 0;
}

InterruptScope::InterruptScope() {
  g_interrupted.store(false);
  old_int_ = std::signal(SIGINT, on_signal);
  old_term_ = std::signal(SIGTERM, on_signal);
}

InterruptScope::~InterruptScope() {
  g_running.store(nullptr);
  std::signal(SIGINT, old_int_);
  std::signal(SIGTERM, old_term_);
}

void InterruptScope::stop_on_interrupt(rt::Pipeline* pipeline) {
  g_running.store(pipeline);
  if (pipeline && g_interrupted.load()) pipeline->request_stop(0);
}

bool interrupted() { return g_interrupted.load(); }

double parse_number(const std::string& option, const std::string& text, double lo, double hi) {
  const auto v = rt::parse_double(text);
  if (!v || !(*v >= lo && *v <= hi))
    throw std::invalid_argument(option + ": '" + text + "' is not a number in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return *v;
}

int main_entry(int argc, char** argv, std::ostream& out, std::ostream& err) {
  if (argc < 2) {
    err << kUsage;
    return 2;
  }
  const std::string cmd = argv[1];
  if (cmd == "-h" || cmd == "--help" || cmd == "help") {
    out << kUsage;
    return 0;
  }
  if (cmd == "map") return map_main(argc, argv, out, err);
  if (cmd == "lidar") return lidar_main(argc, argv, out, err);
  if (cmd == "scenario") return scenario_main(argc, argv, out, err);
  if (cmd == "bag") return bag_main(argc, argv, out, err);
  if (cmd == "replay") return replay_main(argc, argv, out, err);
  if (cmd == "topics" || cmd == "echo" || cmd == "monitor" || cmd == "send") return dds_main(argc, argv, out, err);
  if (cmd == "--version") {
    out << "onestack " << ONESTACK_VERSION << "\n";
    return 0;
  }
  Options o;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](const char* name) -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(std::string(name) + " needs a value");
      return argv[++i];
    };
    try {
      if (a == "--json") o.json = true;
      else if (a == "--duration") o.duration_s = parse_number("--duration", value("--duration"), 0, 1e9);
      else if (a == "--plugin-path") o.plugin_path.emplace_back(value("--plugin-path"));
      else if (a.rfind("--", 0) == 0) throw std::invalid_argument("unknown option " + a);
      else o.args.push_back(a);
    } catch (const std::exception& e) {
      err << "error: " << e.what() << "\n" << kUsage;
      return 2;
    }
  }
  if (cmd == "run") return cmd_run(o, out, err);
  if (cmd == "check") return cmd_check(o, out, err);
  if (cmd == "plugins") return cmd_plugins(o, out, err);
  if (cmd == "describe") return cmd_describe(o, out, err);
  err << "error: unknown command '" << cmd << "'\n" << kUsage;
  return 2;
}

}  // namespace onestack::cli
