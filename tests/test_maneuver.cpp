// The maneuver traits in the closed loop (docs/maneuver.md, plugins/maneuver/traits): the
// scenarios of configs/scenarios/maneuver with trait_maneuver in place of route_area, on the
// simulator's objects (ground_truth_perception), the collision guard's footprint geometry
// and the planner's hard stops behind a followed vehicle (docs/maneuver.md), for the shuttle (the car misses the judge's comfort bound in most runs of the
// suite, which is not what these test). Each shows what the traits decide and that the run
// is safe; the parked car also without oncoming_traffic, where it is not.
#include <filesystem>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "test_support.hpp"

using json = nlohmann::json;
using namespace onestack;

namespace {
const std::filesystem::path kOut = std::filesystem::temp_directory_path() / "onestack_maneuver";

// The shipped pipeline with the traits: `traits` empty for all of them.
std::filesystem::path traits_pipeline(const std::string& name, const std::string& traits = "") {
  std::string text = test::read_text(test::source_dir() / "configs" / "closed_loop.yaml");
  REQUIRE(test::replace_first(text, "{name: maneuver, component: route_area}",
                              "{name: maneuver, component: trait_maneuver, params: {vehicle: ../vehicles/cocar.yaml" +
                                  (traits.empty() ? std::string() : ", traits: [" + traits + "]") + "}}"));
  REQUIRE(test::replace_first(text, "{name: perception, component: lidar_perception, params: {vehicle: ../vehicles/cocar.yaml, lidar_count: 5}}",
                              "{name: perception, component: ground_truth_perception}"));
  REQUIRE(test::replace_first(text, "{name: guard, component: collision_guard, params: {vehicle: ../vehicles/cocar.yaml}}",
                              "{name: guard, component: collision_guard, params: {vehicle: ../vehicles/cocar.yaml, geometry: footprint}}"));
  REQUIRE(test::replace_first(text, "{name: planner, component: centerline_planner, params: {vehicle: ../vehicles/cocar.yaml}}",
                              "{name: planner, component: centerline_planner, params: {vehicle: ../vehicles/cocar.yaml, hard_stops_behind_lead: true}}"));
  return test::write_pipeline_copy(text, kOut / (name + "_pipeline.yaml"));
}

json run(const std::string& scenario, const std::filesystem::path& pipeline, const std::string& vehicle = "ez10_shuttle") {
  const auto file = test::source_dir() / "configs" / "scenarios" / "maneuver" / (scenario + ".yaml");
  auto r = test::run_onestack("scenario run \"" + file.string() + "\" --vehicle " + vehicle + " --out \"" +
                              (kOut / ("runs_" + pipeline.stem().string())).string() + "\" --pipeline \"" + pipeline.string() + "\" --json");
  INFO(scenario << ": " << r.err);
  REQUIRE((r.exit_code == 0 || r.exit_code == 1));
  const json out = json::parse(r.out);
  REQUIRE(out["runs"].size() == 1);
  return out["runs"][0]["result"];
}

struct Episode {
  double from, to, min, max, weight;
};
// The report's episodes of one trait on one quantity (positive or negative votes).
std::vector<Episode> episodes(const json& r, const std::string& trait, const std::string& quantity, bool positive) {
  std::vector<Episode> out;
  for (const auto& e : r["maneuver"]["episodes"])
    if (e["trait"] == trait && e["quantity"] == quantity && (e["weight"].get<double>() > 0) == positive)
      out.push_back({e["from"].get<double>(), e["to"].get<double>(), e["min"].get<double>(), e["max"].get<double>(), e["weight"].get<double>()});
  return out;
}

double arrived_at(const json& r) {
  for (const auto& m : r["missions"])
    if (m["state"] == "arrived") return m["t"].get<double>();
  return INFINITY;
}

void safe(const json& r) {
  CHECK(r["measures"]["collisions"].get<int>() == 0);
  CHECK(r["multipliers"]["driving_direction_compliance"].get<double>() == 1.0);
  CHECK(r["multipliers"]["drivable_area_compliance"].get<double>() == 1.0);
  CHECK(r["weighted"]["time_to_collision_within_bound"].get<double>() == 1.0);
}
}  // namespace

