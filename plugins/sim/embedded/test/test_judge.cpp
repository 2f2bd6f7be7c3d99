// The judge, broken on purpose: a scripted ego (sim_scripted_ego, no stack) drives a given
// trajectory through the town, and every metric's number is checked against a value
// computed by hand here. Town facts used: the avenue's eastbound lanes are y in [-7, -3.5]
// (outer) and [-3.5, 0] (inner), westbound [0, 3.5] and [3.5, 7], all 50 km/h, lanelets
// 130 m / 105 m long; the eastbound stop line (light 100000) is at x = -16.
// CoCar: rear axle to body centre 4.63 / 2 - 0.90 = 1.415 m, front 3.73 m ahead of the axle.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <unistd.h>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "../src/judge_metrics.hpp"
#include "../src/perception_eval.hpp"
#include "../src/prediction_eval.hpp"
#include "../src/savgol.hpp"
#include "onestack/runtime/plugin.hpp"
#include "onestack/runtime/scheduler.hpp"
#include "onestack/topics.hpp"

using namespace onestack;
using namespace onestack::runtime;
using nlohmann::json;

namespace {
const std::string kSrc = ONESTACK_SOURCE_DIR;
const double kLimit = 50 / 3.6;

// Runs `body` (the scenario after its map line) with the scripted ego for `duration` s and
// returns result.json.
json judge_run(const std::string& name, const std::string& body, double duration, const std::string& vehicle = "cocar") {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("onestack_judge_test_" + std::to_string(::getpid())) / name;
  fs::create_directories(dir);
  const std::string scen = (dir / "s.yaml").string();
  std::ofstream(scen) << "scenario: " << name << "\nmap: " << kSrc << "/configs/maps/town_right.osm\nduration_s: " << duration
                      << "\n" << body;
  const std::string v = kSrc + "/vehicles/" + vehicle + ".yaml";
  const std::string yaml = "clock: simulated\nscheduler: {mode: deterministic}\nlog_level: error\ncomponents:\n"
                           "  - {name: map, component: lanelet2_map_loader, params: {file: " + kSrc + "/configs/maps/town_right.osm}}\n"
                           "  - {name: ego, component: sim_scripted_ego, params: {scenario: " + scen + "}}\n"
                           "  - {name: world, component: sim_world, params: {scenario: " + scen + "}}\n"
                           "  - {name: judge, component: sim_judge, params: {scenario: " + scen + ", vehicle: " + v +
                           ", report_dir: " + dir.string() + "}}\n";
  PluginRegistry reg;
  reg.scan({ONESTACK_PLUGIN_DIR});
  fs::remove(dir / "result.json");
  {
    Pipeline p(PipelineConfig::parse(yaml, kSrc + "/configs/test.yaml"), reg);
    topics::apply_topic_table(p);
    make_scheduler(p.config().scheduler)->run(p, from_seconds(duration));
  }
  std::ifstream in(dir / "result.json");
  REQUIRE(in);
  return json::parse(in);
}

// Samples the judge saw: 10 Hz from t = 0 to the duration.
std::size_t frames(const json& r) { return static_cast<std::size_t>(std::lround(r["duration_s"].get<double>() / 0.1)) + 1; }

bool has_infraction(const json& r, const std::string& kind) {
  for (const auto& f : r["infractions"])
    if (f["kind"] == kind) return true;
  return false;
}

const char* kEast = "ego: {start: {x: -240, y: -1.75, yaw_deg: 0}, speed: 10, goals: [{x: -100, y: -1.75}]}\n";
}  // namespace

