// The scenario suite in closed loop: every shipped scenario passes for the car and the
// shuttle, runs are reproducible, and bad scenario files name their place.
#include <map>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "onestack/runtime/error.hpp"
#include "onestack/scenario/scenario.hpp"
#include "test_support.hpp"

using namespace onestack;
using nlohmann::json;

namespace {
std::string read(const std::filesystem::path& f) {
  std::ifstream in(f);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
const std::filesystem::path kOut = std::filesystem::temp_directory_path() / "onestack_scenario_test";
}  // namespace

// The suite's baseline (tests/scenario_baseline.json, recorded from the stack as it was):
// later work may raise it, never lower it. Failing runs are expected and listed with why.
TEST_CASE("the whole suite runs for the car and the shuttle, no worse than the recorded baseline") {
  const auto dir = test::source_dir() / "configs" / "scenarios";
  auto r = test::run_onestack("scenario run \"" + dir.string() + "\" --jobs 2 --out \"" + (kOut / "suite").string() + "\" --json");
  INFO(r.err);
  REQUIRE((r.exit_code == 0 || r.exit_code == 1));
  const json out = json::parse(r.out);
  json summary = json::parse(read(kOut / "suite" / "summary.json"));
  const json baseline = json::parse(read(test::source_dir() / "tests" / "scenario_baseline.json"));
  CHECK(summary.size() >= baseline["runs"].get<std::size_t>());
  std::set<std::string> vehicles, scenarios;
  int passed = 0;
  double sum = 0;
  for (const auto& run : summary) {
    INFO(run["scenario"] << " / " << run["vehicle"] << ": " << run["error"]);
    CHECK(run["error"] == "");  // every run completes and is scored
    CHECK(std::filesystem::exists(run["report"].get<std::string>()));
    // A run passes exactly when the judge lists no failed check.
    CHECK(run["passed"] == run["result"]["failed_checks"].empty());
    // The LiDAR stack causes no collision; the judge checked perception and drew it.
    CHECK(run["result"]["measures"]["at_fault_collisions"] == 0);
    CHECK(run["result"]["perception"].is_object());
    CHECK(read(run["report"].get<std::string>()).find("Costmap at the end") != std::string::npos);
    passed += run["passed"].get<bool>();
    sum += run["result"]["score"].get<double>();
    vehicles.insert(run["vehicle"]);
    scenarios.insert(run["scenario"]);
  }
  CHECK(out["passed"] == passed);
  CHECK(out["mean_score"].get<double>() == Approx(sum / summary.size()));
  CHECK(r.exit_code == (passed == static_cast<int>(summary.size()) ? 0 : 1));
  CHECK(out["mean_score"].get<double>() >= baseline["mean_score"].get<double>() - 1e-4);
  CHECK(passed >= baseline["passed"].get<int>());
  CHECK(vehicles == std::set<std::string>{"cocar", "ez10_shuttle"});
  for (const char* s : {"lane_follow_curve", "red_light_stop", "pedestrian_crosswalk", "parked_car_block", "slower_lead",
                        "unprotected_turn", "lane_follow_curve_left", "red_light_stop_left"})
    CHECK(scenarios.count(s));
  // The index links open the reports (no quotes inside the href).
  const std::string index = read(kOut / "suite" / "index.html");
  CHECK(index.find("href='lane_follow_curve/cocar/report.html'") != std::string::npos);
  CHECK(index.find("href='\"") == std::string::npos);
  CHECK(index.find("mean score") != std::string::npos);
}

TEST_CASE("a scenario run is reproducible byte for byte") {
  const auto file = test::source_dir() / "configs" / "scenarios" / "unprotected_turn.yaml";
  for (const char* out : {"a", "b"}) {
    auto r = test::run_onestack("scenario run \"" + file.string() + "\" --vehicle cocar --out \"" + (kOut / out).string() + "\"");
    REQUIRE((r.exit_code == 0 || r.exit_code == 1));  // scored (passed or not), no error
  }
  const std::string a = read(kOut / "a" / "unprotected_turn" / "cocar" / "result.json");
  const std::string b = read(kOut / "b" / "unprotected_turn" / "cocar" / "result.json");
  CHECK(a.size() > 500);
  CHECK(a == b);
  CHECK(read(kOut / "a" / "unprotected_turn" / "cocar" / "report.html") ==
        read(kOut / "b" / "unprotected_turn" / "cocar" / "report.html"));
}

TEST_CASE("the controller is a one-line swap: the trajectory controller in place of pure pursuit") {
  const auto pipeline = test::source_dir() / "configs" / "closed_loop.yaml";
  std::string text = read(pipeline);
  REQUIRE(test::replace_first(text, "component: pure_pursuit", "component: trajectory_controller"));  // the shipped controller
  const auto swapped = test::write_pipeline_copy(text, kOut / "closed_loop_trajectory_controller.yaml");  // the copy sits elsewhere
  const auto file = test::source_dir() / "configs" / "scenarios" / "lane_follow_curve.yaml";
  std::map<std::string, json> results;
  for (const auto& [name, p] : {std::pair{"default", pipeline}, std::pair{"swapped", swapped}}) {
    for (const char* vehicle : {"cocar", "ez10_shuttle"}) {
      auto r = test::run_onestack("scenario run \"" + file.string() + "\" --vehicle " + vehicle + " --out \"" + (kOut / name).string() +
                                  "\" --pipeline \"" + p.string() + "\" --json");
      INFO(name << " / " << vehicle << ": " << r.err);
      REQUIRE((r.exit_code == 0 || r.exit_code == 1));  // scored
      results[std::string(name) + "/" + vehicle] = json::parse(r.out)["runs"][0]["result"];
    }
  }
  // both controllers drive the curve; the trajectory controller within its acceptance
  // (lateral RMS <= 0.05 m, max <= 0.20 m) and comfortably; a different controller drove
  for (const char* vehicle : {"cocar", "ez10_shuttle"}) {
    INFO(vehicle);
    const auto& t = results[std::string("swapped/") + vehicle];
    CHECK(t["passed"] == true);
    CHECK(t["measures"]["control_error_rms_m"].get<double>() <= 0.05);
    CHECK(t["measures"]["control_error_max_m"].get<double>() <= 0.20);
    CHECK(results[std::string("default/") + vehicle]["measures"]["control_error_rms_m"] != t["measures"]["control_error_rms_m"]);
  }
}

TEST_CASE("the planner is a one-line swap: the PSO planner drives the curve") {
  // The shipped pipeline with its planner line set to pso_planner (and the trajectory
  // controller, which the PSO planner is measured with in docs/performance.md).
  std::string text = read(test::source_dir() / "configs" / "closed_loop.yaml");
  REQUIRE(test::replace_first(text, "component: centerline_planner", "component: pso_planner"));
  REQUIRE(test::replace_first(text, "component: pure_pursuit", "component: trajectory_controller"));
  const auto swapped = test::write_pipeline_copy(text, kOut / "closed_loop_pso.yaml");
  for (const char* scenario : {"lane_follow_curve", "red_light_stop"}) {
    const auto file = test::source_dir() / "configs" / "scenarios" / (std::string(scenario) + ".yaml");
    auto r = test::run_onestack("scenario run \"" + file.string() + "\" --out \"" + (kOut / "pso").string() + "\" --pipeline \"" +
                                swapped.string() + "\" --json");
    INFO(scenario << ": " << r.err);
    REQUIRE((r.exit_code == 0 || r.exit_code == 1));
    const json out = json::parse(r.out);
    REQUIRE(out["runs"].size() == 2);  // the car and the shuttle
    for (const auto& run : out["runs"]) {
      INFO(run["vehicle"]);
      CHECK(run["result"]["passed"] == true);  // both vehicles: the route, comfortably, no infraction
      CHECK(run["result"]["measures"]["red_light_violations"] == 0);
      CHECK(run["result"]["measures"]["at_fault_collisions"] == 0);
    }
  }
}

TEST_CASE("the judge fails a run that breaks the rules") {
  // The same red-light scenario with the light never turning green and a short duration:
  // the route cannot be completed, and the run must be reported as failed, not crash.
  const auto tmp = kOut / "stuck.yaml";
  std::filesystem::create_directories(kOut);
  std::ofstream(tmp) << "scenario: stuck\nmap: " << (test::source_dir() / "configs/maps/town_right.osm").string()
                     << "\nvehicles: [cocar]\nduration_s: 30\nego: {start: {x: -200, y: -5.25, yaw_deg: 0}, goals: [{x: 100, y: -5.25}]}\n"
                        "lights: {default: red}\n";
  auto r = test::run_onestack("scenario run \"" + tmp.string() + "\" --out \"" + (kOut / "stuck").string() +
                              "\" --pipeline \"" + (test::source_dir() / "configs" / "closed_loop.yaml").string() + "\" --json");
  CHECK(r.exit_code == 1);
  json j = json::parse(r.out);
  CHECK(j["failed"] == 1);
  const auto& res = j["runs"][0]["result"];
  CHECK(res["passed"] == false);
  CHECK(res["measures"]["red_light_violations"] == 0);  // it waited at the line
  CHECK(res["route_completion"].get<double>() < 0.95);
}

TEST_CASE("bad scenario files fail with file:line:column") {
  auto error = [](const std::string& text) {
    try {
      scenario::Scenario::parse(text, "s.yaml");
    } catch (const runtime::ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string ok = "scenario: x\nmap: m.osm\nego: {start: {x: 0, y: 0}, goals: [{x: 1, y: 1}]}\n";
  CHECK(error(ok).empty());
  CHECK(error(ok + "wheather: rain\n").rfind("s.yaml:4:1: unknown key 'wheather' in the scenario file", 0) == 0);
  CHECK(error(ok + "actors: [{id: a, type: tank, start: {x: 0, y: 0}}]\n") ==
        "s.yaml:4:24: actor type: 'tank' is not one of parked_car, vehicle, pedestrian, static_object, cyclist, replay");
  CHECK(error(ok + "duration_s: -5\n").rfind("s.yaml:4:13: duration_s = -5 is out of range", 0) == 0);
  CHECK(error(ok + "actors: [{id: p, type: pedestrian}]\n") == "s.yaml:4:10: pedestrian 'p' needs a path");
  CHECK(error(ok + "lights: {programs: [{id: 1, phases: [{state: blue, duration_s: 3}]}]}\n") ==
        "s.yaml:4:46: light state: 'blue' is not one of red, amber, green, red_amber");
  CHECK(error("scenario: x\nego: {start: {x: 0, y: 0}, goals: []}\n").rfind("s.yaml:", 0) == 0);
  // The judge's keys: a waiver needs a known metric and a reason; scripts are checked too.
  CHECK(error(ok + "expect: {waive: {metric: ego_is_comfortable}}\n") == "s.yaml:4:17: expect.waive needs a metric and a written reason");
  CHECK(error(ok + "expect: {waive: {metric: style, reason: because it looks odd}}\n").rfind("s.yaml:4:26: waive metric: 'style' is not one of", 0) == 0);
  CHECK(error(ok + "expect: {waive: {metric: ego_is_comfortable, reason: no}}\n") ==
        "s.yaml:4:54: expect.waive.reason must say why (at least 10 characters)");
  CHECK(error(ok + "expect: {reference_progress_m: -3}\n").rfind("s.yaml:4:32: reference_progress_m = -3 is out of range", 0) == 0);
  CHECK(error("scenario: x\nmap: m.osm\nego: {start: {x: 0, y: 0}, goals: [{x: 1, y: 1}], script: [{accel: 2}]}\n") ==
        "s.yaml:3:60: a script segment needs duration_s");
  // Actors' cues, sensors, replays and goal regions.
  CHECK(error(ok + "actors: [{id: a, type: vehicle, start: {x: 0, y: 0}, goals: [{x: 9, y: 0}], lane_change: {at_s: 2, to: up}}]\n")
            .rfind("s.yaml:4:104: lane_change.to: 'up' is not one of left, right", 0) == 0);
  CHECK(error(ok + "actors: [{id: p, type: parked_car, start: {x: 0, y: 0}, brake: {at_s: 1, decel: 5}}]\n") ==
        "s.yaml:4:64: brake is for vehicles and cyclists");
  CHECK(error(ok + "sensors: {gnss_outages_s: [5, 3]}\n") == "s.yaml:4:27: gnss_outages_s: each window must end after it starts");
  CHECK(error(ok + "sensors: {gnss_float_s: [5]}\n") == "s.yaml:4:25: gnss_float_s must be a list of start, end pairs");
  CHECK(error(ok + "actors: [{id: r, type: replay, trajectory: [{t: 1, x: 0, y: 0}, {t: 1, x: 1, y: 0}]}]\n") ==
        "s.yaml:4:69: trajectory times must increase");
  CHECK(error(ok + "actors: [{id: r, type: replay}]\n") == "s.yaml:4:10: replay actor 'r' needs a trajectory");
  CHECK(error("scenario: x\nmap: m.osm\nego: {start: {x: 0, y: 0}, goals: [{x: 1, y: 1}], goal_region: {time_s: [5, 2]}}\n") ==
        "s.yaml:3:73: time_s: high is below low");
  CHECK(error("scenario: x\nmap: m.osm\nego: {start: {x: 0, y: 0}, goals: [{x: 1, y: 1}], script: [{duration_s: 1, warp: 9}]}\n")
            .rfind("s.yaml:3:76: unknown key 'warp' in a script segment", 0) == 0);
}

TEST_CASE("onestack scenario run takes CommonRoad files: the same table and report, CommonRoad's success") {
  const auto file = test::source_dir() / "tests" / "commonroad" / "ZAM_Straight-1_1_T-1.xml";
  auto r = test::run_onestack("scenario run \"" + file.string() + "\" --out \"" + (kOut / "cr").string() + "\" --json");
  INFO(r.err);
  REQUIRE((r.exit_code == 0 || r.exit_code == 1));
  const json out = json::parse(r.out);
  REQUIRE(out["runs"].size() == 1);
  const auto& run = out["runs"][0];
  CHECK(run["error"] == "");
  CHECK(run["scenario"] == "ZAM_Straight-1_1_T-1");
  CHECK(run["result"]["commonroad"]["goal_reached"] == true);
  const double at = run["result"]["commonroad"]["reached_at_s"].get<double>();
  CHECK(at >= 10.0);  // the goal's time interval is [10 s, 30 s]
  CHECK(at <= 30.0);
  CHECK(std::filesystem::exists(run["report"].get<std::string>()));
  CHECK(std::filesystem::exists(kOut / "cr" / "commonroad" / "ZAM_Straight-1_1_T-1" / "map.osm"));
  // The warnings name what was not imported, with the line.
  CHECK(r.err.find("ZAM_Straight-1_1_T-1.xml:52: intersection 400 not imported") != std::string::npos);
  // The table, as for our own scenarios.
  auto t = test::run_onestack("scenario run \"" + file.string() + "\" --out \"" + (kOut / "cr_table").string() + "\"");
  CHECK(t.out.find("ZAM_Straight-1_1_T-1") != std::string::npos);
  CHECK(t.out.find("mean score") != std::string::npos);
}

TEST_CASE("a bad CommonRoad file: a clear error with the place, nothing run") {
  const auto bad = kOut / "bad_cr.xml";
  std::filesystem::create_directories(kOut);
  std::ofstream(bad) << "<?xml version='1.0'?>\n<commonRoad commonRoadVersion='2020a' benchmarkID='X'>\n</commonRoad>\n";
  std::filesystem::remove_all(kOut / "bad_cr_out");
  auto r = test::run_onestack("scenario run \"" + bad.string() + "\" --out \"" + (kOut / "bad_cr_out").string() + "\"");
  CHECK(r.exit_code == 2);
  CHECK(r.err.find("bad_cr.xml:2: the root has no timeStepSize") != std::string::npos);
  CHECK(!std::filesystem::exists(kOut / "bad_cr_out" / "index.html"));
}