TEST_CASE("maneuver traits: a parked car with oncoming traffic, the extension only once the gap allows it") {
  const json r = run("urban_parked_oncoming", traits_pipeline("all"));
  INFO(r.dump());
  CHECK(r["passed"].get<bool>());
  safe(r);
  // Oncoming traffic vetoed the extension; the ego waited (the second round's stop); the
  // extension began only after the last veto, and was just the footprint's need (< the
  // oncoming lane's 3 m).
  const auto veto = episodes(r, "oncoming_traffic", "extend_left", false);
  const auto wait = episodes(r, "parked_vehicle", "stop", false);
  const auto ext = episodes(r, "parked_vehicle", "extend_left", true);
  REQUIRE(!veto.empty());
  REQUIRE(!wait.empty());
  REQUIRE(!ext.empty());
  CHECK(veto.back().to > 5.0);  // both oncoming cars
  // The resolved extension (not only the vote) began once the last veto had ended.
  CHECK(r["maneuver"]["first_extension_left"].get<double>() >= veto.back().to - 1e-6);
  CHECK(wait.front().from < veto.back().to);  // waited while vetoed
  const double granted = r["maneuver"]["max_extension_left"].get<double>();
  CHECK(granted > 0.5);
  CHECK(granted < 1.5);
  CHECK(r["maneuver"]["max_extension_right"].get<double>() == 0.0);
  // With route_area (no traits) the ego never gets past it.
  std::string text = test::read_text(test::source_dir() / "configs" / "closed_loop.yaml");
  REQUIRE(test::replace_first(text, "{name: perception, component: lidar_perception, params: {vehicle: ../vehicles/cocar.yaml, lidar_count: 5}}",
                              "{name: perception, component: ground_truth_perception}"));
  const json plain = run("urban_parked_oncoming", test::write_pipeline_copy(text, kOut / "route_area_pipeline.yaml"));
  CHECK(plain["route_completion"].get<double>() < 0.5);
  // Without the oncoming-traffic trait the pass does not wait for the gap: unsafe.
  const json blind = run("urban_parked_oncoming", traits_pipeline("no_oncoming", "progress, speed_limit, parked_vehicle, road_edge"));
  CHECK_FALSE(blind["passed"].get<bool>());
  CHECK(blind["weighted"]["time_to_collision_within_bound"].get<double>() < 1.0);
}

TEST_CASE("maneuver traits: a cyclist overtaken through the inner lane once the car coming up in it has passed") {
  // The car: the shuttle (5.6 m/s top speed) is not fast enough to overtake a cyclist at
  // 4.5 m/s by overtake_speed_gain, and follows it. The car misses only the comfort bound.
  const json r = run("town_overtake_cyclist", traits_pipeline("all"), "cocar");
  INFO(r.dump());
  for (const auto& f : r["failed_checks"]) CHECK(f.get<std::string>().rfind("ego_is_comfortable", 0) == 0);
  safe(r);
  const auto overtake = episodes(r, "slow_road_user", "extend_left", true);
  const auto traffic = episodes(r, "lane_traffic", "extend_left", false);
  REQUIRE(!overtake.empty());
  REQUIRE(!traffic.empty());
  // The cyclist's clearance of 1.5 m asks for more than the lane: the extension reached into
  // the inner lane (3.5 m wide there).
  CHECK(r["maneuver"]["max_extension_left"].get<double>() > 1.0);
  // Overtaking, the ego arrives well before a follower at the cyclist's 4.5 m/s would.
  const json follow = run("town_overtake_cyclist", traits_pipeline("follow", "progress, speed_limit, stop_line, road_edge"), "cocar");
  REQUIRE(std::isfinite(arrived_at(follow)));
  CHECK(arrived_at(r) + 5 < arrived_at(follow));
}

TEST_CASE("maneuver traits: right before left at J2, the ego waits for the car from the right") {
  const json r = run("urban_rbl_both_sides", traits_pipeline("all"));
  INFO(r.dump());
  CHECK(r["passed"].get<bool>());
  safe(r);
  const auto yield = episodes(r, "right_of_way", "stop", false);
  REQUIRE(!yield.empty());
  // It braked for it: within 3 s of the vote's end, below 60 % of its speed when it began.
  double at_start = -1, slowest = INFINITY;
  for (const auto& s : r["speed_samples"]) {
    const double t = s[0].get<double>(), v = s[1].get<double>();
    if (at_start < 0 && t >= yield.front().from) at_start = v;
    if (t >= yield.front().from && t <= yield.back().to + 3) slowest = std::min(slowest, v);
  }
  CHECK(at_start > 2.0);
  CHECK(slowest < 0.6 * at_start);
}
