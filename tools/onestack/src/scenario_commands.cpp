#include "scenario_commands.hpp"

#include "commands.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <atomic>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <mutex>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "onestack/runtime/pipeline.hpp"
#include "onestack/runtime/plugin_loader.hpp"
#include "onestack/runtime/scheduler.hpp"
#include "onestack/scenario/commonroad.hpp"
#include "onestack/scenario/scenario.hpp"
#include "onestack/topics.hpp"
#include "onestack/vehicles/vehicle.hpp"

namespace onestack::cli {

namespace fs = std::filesystem;
namespace rt = onestack::runtime;
using nlohmann::json;

namespace {

const char* kUsage =
    "usage: onestack scenario run FILE.yaml|FILE.xml... | DIR [--jobs N] [--out DIR] [--pipeline PIPELINE.yaml]\n"
    "                             [--vehicle NAME] [--json] [--plugin-path DIR] [--record]\n"
    "  runs each scenario once per vehicle it lists, on the deterministic scheduler; writes\n"
    "  DIR/<scenario>/<vehicle>/{result.json,report.html} and DIR/index.html (default DIR: scenario-reports)\n"
    "  --record: also DIR/<scenario>/<vehicle>/trip.mcap (onestack bag info, onestack replay)\n"
    "  FILE.xml: a CommonRoad scenario (2018b or 2020a), imported to DIR/commonroad/<benchmark>/{map.osm,scenario.yaml}\n";

struct Job {
  fs::path scenario_file;
  scenario::Scenario scenario;
  std::string vehicle;
  fs::path vehicle_file, report_dir;
  json result;
  std::string error;
  double wall_s = 0;
};

// The pipeline template: --pipeline, else closed_loop.yaml in configs/ above the scenario.
// A file anywhere (a downloaded CommonRoad scenario) falls back to the binary's own tree: the
// install prefix's share/onestack/configs or the source tree of a build.
fs::path find_pipeline(const fs::path& scenario) {
  for (fs::path d = fs::absolute(scenario).parent_path(); !d.empty() && d != d.root_path(); d = d.parent_path()) {
    if (fs::exists(d / "closed_loop.yaml")) return d / "closed_loop.yaml";
    if (fs::exists(d / "configs" / "closed_loop.yaml")) return d / "configs" / "closed_loop.yaml";
  }
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec)
    for (const fs::path& c : {exe.parent_path() / ".." / "share" / "onestack" / "configs" / "closed_loop.yaml",
                              exe.parent_path() / ".." / ".." / ".." / "configs" / "closed_loop.yaml"})
      if (fs::exists(c)) return c.lexically_normal();
  throw std::invalid_argument("no closed_loop.yaml found above " + scenario.string() + " (give --pipeline)");
}

// A scenario name as a folder name: letters, digits, '-', '_' and '.', never '..' or a path.
std::string folder_name(const std::string& name) {
  std::string out;
  for (char c : name) out += std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.' ? c : '_';
  if (out.empty() || out.find_first_not_of('.') == std::string::npos) out = "_" + out;
  if (out.front() == '.') out.front() = '_';
  return out;
}

void set_param(rt::ComponentConfig& c, const std::string& key, const std::string& value) {
  if (!c.params || !c.params.IsMap()) c.params = YAML::Node(YAML::NodeType::Map);
  c.params[key] = value;
}

}  // namespace

void fill_scenario_run(rt::PipelineConfig& cfg, rt::PluginRegistry& reg, const fs::path& scenario_file,
                       const scenario::Scenario& s, const fs::path& vehicle_file, const fs::path& report_dir) {
  // A LiDAR stage reads as many scans as the run's vehicle has LiDARs.
  std::size_t lidars = 0;
  for (const auto& m : onestack::vehicles::VehicleDescription::load(vehicle_file).sensors) lidars += m.type == "lidar";
  for (auto& c : cfg.components) {
    const rt::ComponentFactory* f = reg.try_find(c.component);
    if (!f) continue;  // Pipeline reports it with its place
    const rt::ParamSchema schema = f->schema();
    if (schema.find("scenario")) set_param(c, "scenario", fs::absolute(scenario_file).string());
    if (schema.find("vehicle")) set_param(c, "vehicle", vehicle_file.string());
    if (schema.find("rules")) set_param(c, "rules", s.rules);
    if (schema.find("lidar_count")) set_param(c, "lidar_count", std::to_string(lidars));
    if (schema.find("report_dir")) set_param(c, "report_dir", fs::absolute(report_dir).string());
    if (c.component == "lanelet2_map_loader") set_param(c, "file", fs::absolute(s.map).string());
  }
}