TEST_CASE("Savitzky-Golay: the published coefficients and exact polynomials") {
  using onestack::sim::savgol;
  // Savitzky & Golay's 5-point quadratic smoothing weights (-3, 12, 17, 12, -3) / 35 and
  // first-derivative weights (-2, -1, 0, 1, 2) / 10, on an impulse.
  const std::vector<double> impulse{0, 0, 0, 0, 1, 0, 0, 0, 0};
  const auto s = savgol(impulse, 5, 2);
  CHECK(s[4] == Approx(17.0 / 35));
  CHECK(s[3] == Approx(12.0 / 35));
  CHECK(s[2] == Approx(-3.0 / 35));
  const auto d = savgol(impulse, 5, 2, 1);
  // y[i] = sum_j w_j x[i + j]: the impulse at 4 gives y[2] = w(+2), y[6] = w(-2).
  CHECK(d[2] == Approx(0.2));
  CHECK(d[3] == Approx(0.1));
  CHECK(d[5] == Approx(-0.1));
  CHECK(d[6] == Approx(-0.2));
  // A quadratic passes through unchanged; its derivative is exact, edges included.
  std::vector<double> q;
  for (int i = 0; i < 30; ++i) q.push_back(0.3 * i * i - 2 * i + 1);
  const auto qs = savgol(q, 15, 2, 1, 0.1);
  for (int i = 0; i < 30; ++i) CHECK(qs[i] == Approx((0.6 * i - 2) / 0.1).margin(1e-6));
  // An even window (scipy >= 1.8) evaluates the interior half a sample late; edges on grid.
  const auto e = savgol(q, 8, 2);
  CHECK(e[10] == Approx(0.3 * 10.5 * 10.5 - 2 * 10.5 + 1).margin(1e-6));
  CHECK(e[1] == Approx(q[1]).margin(1e-6));
  CHECK(e[29] == Approx(q[29]).margin(1e-6));
  CHECK_THROWS(savgol({1, 2}, 5, 2));
}

TEST_CASE("judge: a clean straight drive scores 1 and passes") {
  // 10 m/s for 14 s from x = -240 to the goal at x = -100: 140 m of 140 m possible.
  const json r = judge_run("clean", kEast, 14);
  INFO(r.dump(2));
  CHECK(r["passed"] == true);
  CHECK(r["score"].get<double>() == Approx(1.0));
  CHECK(r["measures"]["ego_progress_m"].get<double>() == Approx(140).margin(0.01));
  CHECK(r["measures"]["reference_progress_m"].get<double>() == Approx(140).margin(0.01));
  CHECK(r["route_completion"].get<double>() == Approx(1.0).margin(1e-3));
  CHECK(r["measures"]["lon_accel_max"].get<double>() == Approx(0).margin(1e-6));
  CHECK(r["infractions"].empty());
}

TEST_CASE("judge: overspeed lowers speed-limit compliance as nuPlan's formula") {
  // 15 m/s in 50 km/h: sum over N samples of (15 - 13.889) * 0.1 s, over 2.23 m/s * T.
  const json r = judge_run("overspeed", "ego: {start: {x: -240, y: -1.75, yaw_deg: 0}, speed: 15, goals: [{x: -100, y: -1.75}]}\n", 8);
  const double n = frames(r), expected = 1 - (15 - kLimit) * n * 0.1 / (2.23 * 8);
  CHECK(r["weighted"]["speed_limit_compliance"].get<double>() == Approx(expected).margin(1e-4));
  CHECK(r["passed"] == false);
  CHECK(has_infraction(r, "speed_limit"));
  CHECK(r["failed_checks"].dump().find("speed_limit_compliance") != std::string::npos);
}

TEST_CASE("judge: standing still is no progress and zeroes the score") {
  // Reference: 10 s at 13.889 m/s = 138.9 m (the goal is 140 m away); ego 0 m -> 2 / 138.9.
  const json r = judge_run("no_progress", "ego: {start: {x: -240, y: -1.75, yaw_deg: 0}, goals: [{x: -100, y: -1.75}]}\n", 10);
  CHECK(r["measures"]["reference_progress_m"].get<double>() == Approx(kLimit * 10).margin(0.01));
  CHECK(r["weighted"]["ego_progress"].get<double>() == Approx(2 / (kLimit * 10)).margin(1e-4));
  CHECK(r["multipliers"]["ego_is_making_progress"] == 0);
  CHECK(r["score"].get<double>() == 0);
  CHECK(has_infraction(r, "no_progress"));
}

TEST_CASE("judge: a scenario's reference progress replaces the kinematic bound") {
  const json r = judge_run("reference", std::string(kEast) + "expect: {reference_progress_m: 50}\n", 4);
  // 40 m driven of the 50 m the scenario expects.
  CHECK(r["measures"]["reference_progress_m"].get<double>() == Approx(50));
  CHECK(r["weighted"]["ego_progress"].get<double>() == Approx(40.0 / 50).margin(1e-3));
}

