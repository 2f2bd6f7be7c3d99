// Mission control (docs/mission.md, plugins/mission/route_mission): the behaviour tree's
// preparation steps hold a mission back and fail it with the reason; the tree is the
// pipeline's YAML file to change; requests during the run (ego.missions) are answered as
// the scenario expects; a trip starts with the route and stops on arrival.
#include <filesystem>
#include <fstream>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "test_support.hpp"

using json = nlohmann::json;
using namespace onestack;

namespace {
const std::filesystem::path kOut = std::filesystem::temp_directory_path() / "onestack_mission_control";

// The shipped pipeline with the mission line replaced by `mission_line` (and `from` by `to`).
std::filesystem::path pipeline_with(const std::string& name, const std::string& mission_line, const std::string& from = "",
                                    const std::string& to = "") {
  std::string text = test::read_text(test::source_dir() / "configs" / "closed_loop.yaml");
  REQUIRE(test::replace_first(text, "{name: mission, component: route_mission}", mission_line));
  if (!from.empty()) REQUIRE(test::replace_first(text, from, to));
  return test::write_pipeline_copy(text, kOut / (name + "_pipeline.yaml"));
}

// lane_follow_curve with `missions` (ego.missions entries) added, written under kOut.
std::string curve_with_missions(const std::string& name, const std::string& missions) {
  std::filesystem::create_directories(kOut);
  std::string text = test::read_text(test::source_dir() / "configs" / "scenarios" / "lane_follow_curve.yaml");
  REQUIRE(test::replace_first(text, "map: ../maps/town_right.osm", "map: " + (test::source_dir() / "configs/maps/town_right.osm").string()));
  REQUIRE(test::replace_first(text, "scenario: lane_follow_curve", "scenario: " + name));
  REQUIRE(test::replace_first(text, "  goals: [{x: 150, y: 118.25}]\n", "  goals: [{x: 150, y: 118.25}]\n  missions:\n" + missions));
  std::ofstream(kOut / (name + ".yaml")) << text;
  return (kOut / (name + ".yaml")).string();
}

json run_car(const std::string& scenario, const std::filesystem::path& pipeline = {}) {
  const auto file = scenario.find('/') != std::string::npos ? std::filesystem::path(scenario)
                                                             : test::source_dir() / "configs" / "scenarios" / (scenario + ".yaml");
  auto r = test::run_onestack("scenario run \"" + file.string() + "\" --vehicle cocar --out \"" + (kOut / "runs").string() + "\"" +
                              (pipeline.empty() ? "" : " --pipeline \"" + pipeline.string() + "\"") + " --json");
  INFO(scenario << ": " << r.err);
  REQUIRE((r.exit_code == 0 || r.exit_code == 1));
  const json out = json::parse(r.out);
  REQUIRE(out["runs"].size() == 1);
  return out["runs"][0]["result"];
}

double max_speed(const json& result) {
  double v = 0;
  for (const auto& s : result["speed_samples"]) v = std::max(v, s[1].get<double>());
  return v;
}
}  // namespace

TEST_CASE("mission control: a trip starts with the route and stops on arrival") {
  const json r = run_car("lane_follow_curve");
  CHECK(r["route_completion"].get<double>() > 0.95);
  REQUIRE(r["trips"].size() == 2);
  CHECK(r["trips"][0]["kind"] == "start");
  CHECK(r["trips"][0]["mission_id"] == "lane_follow_curve");
  CHECK(r["trips"][0]["t"].get<double>() < 1.0);
  CHECK(r["trips"][1]["kind"] == "stop");
  CHECK(r["trips"][1]["reason"] == "arrived");
  const json& m = r["missions"];
  REQUIRE(m.size() >= 3);
  CHECK(m[0]["state"] == "planning");  // accepted; the preparation held at once: driving in the same step
  CHECK(m[1]["state"] == "driving");
  CHECK(m[1]["t"] == m[0]["t"]);
  CHECK(m.back()["state"] == "arrived");
}