std::vector<fs::path> vehicle_search_dirs(const fs::path& pipeline) {
  // Vehicle names also resolve next to the pipeline and in the install tree.
  std::vector<fs::path> dirs;
  if (!pipeline.empty()) dirs.push_back(fs::absolute(pipeline).parent_path().parent_path() / "vehicles");
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    dirs.push_back((exe.parent_path() / ".." / "share" / "onestack" / "vehicles").lexically_normal());
    dirs.push_back((exe.parent_path() / ".." / ".." / ".." / "vehicles").lexically_normal());  // build tree
  }
  return dirs;
}

std::vector<std::string> trip_topics() {
  return {"sensors/lidar/*",    "localization/pose",    "vehicle/state",      "mission/request",
          "operator/command",   "map",                  "perception/objects", "perception/costmap",
          "prediction/objects", "mission/route",        "mission/status",     "maneuver/driving_area",
          "planning/trajectory", "guards/trajectory",   "control/command"};
}

namespace {

void run_job(Job& job, const fs::path& pipeline_file, rt::PluginRegistry& reg, bool record) {
  const auto t0 = std::chrono::steady_clock::now();
  try {
    rt::PipelineConfig cfg = rt::PipelineConfig::load(pipeline_file);
    if (record) {  // the trip recorder, last: docs/recording.md
      rt::ComponentConfig c;
      c.name = "trip_recorder";
      c.component = "mcap_recorder";
      c.where = cfg.components.empty() ? rt::SourceLocation{} : cfg.components.back().where;
      set_param(c, "file", fs::absolute(job.report_dir / "trip.mcap").string());
      set_param(c, "on_full", "wait");  // simulated time: never drop
      c.params["topics"] = YAML::Node(YAML::NodeType::Sequence);
      for (const auto& t : trip_topics()) c.params["topics"].push_back(t);
      // What `onestack replay trip.mcap` needs to run it again.
      for (const std::string& kv : {"pipeline=" + fs::absolute(pipeline_file).string(),
                                   "scenario=" + fs::absolute(job.scenario_file).string(), "vehicle=" + job.vehicle})
        c.params["metadata"].push_back(kv);
      cfg.components.push_back(std::move(c));
      // The recorder never overwrites a file: an earlier run's trip files go first.
      std::error_code ec;
      if (fs::is_directory(job.report_dir, ec))
        for (const auto& e : fs::directory_iterator(job.report_dir))
          if (e.path().extension() == ".mcap" && e.path().stem().string().rfind("trip", 0) == 0) fs::remove(e.path(), ec);
    }
    fill_scenario_run(cfg, reg, job.scenario_file, job.scenario, job.vehicle_file, job.report_dir);
    fs::remove(job.report_dir / "result.json");
    rt::Pipeline p(std::move(cfg), reg);
    topics::apply_topic_table(p);
    rt::make_scheduler(p.config().scheduler)->run(p, rt::from_seconds(job.scenario.duration_s));
    std::ifstream in(job.report_dir / "result.json");
    if (!in) throw std::runtime_error("the pipeline has no judge (sim_judge) writing " + (job.report_dir / "result.json").string());
    job.result = json::parse(in);
  } catch (const std::exception& e) {
    job.error = e.what();
  }
  job.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::string html_escape(const std::string& s) {
  std::string o;
  for (char c : s) o += c == '<' ? "&lt;" : c == '>' ? "&gt;" : c == '&' ? "&amp;" : c == '\'' ? "&#39;" : std::string(1, c);
  return o;
}

std::string bar(std::size_t done, std::size_t total) {
  const int width = 30;
  const int filled = total ? static_cast<int>(width * done / total) : width;
  return "[" + std::string(filled, '#') + std::string(width - filled, '.') + "] " + std::to_string(done) + "/" + std::to_string(total);
}

}  // namespace

int scenario_main(int argc, char** argv, std::ostream& out, std::ostream& err) {
  if (argc < 3 || std::string(argv[2]) != "run") {
    err << kUsage;
    return 2;
  }
  std::vector<fs::path> inputs, plugin_path;
  fs::path out_dir = "scenario-reports", pipeline;
  std::string only_vehicle;
  int jobs = 1;
  bool as_json = false, record = false;
  try {
    for (int i = 3; i < argc; ++i) {
      const std::string a = argv[i];
      auto value = [&]() -> std::string {
        if (i + 1 >= argc) throw std::invalid_argument(a + " needs a value");
        return argv[++i];
      };
      if (a == "--jobs") {
        const double n = parse_number(a, value(), 1, 64);
        if (n != std::floor(n)) throw std::invalid_argument("--jobs must be a whole number");
        jobs = static_cast<int>(n);
      }
      else if (a == "--out") out_dir = value();
      else if (a == "--pipeline") pipeline = value();
      else if (a == "--vehicle") only_vehicle = value();
      else if (a == "--plugin-path") plugin_path.emplace_back(value());
      else if (a == "--json") as_json = true;
      else if (a == "--record") record = true;
      else if (a.rfind("--", 0) == 0) throw std::invalid_argument("unknown option " + a);
      else inputs.emplace_back(a);
    }
    if (inputs.empty()) throw std::invalid_argument("no scenario given");
  } catch (const std::exception& e) {
    err << "error: " << e.what() << "\n" << kUsage;
    return 2;
  }
  std::vector<Job> work;
  try {
    std::vector<fs::path> files;
    for (const auto& in : inputs) {
      if (fs::is_directory(in)) {
        for (const auto& e : fs::directory_iterator(in))
          if (e.path().extension() == ".yaml" || e.path().extension() == ".xml") files.push_back(e.path());
      } else {
        files.push_back(in);
      }
    }
    std::sort(files.begin(), files.end());
    const fs::path pipeline_hint = files.empty() ? fs::path() : files.front();
    // CommonRoad files become a map and a scenario file of ours; every warning is shown.
    for (auto& f : files) {
      if (f.extension() != ".xml") continue;
      const auto imported = scenario::import_commonroad(f, "map.osm");
      const fs::path dir = out_dir / "commonroad" / folder_name(imported.name);
      fs::create_directories(dir);
      std::ofstream(dir / "map.osm") << imported.osm;
      std::ofstream(dir / "scenario.yaml") << imported.scenario_yaml;
      for (const auto& w : imported.warnings) err << "warning: " << w << "\n";
      f = dir / "scenario.yaml";
    }
    const std::vector<fs::path> vehicle_dirs = vehicle_search_dirs(pipeline);
    for (const auto& f : files) {
      scenario::Scenario s = scenario::Scenario::load(f);
      for (const auto& v : s.vehicles) {
        if (!only_vehicle.empty() && v != only_vehicle) continue;
        Job j;
        j.scenario_file = f;
        j.scenario = s;
        j.vehicle = v;
        j.vehicle_file = fs::absolute(s.vehicle_file(v, vehicle_dirs));
        j.report_dir = out_dir / folder_name(s.name) / fs::path(v).stem();
        work.push_back(std::move(j));
      }
    }
    if (work.empty()) throw std::invalid_argument("no scenario runs (check --vehicle)");
    if (pipeline.empty()) pipeline = find_pipeline(pipeline_hint);
  } catch (const std::exception& e) {
    err << "error: " << e.what() << "\n";
    return 2;
  }
  rt::PluginRegistry reg;
  reg.scan(rt::PluginRegistry::default_search_path(plugin_path));
  std::atomic<std::size_t> next{0}, done{0};
  std::mutex m;
  auto worker = [&] {
    for (std::size_t k = next++; k < work.size(); k = next++) {
      run_job(work[k], pipeline, reg, record);
      std::lock_guard lock(m);
      ++done;
      const auto& j = work[k];
      err << "\r" << bar(done, work.size()) << "  " << j.scenario.name << " / " << j.vehicle << "            " << std::flush;
    }
  };
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<std::thread> threads;
  for (int i = 0; i < std::min<int>(jobs, static_cast<int>(work.size())); ++i) threads.emplace_back(worker);
  for (auto& t : threads) t.join();
  err << "\n";
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // Table, summary and index.
  int failed = 0;
  double score_sum = 0;
  json summary = json::array();
  std::ostringstream table;
  table << std::left << std::setw(28) << "scenario" << std::setw(14) << "vehicle" << std::setw(8) << "score" << std::setw(10)
        << "complete" << std::setw(8) << "result" << "why (failed checks) / infractions\n";
  for (const auto& j : work) {
    const bool ok = j.error.empty() && j.result.value("passed", false);
    failed += !ok;
    std::string why;
    if (!j.error.empty()) {
      why = "ERROR: " + j.error;
    } else {
      score_sum += j.result["score"].get<double>();
      for (const auto& f : j.result["failed_checks"]) why += (why.empty() ? "" : "; ") + f.get<std::string>();
      if (why.empty())
        for (const auto& f : j.result["infractions"]) why += (why.empty() ? "" : ", ") + f["kind"].get<std::string>();
    }
    table << std::left << std::setw(28) << j.scenario.name << std::setw(14) << j.vehicle << std::setw(8)
          << (j.error.empty() ? std::to_string(j.result["score"].get<double>()).substr(0, 5) : "-") << std::setw(10)
          << (j.error.empty() ? std::to_string(100 * j.result["route_completion"].get<double>()).substr(0, 5) + "%" : "-")
          << std::setw(8) << (ok ? "PASS" : "FAIL") << (why.empty() ? "-" : why) << "\n";
    summary.push_back({{"scenario", j.scenario.name}, {"vehicle", j.vehicle}, {"passed", ok}, {"error", j.error},
                       {"wall_s", j.wall_s}, {"simulated_s", j.scenario.duration_s},
                       {"report", (j.report_dir / "report.html").string()}, {"result", j.result}});
  }
  // The judge's prediction check pooled over the runs (weighted by their samples).
  json prediction = nullptr;
  {
    json pooled = json::object();
    for (const char* key : {"h3", "h5", "turning_h3", "turning_h5"}) {
      double n = 0, ade = 0, fde = 0, min_fde = 0, miss = 0;
      for (const auto& j : work) {
        if (!j.error.empty() || !j.result.contains("prediction") || !j.result["prediction"].is_object()) continue;
        const auto& h = j.result["prediction"][key];
        const bool numbers = h.is_object() && h["n"].is_number() && h["ade_m"].is_number() && h["fde_m"].is_number() &&
                             h["min_fde_m"].is_number() && h["miss_rate"].is_number();
        if (!numbers) continue;  // no samples at this horizon (null), or not finite
        const double k = h["n"].get<double>();
        n += k, ade += k * h["ade_m"].get<double>(), fde += k * h["fde_m"].get<double>();
        min_fde += k * h["min_fde_m"].get<double>(), miss += k * h["miss_rate"].get<double>();
      }
      if (n > 0) pooled[key] = {{"n", n}, {"ade_m", ade / n}, {"fde_m", fde / n}, {"min_fde_m", min_fde / n}, {"miss_rate", miss / n}};
    }
    if (!pooled.empty()) prediction = pooled;
  }
  // nuPlan's final score: the plain mean over the runs (a run that errored scores 0).
  const double mean_score = work.empty() ? 0 : score_sum / static_cast<double>(work.size());
  fs::create_directories(out_dir);
  std::ofstream(out_dir / "summary.json") << summary.dump(2) << "\n";
  {
    std::ofstream idx(out_dir / "index.html");
    idx << "<!DOCTYPE html><html><head><meta charset='utf-8'><title>onestack scenarios</title><style>body{font-family:sans-serif}"
           "td,th{padding:3px 10px;border-bottom:1px solid #ddd}</style></head><body><h1>onestack scenarios</h1><table>"
           "<tr><th>scenario</th><th>vehicle</th><th>score</th><th>result</th><th>failed checks</th></tr>";
    for (const auto& j : work) {
      const bool ok = j.error.empty() && j.result.value("passed", false);
      // The link as a plain string: streaming a path would quote it.
      idx << "<tr><td><a href='" << html_escape((fs::path(folder_name(j.scenario.name)) / fs::path(j.vehicle).stem() / "report.html").generic_string())
          << "'>" << html_escape(j.scenario.name)
          << "</a></td><td>" << html_escape(j.vehicle) << "</td><td>" << (j.error.empty() ? j.result["score"].dump() : "-") << "</td><td>"
          << (ok ? "PASS" : "FAIL") << "</td><td>";
      if (!j.error.empty()) idx << "error: " << html_escape(j.error);
      else
        for (const auto& f : j.result["failed_checks"]) idx << html_escape(f.get<std::string>()) << "<br>";
      idx << "</td></tr>";
    }
    idx << "</table><p>mean score " << std::fixed << std::setprecision(4) << mean_score << ", " << work.size() - failed << " of "
        << work.size() << " passed</p></body></html>\n";
  }
  if (as_json) {
    out << json{{"runs", summary}, {"failed", failed}, {"passed", static_cast<int>(work.size()) - failed}, {"mean_score", mean_score},
                {"wall_s", wall}, {"prediction", prediction}}.dump(2) << "\n";
  } else {
    out << table.str() << work.size() - failed << " passed, " << failed << " failed, mean score " << std::fixed << std::setprecision(4)
        << mean_score << "  (" << std::setprecision(1) << wall << " s wall)\n";
    if (prediction.is_object()) {
      out << "prediction (judge, pooled):";
      for (const auto& [key, h] : prediction.items())
        out << "  " << key << ": n " << h["n"].get<double>() << " ADE " << std::setprecision(2) << h["ade_m"].get<double>() << " FDE "
            << h["fde_m"].get<double>() << " minFDE " << h["min_fde_m"].get<double>() << " miss " << std::setprecision(3)
            << h["miss_rate"].get<double>() << std::setprecision(1);
      out << "\n";
    }
    out << "reports: " << fs::absolute(out_dir / "index.html").string() << "\n";
  }
  return failed ? 1 : 0;
}

}  // namespace onestack::cli