TEST_CASE("judge: leaving the road breaks drivable-area compliance") {
  // Heading south from the outer lane's centre (y = -5.25) at 2 m/s for 3 s: the front
  // corners end 5.25 + 3.73 + 6 m south of the centre line, the road edge is at y = -7.
  const json r = judge_run("offroad", "ego: {start: {x: -200, y: -5.25, yaw_deg: -90}, speed: 2, goals: [{x: -100, y: -5.25}]}\n", 3);
  CHECK(r["measures"]["max_outside_drivable_m"].get<double>() == Approx(5.25 + 3.73 + 6 - 7).margin(0.01));
  CHECK(r["multipliers"]["drivable_area_compliance"] == 0);
  CHECK(r["score"] == 0);
  CHECK(has_infraction(r, "drivable_area"));
}

TEST_CASE("judge: driving against the lane breaks driving-direction compliance") {
  // East at 8 m/s in the westbound inner lane: 0.8 m against the baseline per sample, 11
  // samples in the 1 s window: 8.8 m -> multiplier 0. At 3 m/s: 3.3 m -> 0.5.
  const json fast = judge_run("wrong_way", "ego: {start: {x: -240, y: 1.75, yaw_deg: 0}, speed: 8, goals: [{x: -100, y: -1.75}]}\n", 4);
  CHECK(fast["measures"]["max_wrong_way_m"].get<double>() == Approx(8.8).margin(1e-3));
  CHECK(fast["multipliers"]["driving_direction_compliance"] == 0);
  const json slow = judge_run("wrong_way_slow", "ego: {start: {x: -240, y: 1.75, yaw_deg: 0}, speed: 3, goals: [{x: -100, y: -1.75}]}\n", 4);
  CHECK(slow["measures"]["max_wrong_way_m"].get<double>() == Approx(3.3).margin(1e-3));
  CHECK(slow["multipliers"]["driving_direction_compliance"] == 0.5);
  CHECK(has_infraction(slow, "wrong_way"));
}

TEST_CASE("judge: crossing a stop line on red") {
  const json r = judge_run("red", "ego: {start: {x: -60, y: -1.75, yaw_deg: 0}, speed: 10, goals: [{x: 100, y: -1.75}]}\n"
                                  "lights: {default: red}\n", 6);
  CHECK(r["measures"]["red_light_violations"] == 1);
  CHECK(r["multipliers"]["no_red_light_violation"] == 0);
  CHECK(r["score"] == 0);
  const json g = judge_run("green", "ego: {start: {x: -60, y: -1.75, yaw_deg: 0}, speed: 10, goals: [{x: 100, y: -1.75}]}\n", 6);
  CHECK(g["measures"]["red_light_violations"] == 0);
}

TEST_CASE("judge: time to collision below 0.95 s towards a parked car") {
  // Parked car (4.6 m) with its rear face 19.95 m ahead of the ego's front at 10 m/s. The
  // last sample (t = 1.4 s) leaves 5.95 m: the projected boxes first touch at 0.6 s.
  const double rear = -240 + 3.73 + 19.95;
  const json r = judge_run("ttc", std::string(kEast) + "actors: [{id: p, type: parked_car, start: {x: " + std::to_string(rear + 2.3) +
                                      ", y: -1.75, yaw_deg: 0}, length: 4.6, width: 1.9}]\n", 1.4);
  CHECK(r["measures"]["min_ttc_s"].get<double>() == Approx(0.6));
  CHECK(r["weighted"]["time_to_collision_within_bound"] == 0);
  CHECK(r["multipliers"]["no_ego_at_fault_collisions"] == 1);
  CHECK(has_infraction(r, "ttc"));
}