TEST_CASE("mission control: localization not good enough holds the mission and fails it after the preparation timeout") {
  // Position standard deviation at most 1 cm: the EKF never gets there.
  const auto p = pipeline_with("strict", "{name: mission, component: route_mission, params: {max_position_sigma: 0.01}}");
  const json r = run_car("lane_follow_curve", p);
  CHECK(max_speed(r) < 0.1);  // the route never reached the motion pipeline
  CHECK(r["trips"].empty());
  const json& m = r["missions"];
  REQUIRE(m.size() >= 2);
  CHECK(m[0]["state"] == "planning");
  const json& last = m.back();
  CHECK(last["state"] == "failed");
  CHECK_THAT(last["reason"].get<std::string>(), Catch::StartsWith("not ready to drive: position standard deviation"));
  CHECK(last["t"].get<double>() > 29.9);  // the shipped tree's 30 s preparation timeout
  CHECK(last["t"].get<double>() < 31);
}

TEST_CASE("mission control: a component in ERROR holds the mission, which fails naming it") {
  const auto p = pipeline_with("component_error", "{name: mission, component: route_mission, params: {require_diagnostics: true}}",
                               "{name: maneuver, component: route_area}",
                               "{name: maneuver, component: route_area, inject_fault: {after_ms: 0, mode: throw}}");
  const json r = run_car("lane_follow_curve", p);
  CHECK(max_speed(r) < 0.1);
  const json& last = r["missions"].back();
  CHECK(last["state"] == "failed");
  CHECK_THAT(last["reason"].get<std::string>(), Catch::StartsWith("not ready to drive: component 'maneuver' reports ERROR"));
}

TEST_CASE("mission control: the behaviour tree is the YAML file the pipeline names") {
  // The same strict localization, with a tree that skips the preparation: it drives.
  std::filesystem::create_directories(kOut);
  const auto tree = kOut / "no_preparation.yaml";
  std::ofstream(tree) << "root:\n  fallback:\n    - inverter: {condition: has_mission}\n"
                         "    - sequence: [{action: plan_route}, {action: drive}]\n    - action: report_failure\n";
  const auto p = pipeline_with("custom_tree", "{name: mission, component: route_mission, params: {max_position_sigma: 0.01, tree: \"" +
                                                  tree.string() + "\"}}");
  const json r = run_car("lane_follow_curve", p);
  CHECK(r["route_completion"].get<double>() > 0.95);
  CHECK(r["trips"].empty());  // this tree has no trip actions

  // A broken tree is refused before the run, naming the file, line and column.
  const auto bad = kOut / "bad_tree.yaml";
  std::ofstream(bad) << "root:\n  sequence:\n    - action: plan_route\n    - action: fly\n";
  const auto pb = pipeline_with("bad_tree", "{name: mission, component: route_mission, params: {tree: \"" + bad.string() + "\"}}");
  const auto file = test::source_dir() / "configs" / "scenarios" / "lane_follow_curve.yaml";
  auto e = test::run_onestack("scenario run \"" + file.string() + "\" --vehicle cocar --out \"" + (kOut / "bad").string() +
                              "\" --pipeline \"" + pb.string() + "\"");
  CHECK(e.exit_code == 1);  // the run fails; its line names the error
  CHECK_THAT(e.out, Catch::Contains("bad_tree.yaml:4:") && Catch::Contains("fly"));
}

TEST_CASE("mission control: a cancel while driving stops the vehicle and ends the trip") {
  const json r = run_car(curve_with_missions("cancel_while_driving", "    - {at_s: 6, kind: cancel, expect: accepted}\n"));
  CHECK(r["failed_checks"].dump().find("mission") == std::string::npos);
  CHECK(r["route_completion"].get<double>() < 0.6);
  const auto& v = r["speed_samples"];
  REQUIRE(v.size() > 10);
  CHECK(v[30][1].get<double>() > 3);          // driving at 6 s
  CHECK(v.back()[1].get<double>() < 0.1);     // standing at the end
  REQUIRE(r["trips"].size() == 2);
  CHECK(r["trips"][1]["reason"] == "cancelled");
  CHECK(r["trips"][1]["t"].get<double>() == Approx(6.0).margin(0.25));
  bool idle = false;
  for (const auto& m : r["missions"])
    if (m["state"] == "idle" && m["reason"] == "cancelled") idle = true;
  CHECK(idle);
}

