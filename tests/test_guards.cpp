// The guard chain (docs/guards.md) as a YAML edit of the shipped pipeline, and issue 11's
// fault test on it: the planner throws, or falls silent, in the middle of a run. The first
// guard of the chain sees the trajectory go stale and brakes along the last plan to a
// standstill within its braking profile; no collision; the report shows the fault and the
// guard that caught it (its "Stack events").
#include <cmath>
#include <filesystem>
#include <fstream>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "test_support.hpp"

using json = nlohmann::json;
using namespace onestack;

namespace {
const std::filesystem::path kOut = std::filesystem::temp_directory_path() / "onestack_guards";

// The shipped pipeline with the guard chain (and `from` replaced by `to`), written under kOut.
std::filesystem::path chain_pipeline(const std::string& name, const std::string& from = "", const std::string& to = "") {
  std::string text = test::read_text(test::source_dir() / "configs" / "closed_loop.yaml");
  REQUIRE(test::with_guard_chain(text));
  if (!from.empty()) REQUIRE(test::replace_first(text, from, to));
  return test::write_pipeline_copy(text, kOut / (name + ".yaml"));
}
}  // namespace

TEST_CASE("the guard chain is a YAML edit: input, area, limits and collision guards drive the curve and stop at the light") {
  const auto pipeline = chain_pipeline("chain");
  for (const char* scenario : {"lane_follow_curve", "red_light_stop"}) {
    const auto file = test::source_dir() / "configs" / "scenarios" / (std::string(scenario) + ".yaml");
    auto r = test::run_onestack("scenario run \"" + file.string() + "\" --out \"" + (kOut / "chain").string() + "\" --pipeline \"" +
                                pipeline.string() + "\" --json");
    INFO(scenario << ": " << r.err);
    REQUIRE((r.exit_code == 0 || r.exit_code == 1));
    const json out = json::parse(r.out);
    REQUIRE(out["runs"].size() == 2);
    for (const auto& run : out["runs"]) {
      INFO(scenario << " / " << run["vehicle"]);
      const json& res = run["result"];
      CHECK(res["route_completion"].get<double>() > 0.95);  // the chain lets a sound plan through
      CHECK(res["measures"]["red_light_violations"] == 0);
      CHECK(res["measures"]["collisions"] == 0);
      CHECK(res["measures"]["max_outside_drivable_m"].get<double>() <= 0.3);
    }
  }
}

TEST_CASE("a planner that throws or stops publishing mid-run: the guards stop the vehicle within the braking profile") {
  constexpr double kFaultAt = 10.0;  // s into the run
  // The guards' defaults (plugins/guard/constraint_guards): stale after 0.25 s, noticed by
  // the 0.15 s silence timeout; the profile builds 4 m/s^2 at 4 m/s^3 (the shuttle: its
  // 3 m/s^2 at 2 m/s^3); the vehicle lags its command by its actuator delay (<= 0.3 s).
  constexpr double kDetect = 0.25 + 0.15, kLag = 0.3;
  std::filesystem::create_directories(kOut);
  const auto file = test::source_dir() / "configs" / "scenarios" / "lane_follow_curve.yaml";
  for (const char* mode : {"throw", "silence"}) {
    const auto pipeline = chain_pipeline(std::string("chain_") + mode, "component: centerline_planner,",
                                         std::string("component: centerline_planner, inject_fault: {after_ms: ") +
                                             std::to_string(static_cast<int>(kFaultAt * 1000)) + ", mode: " + mode + "},");
    auto r = test::run_onestack("scenario run \"" + file.string() + "\" --out \"" + (kOut / mode).string() + "\" --pipeline \"" +
                                pipeline.string() + "\" --json");
    INFO(mode << ": " << r.err);
    REQUIRE((r.exit_code == 0 || r.exit_code == 1));  // scored (the route is not completed)
    const json out = json::parse(r.out);
    REQUIRE(out["runs"].size() == 2);
    for (const auto& run : out["runs"]) {
      const std::string vehicle = run["vehicle"];
      INFO(mode << " / " << vehicle);
      const json& res = run["result"];
      CHECK(res["measures"]["collisions"] == 0);
      CHECK(res["route_completion"].get<double>() < 1.0);  // it stopped for good
      // The speed: v0 at the fault; stopped within detection + lag + the profile's time;
      // never faster than v0 meanwhile; standing from then to the end.
      const double decel = vehicle == "cocar" ? 4.0 : 3.0, jerk = vehicle == "cocar" ? 4.0 : 2.0;
      double v0 = -1, stopped_at = -1, vmax_after = 0, vmax_standing = 0;
      for (const auto& s : res["speed_samples"]) {
        const double t = s[0], v = s[1];
        if (t < kFaultAt) continue;
        if (v0 < 0) v0 = v;
        vmax_after = std::max(vmax_after, v);
        if (stopped_at < 0 && v < 0.05) stopped_at = t;
        if (stopped_at >= 0) vmax_standing = std::max(vmax_standing, v);
      }
      REQUIRE(v0 > 3.0);  // it was driving
      REQUIRE(stopped_at > 0);
      // The profile's own time to a standstill: the ramp, then full braking.
      const double profile_time = v0 / decel + decel / (2 * jerk);
      CHECK(stopped_at - kFaultAt <= kDetect + kLag + profile_time + 0.2);  // speed samples every 0.2 s
      CHECK(stopped_at - kFaultAt >= 0.25);  // still moving until the plan went stale
      CHECK(vmax_after <= v0 + 0.3);
      CHECK(vmax_standing < 0.1);
      // The report shows the fault and the guard that caught it.
      bool planner_fault = false, guard_caught = false;
      for (const auto& e : res["stack_events"]) {
        const double t = e["t"];
        if (e["component"] == "planner" && t >= kFaultAt - 1e-6 && e["level"] == "ERROR") planner_fault = true;
        if (e["component"] == "input_guard" && t >= kFaultAt &&
            e["message"].get<std::string>().find("the planned trajectory is stale") != std::string::npos)
          guard_caught = true;
      }
      if (std::string(mode) == "throw") CHECK(planner_fault);  // silent, it stays OK: only its output stops
      CHECK(guard_caught);
      const std::string html = test::read_text(run["report"].get<std::string>());
      CHECK(html.find("Stack events") != std::string::npos);
      CHECK(html.find("triggered: the planned trajectory is stale") != std::string::npos);
    }
  }
}