TEST_CASE("judge: at-fault collisions — a parked car, a slower car ahead, static objects") {
  const double rear = -240 + 3.73 + 10;
  const json parked = judge_run("hit_parked", std::string(kEast) + "actors: [{id: p, type: parked_car, start: {x: " +
                                                  std::to_string(rear + 2.3) + ", y: -1.75, yaw_deg: 0}, length: 4.6, width: 1.9}]\n", 2);
  CHECK(parked["measures"]["at_fault_collisions"] == 1);
  CHECK(parked["multipliers"]["no_ego_at_fault_collisions"] == 0);
  CHECK(parked["infractions"].dump().find("stopped track collision with vehicle") != std::string::npos);
  // A car 10 m ahead at 4 m/s (IDM, already moving): the ego's front edge meets it.
  const json front = judge_run("hit_front", std::string(kEast) + "actors: [{id: lead, type: vehicle, start: {x: " + std::to_string(rear + 2.3) +
                                                ", y: -1.75, yaw_deg: 0}, goals: [{x: 100, y: -1.75}], speed: 4, initial_speed: 4}]\n", 3);
  CHECK(front["multipliers"]["no_ego_at_fault_collisions"] == 0);
  CHECK(front["infractions"].dump().find("front collision with vehicle") != std::string::npos);
  // Static objects allow one hit (0.5), two give 0.
  const std::string cone = ", y: -1.75, yaw_deg: 0}}";
  const json one = judge_run("one_cone", std::string(kEast) + "actors: [{id: c1, type: static_object, start: {x: -220" + cone + "]\n", 3);
  CHECK(one["multipliers"]["no_ego_at_fault_collisions"] == 0.5);
  const json two = judge_run("two_cones", std::string(kEast) + "actors: [{id: c1, type: static_object, start: {x: -220" + cone +
                                              ", {id: c2, type: static_object, start: {x: -215" + cone + "]\n", 3);
  CHECK(two["multipliers"]["no_ego_at_fault_collisions"] == 0);
  CHECK(two["measures"]["at_fault_collisions"] == 2);
}

TEST_CASE("judge: collisions that are not the ego's fault") {
  // The ego stands; a pedestrian walks into it: stopped ego, not at fault.
  const json stopped = judge_run("stopped_ego", "ego: {start: {x: -200, y: -1.75, yaw_deg: 0}, goals: [{x: -100, y: -1.75}]}\n"
                                                "actors: [{id: w, type: pedestrian, path: [{x: -198, y: -8}, {x: -198, y: 8}], speed: 1.5}]\n", 8);
  CHECK(stopped["measures"]["collisions"] == 1);
  CHECK(stopped["measures"]["at_fault_collisions"] == 0);
  CHECK(stopped["multipliers"]["no_ego_at_fault_collisions"] == 1);
  CHECK(stopped["infractions"].dump().find("stopped ego collision with VRU") != std::string::npos);
  // The ego at 2 m/s; a car 8 m behind at 15 m/s cannot brake in time: hit from behind.
  const json rear = judge_run("rear", "ego: {start: {x: -200, y: -1.75, yaw_deg: 0}, speed: 2, goals: [{x: -100, y: -1.75}]}\n"
                                      "actors: [{id: f, type: vehicle, start: {x: -211, y: -1.75, yaw_deg: 0}, goals: [{x: 100, y: -1.75}], "
                                      "speed: 15, initial_speed: 15}]\n", 3);
  CHECK(rear["measures"]["collisions"] == 1);
  CHECK(rear["measures"]["at_fault_collisions"] == 0);
  CHECK(rear["infractions"].dump().find("rear collision with vehicle") != std::string::npos);
}