TEST_CASE("mission control: a new mission replaces the running one, which ends idle, and a cancel without an id ends it") {
  const json r = run_car(curve_with_missions("replaced_mission",
                                             "    - {at_s: 4, id: second, goals: [{x: 150, y: 118.25}], expect: accepted}\n"
                                             "    - {at_s: 8, id: \"\", kind: cancel}\n"));
  CHECK(r["failed_checks"].dump().find("mission") == std::string::npos);
  bool replaced = false, second_driving = false, second_cancelled = false;
  for (const auto& m : r["missions"]) {
    if (m["mission_id"] == "replaced_mission" && m["state"] == "idle" && m["reason"] == "replaced by mission 'second'") replaced = true;
    if (m["mission_id"] == "second" && m["state"] == "driving") second_driving = true;
    if (m["mission_id"] == "second" && m["state"] == "idle" && m["reason"] == "cancelled") second_cancelled = true;
  }
  CHECK(replaced);
  CHECK(second_driving);
  CHECK(second_cancelled);  // the cancel without an id ended the running mission, under its id
  // Trips: the first replaced, the second started and cancelled.
  REQUIRE(r["trips"].size() == 4);
  CHECK(r["trips"][1]["reason"] == "replaced");
  CHECK(r["trips"][2]["mission_id"] == "second");
  CHECK(r["trips"][3]["reason"] == "cancelled");
}

TEST_CASE("mission control: an append while preparing joins the mission, one for another mission is refused") {
  const auto p = pipeline_with("strict_append", "{name: mission, component: route_mission, params: {max_position_sigma: 0.01}}");
  const json r = run_car(curve_with_missions("append_while_preparing",
                                             "    - {at_s: 2, kind: append, goals: [{x: 150, y: 118.25}], expect: accepted}\n"
                                             "    - {at_s: 4, id: someone_else, kind: append, goals: [{x: 150, y: 118.25}], expect: rejected}\n"),
                         p);
  CHECK(r["failed_checks"].dump().find("mission") == std::string::npos);
  bool two = false;
  for (const auto& m : r["missions"])
    if (m["mission_id"] == "append_while_preparing" && m["state"] == "planning" && m["goals_total"] == 2) two = true;
  CHECK(two);
  CHECK(r["missions"].back()["state"] == "failed");  // still held by the strict localization
}

TEST_CASE("mission control: requests during the run are answered as the scenario expects") {
  SECTION("an append while driving extends the route: both goals reached") {
    const json r = run_car("mission_append_while_driving");
    CHECK(r["failed_checks"].dump().find("mission") == std::string::npos);
    CHECK(r["route_completion"].get<double>() > 0.95);
    bool two = false;
    for (const auto& m : r["missions"])
      if (m["state"] == "arrived") two = true;
    CHECK(two);
    CHECK(r["measures"]["route_length_m"].get<double>() > 150);  // the judged route runs to the appended goal
  }
  SECTION("a goal off the map and an append off the map are refused; the mission drives on") {
    const json r = run_car("mission_infeasible_refused");
    CHECK(r["failed_checks"].dump().find("mission") == std::string::npos);
    CHECK(r["route_completion"].get<double>() > 0.95);
    int refused = 0;
    for (const auto& m : r["missions"])
      if (m["state"] == "rejected") {
        ++refused;
        CHECK_THAT(m["reason"].get<std::string>(), Catch::Contains("from any drivable lanelet"));
      }
    CHECK(refused == 2);
    CHECK(r["missions"].back()["state"] == "arrived");
    CHECK(r["missions"].back()["mission_id"] == "mission_infeasible_refused");
  }
}