TEST_CASE("judge: each comfort bound, broken on its own") {
  struct Case {
    const char* name;
    std::string ego;
    double duration;
    const char* vehicle;
    const char* measure;
    double expected;
  };
  const std::string start = "start: {x: -240, y: -1.75, yaw_deg: 0}, goals: [{x: -100, y: -1.75}]";
  const Case cases[] = {
      // constant 3 m/s^2: filtered acceleration 3 (> 2.40)
      {"lon_accel", "{" + start + ", speed: 2, script: [{duration_s: 10, accel: 3}]}", 3, "cocar", "lon_accel_max", 3.0},
      // constant -5 m/s^2 (< -4.05)
      {"braking", "{" + start + ", speed: 15, script: [{duration_s: 10, accel: -5}]}", 2.5, "cocar", "lon_accel_min", -5.0},
      // braking easing from -4 to -0.5 at 5 m/s^3 (> 4.13; no zero crossing, so the
      // norm rises at 5 m/s^3 too); 8 samples, so the filters fit
      // the whole run (an even window's half-sample shift has no interior sample to act on)
      {"lon_jerk", "{" + start + ", speed: 10, script: [{duration_s: 10, accel: -4, jerk: 5}]}", 0.7, "cocar", "lon_jerk_max", 5.0},
      // 10 m/s at 0.5 rad/s: 5 m/s^2 lateral (> 4.89)
      {"lat_accel", "{" + start + ", speed: 10, script: [{duration_s: 10, yaw_rate: 0.5}]}", 1.0, "cocar", "lat_accel_max", 5.0},
      // lateral acceleration 10 m/s * (0.9 rad/s^2 * t): |a| grows at 9 m/s^3 (> 8.37)
      {"jerk", "{" + start + ", speed: 10, script: [{duration_s: 10, yaw_accel: 0.9}]}", 0.5, "cocar", "jerk_max", 9.0},
      // 1 rad/s at 3 m/s (> 0.95)
      {"yaw_rate", "{" + start + ", speed: 3, script: [{duration_s: 10, yaw_rate: 1.0}]}", 2.0, "cocar", "yaw_rate_max", 1.0},
      // 2.5 rad/s^2 (> 1.93); the shuttle's reference is its body centre, so the devkit's
      // d * (yaw rate^2 + yaw acceleration) term of the longitudinal acceleration is 0
      {"yaw_accel", "{" + start + ", speed: 2, script: [{duration_s: 10, yaw_rate: -0.4, yaw_accel: 2.5}]}", 0.3, "ez10_shuttle",
       "yaw_accel_max", 2.5},
  };
  for (const auto& c : cases) {
    INFO(c.name);
    const json r = judge_run(std::string("comfort_") + c.name, "ego: " + c.ego + "\n", c.duration, c.vehicle);
    INFO(r["measures"].dump());
    CHECK(r["measures"][c.measure].get<double>() == Approx(c.expected).margin(1e-3));
    CHECK(r["weighted"]["ego_is_comfortable"] == 0);
    CHECK(r["passed"] == false);
    // Only the bound under test is broken.
    int comfort_infractions = 0;
    for (const auto& f : r["infractions"]) comfort_infractions += f["kind"] == "comfort";
    CHECK(comfort_infractions == 1);
  }
}

TEST_CASE("judge: a waived metric with its reason does not fail the run") {
  const std::string ego = "ego: {start: {x: -240, y: -1.75, yaw_deg: 0}, speed: 2, goals: [{x: -100, y: -1.75}], script: [{duration_s: 10, accel: 3}]}\n";
  const json failing = judge_run("not_waived", ego + "expect: {must_complete: false, min_score: 0, reference_progress_m: 19.5}\n", 3);
  CHECK(failing["passed"] == false);
  CHECK(failing["failed_checks"].size() == 1);  // comfort only: 19.5 m driven of 19.5 m
  const json waived = judge_run("waived", ego + "expect: {must_complete: false, min_score: 0, reference_progress_m: 19.5, "
                                                "waive: {metric: ego_is_comfortable, reason: \"a launch test, hard on purpose\"}}\n", 3);
  INFO(waived.dump(2));
  CHECK(waived["passed"] == true);
  CHECK(waived["waived"]["metric"] == "ego_is_comfortable");
}

TEST_CASE("judge: CommonRoad's goal region — inside its time, speed and heading intervals") {
  // 10 m/s east from x = -240: the body centre (1.415 m ahead of the axle) is in the box
  // x in [-200, -190] from t = 3.8585 s to 4.8585 s; the judge tests every 100 Hz state.
  const std::string box = "polygons: [[{x: -200, y: -3.5}, {x: -190, y: -3.5}, {x: -190, y: 0}, {x: -200, y: 0}]]";
  auto run = [&](const std::string& name, const std::string& region) {
    return judge_run(name, "ego: {start: {x: -240, y: -1.75, yaw_deg: 0}, speed: 10, goals: [{x: -100, y: -1.75}], goal_region: {" + region +
                               "}}\nexpect: {must_complete: false, min_score: 0}\n", 5);
  };
  const json in_time = run("goal_in_time", box + ", time_s: [3, 10], velocity: [9, 11], orientation_deg: [-10, 10]");
  CHECK(in_time["commonroad"]["goal_reached"] == true);
  CHECK(in_time["commonroad"]["reached_at_s"].get<double>() == Approx(3.86));
  const json late = run("goal_late", box + ", time_s: [4.9, 10]");  // gone through by then
  CHECK(late["commonroad"]["goal_reached"] == false);
  CHECK(late["passed"] == false);
  CHECK(late["failed_checks"].dump().find("commonroad goal region not reached") != std::string::npos);
  // A 10 ms window between two 0.1 s frames is still seen.
  const json narrow = run("goal_narrow", box + ", time_s: [4.015, 4.025]");
  CHECK(narrow["commonroad"]["goal_reached"] == true);
  CHECK(narrow["commonroad"]["reached_at_s"].get<double>() == Approx(4.02));
  const json fast = run("goal_fast", box + ", velocity: [0, 8]");
  CHECK(fast["commonroad"]["goal_reached"] == false);
  // Heading modulo 2 pi: [350 deg, 370 deg] holds 0.
  const json wrapped = run("goal_wrap", box + ", orientation_deg: [350, 370]");
  CHECK(wrapped["commonroad"]["goal_reached"] == true);
  const json wrong_heading = run("goal_heading", box + ", orientation_deg: [80, 100]");
  CHECK(wrong_heading["commonroad"]["goal_reached"] == false);
}

TEST_CASE("judge: lateral collisions — at fault while changing lanes, not while in lane") {
  // Replayed car in the inner lane at 10 m/s, its centre 2 m behind the ego's body centre
  // (x = -240 + 1.415 - 2): its front stays behind the ego's front edge, so a contact is
  // lateral (bearing from the ego's rear axle about 106 deg: not behind).
  const std::string beside = "{id: side, type: replay, length: 4.5, width: 1.8, trajectory: [{t: 0, x: -240.585, y: -1.75, v: 10}, "
                             "{t: 10, x: -140.585, y: -1.75, v: 10}]}";
  // The ego steers left (0.2 rad/s for 1 s, back for 1 s): it straddles the lane line.
  const json ego_moves = judge_run("lateral_ego", "ego: {start: {x: -240, y: -5.25, yaw_deg: 0}, speed: 10, goals: [{x: -100, y: -5.25}], "
                                                  "script: [{duration_s: 1, yaw_rate: 0.2}, {duration_s: 1, yaw_rate: -0.2}]}\n"
                                                  "actors: [" + beside + "]\n", 3);
  INFO(ego_moves["infractions"].dump());
  CHECK(ego_moves["measures"]["collisions"] == 1);
  CHECK(ego_moves["infractions"].dump().find("lateral collision with vehicle") != std::string::npos);
  CHECK(ego_moves["multipliers"]["no_ego_at_fault_collisions"] == 0);
  // The other car drifts into the ego, which keeps to its lane: not at fault.
  const std::string drifter = "{id: side, type: replay, length: 4.5, width: 1.8, trajectory: [{t: 0, x: -240.585, y: -1.75, v: 10}, "
                              "{t: 2, x: -220.585, y: -4.5, yaw_deg: -7.8, v: 10}]}";
  const json other_moves = judge_run("lateral_other", "ego: {start: {x: -240, y: -5.25, yaw_deg: 0}, speed: 10, goals: [{x: -100, y: -5.25}]}\n"
                                                      "actors: [" + drifter + "]\n", 2);
  INFO(other_moves["infractions"].dump());
  CHECK(other_moves["measures"]["collisions"] == 1);
  CHECK(other_moves["infractions"].dump().find("lateral collision with vehicle") != std::string::npos);
  CHECK(other_moves["multipliers"]["no_ego_at_fault_collisions"] == 1);
}

TEST_CASE("judge: tracking statistics — mean, RMS, max, and the figures up to the speed cap") {
  // errors 0.1, -0.3 (absolute), none, 0.2 at speeds 5, 20, 5, 10; cap 13.89 m/s
  const auto t = sim::judge::tracking_stats({0.1, -0.3, NAN, 0.2}, {5, 20, 5, 10}, 13.89);
  CHECK(t.frames == 3);
  CHECK(t.mean == Approx(0.2));
  CHECK(t.rms == Approx(std::sqrt((0.01 + 0.09 + 0.04) / 3)));
  CHECK(t.max == Approx(0.3));
  CHECK(t.capped_frames == 2);  // 20 m/s is above the cap, the NaN frame has no trajectory
  CHECK(t.capped_rms == Approx(std::sqrt((0.01 + 0.04) / 2)));
  CHECK(t.capped_max == Approx(0.2));
  const auto none = sim::judge::tracking_stats({NAN}, {1}, 13.89);
  CHECK(none.frames == 0);
  CHECK(none.rms == 0);
}

TEST_CASE("judge: bounds are strict, the progress gate is 0.2") {
  // Exactly 2.40 m/s^2 is outside nuPlan's (-4.05, 2.40).
  const json at_bound = judge_run("at_bound", "ego: {start: {x: -240, y: -1.75, yaw_deg: 0}, speed: 2, goals: [{x: -100, y: -1.75}], "
                                              "script: [{duration_s: 10, accel: 2.4}]}\n", 2);
  CHECK(at_bound["measures"]["lon_accel_max"].get<double>() == Approx(2.4));
  CHECK(at_bound["weighted"]["ego_is_comfortable"] == 0);
  // 20 m at 5 m/s in 4 s: of 99 m (0.202) making progress, of 101 m (0.198) not.
  const std::string ego = "ego: {start: {x: -240, y: -1.75, yaw_deg: 0}, speed: 5, goals: [{x: -100, y: -1.75}]}\n";
  const json above = judge_run("gate_above", ego + "expect: {reference_progress_m: 99}\n", 4);
  CHECK(above["weighted"]["ego_progress"].get<double>() == Approx(20.0 / 99).margin(1e-3));
  CHECK(above["multipliers"]["ego_is_making_progress"] == 1);
  const json below = judge_run("gate_below", ego + "expect: {reference_progress_m: 101}\n", 4);
  CHECK(below["multipliers"]["ego_is_making_progress"] == 0);
}

TEST_CASE("perception check: OSPA, id switches, lost tracks and latency against the ground truth") {
  using namespace onestack::sim::judge;
  PerceptionParams p;
  std::vector<PerceptionSample> s;
  // One actor driving at 5 m/s along x, visible throughout. Reported from t = 0.5 s, by
  // track 7 until 2.0 s, missing 2.0-2.5 s (5 frames), then by track 9.
  for (int k = 0; k <= 40; ++k) {
    PerceptionSample f;
    f.t = 0.1 * k;
    const double x = 10 + 0.5 * k;
    f.truth.push_back({1, x, 0, 5.0, true, false});
    f.truth.push_back({2, 20, 5, 0.0, true, k % 2 == 0});  // standing: in the costmap every other frame
    if (f.t >= 0.5 - 1e-9 && f.t < 2.0 - 1e-9) f.seen.push_back({7, x + 0.3, 0.4});
    if (f.t >= 2.5 - 1e-9) f.seen.push_back({9, x, 0.0});
    s.push_back(f);
  }
  const auto r = evaluate_perception(s, p);
  REQUIRE(r.evaluated);
  CHECK(r.moving_actors == 1);
  CHECK(r.latency_mean_s == Approx(0.5).margin(1e-9));
  CHECK(r.id_switches == 1);
  CHECK(r.lost_tracks == 1);  // five frames unmatched after the first match: one loss
  CHECK(r.never_matched == 0);
  CHECK(r.standing_covered == Approx(21.0 / 41).margin(1e-9));
  CHECK(r.ospa_max == Approx(p.ospa_c));  // a frame with the actor and nothing reported
  CHECK(r.ospa_mean > 0);
  // The events say when and where: lost on the third unmatched frame (2.2 s) with nothing
  // reported, then the switch from track 7 to 9 when it is seen again (2.5 s).
  REQUIRE(r.events.size() == 2);
  CHECK(r.events[0].kind == "lost");
  CHECK(r.events[0].t == Approx(2.2));
  CHECK(r.events[0].actor == 1);
  CHECK(r.events[0].x == Approx(21.0));
  CHECK(r.events[0].nearest_m == -1);
  CHECK(r.events[0].from_track == 7);
  CHECK(r.events[1].kind == "id_switch");
  CHECK(r.events[1].t == Approx(2.5));
  CHECK(r.events[1].from_track == 7);
  CHECK(r.events[1].to_track == 9);
  // Reported exactly, every frame, one track: all zero.
  for (auto& f : s) f.seen = {{7, f.truth[0].x, 0}};
  const auto ok = evaluate_perception(s, p);
  CHECK(ok.id_switches == 0);
  CHECK(ok.lost_tracks == 0);
  CHECK(ok.latency_mean_s == 0);
  CHECK(ok.ospa_mean == Approx(0));
  CHECK(ok.events.empty());
}

TEST_CASE("judge: prediction ADE, FDE, minFDE, miss rate and turning samples against the truth") {
  using namespace onestack::sim::judge;
  // Actor 1 drives east at 10 m/s for 10 s; actor 2 turns left onto north after 4 s.
  std::map<std::uint64_t, std::vector<TruthPoint>> truth;
  for (int k = 0; k <= 100; ++k) {
    const double t = k * 0.1;
    truth[1].push_back({t, 10 * t, 0, 0, 10});
    truth[2].push_back({t, t < 4 ? 10 * t : 40, t < 4 ? 0 : 10 * (t - 4), t < 4 ? 0 : M_PI / 2, 10});
  }
  const auto path = [](double p, double vx, double vy, double x0, double y0) {
    PredictedPath h;
    h.probability = p;
    for (int k = 0; k <= 20; ++k) h.points.push_back({k * 0.25, x0 + vx * k * 0.25, y0 + vy * k * 0.25, 0});
    return h;
  };
  std::vector<PredictionSample> s;
  // Exact for actor 1 at t = 1 s.
  s.push_back({1.0, 1, {path(1, 10, 0, 10, 0)}});
  // Actor 1 at t = 2 s, most probable hypothesis 1 m/s slow (3 m behind at 3 s, 5 m at 5 s),
  // the second exact: minFDE 0.
  s.push_back({2.0, 1, {path(0.7, 9, 0, 20, 0), path(0.3, 10, 0, 20, 0)}});
  // Actor 2 at t = 2 s predicted straight on: it turns within 3 s and 5 s.
  s.push_back({2.0, 2, {path(1, 10, 0, 20, 0)}});
  // An actor without truth, and a sample past the truth's end, are left out.
  s.push_back({2.0, 9, {path(1, 10, 0, 0, 0)}});
  s.push_back({8.0, 1, {path(1, 10, 0, 80, 0)}});
  const auto r = evaluate_prediction(s, truth, {});
  REQUIRE(r.evaluated);
  CHECK(r.all3.n == 3);  // t = 8 s + 3 s is past the truth's 10 s; actor 9 has none
  CHECK(r.all5.n == 3);
  // FDE at 3 s: 0, 3, and actor 2: predicted (50, 0), truth (40, 10).
  CHECK(r.all3.fde == Approx((0 + 3 + std::hypot(10, 10)) / 3));
  CHECK(r.all3.min_fde == Approx((0 + 0 + std::hypot(10, 10)) / 3));
  CHECK(r.all3.miss == Approx(2.0 / 3));
  CHECK(r.turning3.n == 1);
  CHECK(r.turning3.fde == Approx(std::hypot(10, 10)));
  CHECK(r.turning5.n == 1);
  // ADE of the slow hypothesis over (0, 3] s: mean of 0.25 k for k = 1..12 = 1.625.
  const auto slow = evaluate_prediction({s[1]}, truth, {});
  CHECK(slow.all3.ade == Approx(1.625));
  CHECK(slow.all5.fde == Approx(5));
  CHECK(slow.all5.miss == Approx(1));
  CHECK_FALSE(evaluate_prediction({s[3]}, truth, {}).evaluated);
  // Points every 0.4 s (none at 3 s): FDE interpolated between 2.8 s and 3.2 s.
  PredictedPath coarse;
  coarse.probability = 1;
  for (int k = 0; k <= 13; ++k) coarse.points.push_back({k * 0.4, 20 + 9 * k * 0.4, 0, 0});
  const auto c = evaluate_prediction({{2.0, 1, {coarse}}}, truth, {});
  CHECK(c.all3.n == 1);
  CHECK(c.all3.fde == Approx(3));
}
