// The embedded simulator's components in small pipelines.
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>

#include <catch2/catch.hpp>

#include "onestack/map/osm_loader.hpp"
#include "onestack/map/projector.hpp"
#include "onestack/runtime/plugin.hpp"
#include "onestack/msgs/environment.hpp"
#include "onestack/msgs/planning.hpp"
#include "onestack/msgs/pose.hpp"
#include "onestack/msgs/sensors.hpp"
#include "onestack/runtime/scheduler.hpp"
#include "onestack/scenario/scenario.hpp"
#include "onestack/topics.hpp"

using namespace onestack;
using namespace onestack::runtime;

namespace {
const std::string kSrc = ONESTACK_SOURCE_DIR;

// A scenario file written for one test.
std::string scenario_file(const std::string& name, const std::string& body) {
  const std::string path = std::filesystem::temp_directory_path() / ("onestack_sim_" + name + ".yaml");
  std::ofstream(path) << "scenario: " << name << "\nmap: " << kSrc << "/configs/maps/town_right.osm\n" << body;
  return path;
}

// `vehicle_params`: more entries of sim_vehicle's params map (", key: value, ...").
std::unique_ptr<Pipeline> pipeline(PluginRegistry& reg, const std::string& scenario, const std::string& vehicle,
                                   const std::string& extra, const std::string& vehicle_params = "") {
  const std::string v = kSrc + "/vehicles/" + vehicle + ".yaml";
  const std::string yaml = "components:\n  - {name: map, component: lanelet2_map_loader, params: {file: " + kSrc +
                           "/configs/maps/town_right.osm}}\n  - {name: vehicle, component: sim_vehicle, params: {scenario: " +
                           scenario + ", vehicle: " + v + vehicle_params + "}}\n  - {name: world, component: sim_world, params: {scenario: " +
                           scenario + "}}\n" + extra;
  std::string text = yaml;
  for (std::size_t p; (p = text.find("$S")) != std::string::npos;) text.replace(p, 2, scenario);
  for (std::size_t p; (p = text.find("$V")) != std::string::npos;) text.replace(p, 2, v);
  return std::make_unique<Pipeline>(PipelineConfig::parse(text, kSrc + "/configs/test.yaml"), reg);
}
// Records the first object's position and speed at every step (holding no messages,
// so the simulator's loan pools never run dry).
struct Probe final : Component {
  static inline std::vector<std::array<double, 3>> seen;
  Context* ctx = nullptr;
  Reader<msgs::ObjectList>* in = nullptr;
  void configure(Context& c) override {
    ctx = &c;
    in = c.reader<msgs::ObjectList>("sim/objects");
    c.set_default_trigger(Trigger::on_message("sim/objects"));
  }
  void step() override {
    if (auto l = in->latest(); l && !l->objects.empty())
      seen.push_back({to_seconds(ctx->now()), l->objects[0].position.x, l->objects[0].velocity});
  }
};
const ComponentFactory kProbe{"test_probe", "generic", "", []() { return ParamSchema{}; }, []() -> Component* { return new Probe(); }};
}  // namespace

TEST_CASE("LiDAR rays hit the ground and a parked car at the geometric range") {
  PluginRegistry reg;
  reg.scan({ONESTACK_PLUGIN_DIR});
  const auto s = scenario_file("lidar", "ego: {start: {x: -200, y: -5.25, yaw_deg: 0}, goals: [{x: -100, y: -5.25}]}\n"
                                        "actors: [{id: box, type: parked_car, start: {x: -180, y: -5.25, yaw_deg: 0}, length: 4, width: 2, height: 1.5}]\n");
  auto p = pipeline(reg, s, "cocar", "  - {name: lidar, component: sim_lidar, params: {scenario: $S, vehicle: $V}}\n");
  auto* front = static_cast<Topic<msgs::PointCloud>*>(p->topic("sensors/lidar/0"))->add_reader("test", ReaderOptions::latest());
  make_scheduler(p->config().scheduler)->run(*p, from_seconds(0.3));
  auto cloud = front->latest();
  REQUIRE(cloud);
  CHECK(cloud->sensor_id == 0);
  // The front sensor is 3.70 m ahead of the rear axle (x = -200): the box's rear face is at
  // x = -182, so the straight-ahead rays of the upper layers return 14.3 m.
  bool box_hit = false, ground_hit = false;
  for (const auto& pt : cloud->points) {
    const double az = std::atan2(pt.y, pt.x);
    const double r = std::hypot(pt.x, std::hypot(pt.y, pt.z));
    if (std::abs(az) < 0.01 && pt.z > -0.4 && std::abs(pt.x - 14.3) < 0.2) box_hit = true;
    if (pt.z < -0.3 && std::abs(pt.z + 0.45) < 0.15 && r > 10) ground_hit = true;  // sensor 0.45 m above ground
  }
  CHECK(box_hit);
  CHECK(ground_hit);
  CHECK(cloud->points.size() > 500);
  CHECK(cloud->points.size() <= 4 * 440);
}

TEST_CASE("GNSS fixes project back onto the ground truth, and outages drop them") {
  PluginRegistry reg;
  reg.scan({ONESTACK_PLUGIN_DIR});
  const auto s = scenario_file("gnss", "ego: {start: {x: -200, y: -5.25, yaw_deg: 0}, goals: [{x: -100, y: -5.25}]}\n");
  auto p = pipeline(reg, s, "ez10_shuttle",
                    "  - {name: gnss, component: sim_gnss_imu, params: {scenario: $S, vehicle: $V, gnss_outages_s: [1.0, 2.0]}}\n");
  auto* fixes = static_cast<Topic<msgs::GnssFix>*>(p->topic(topics::kGnss))->add_reader("test", ReaderOptions::queue(1000));
  make_scheduler(p->config().scheduler)->run(*p, from_seconds(3.0));
  map::Projector proj(map::load_osm_file(kSrc + "/configs/maps/town_right.osm")->origin);  // the map's origin
  int n = 0, in_outage = 0;
  double err2 = 0;
  while (auto f = fixes->take()) {
    const double t = to_seconds(f->stamp);
    if (t >= 1.0 && t < 2.0) ++in_outage;
    const auto xy = proj.forward(f->position.latitude, f->position.longitude);
    err2 += std::pow(xy.x - (-200.0), 2) + std::pow(xy.y - (-5.25), 2);  // antenna above the reference point
    ++n;
  }
  CHECK(n == 21);  // 10 Hz over 3 s, minus the 1 s outage
  CHECK(in_outage == 0);
  CHECK(std::sqrt(err2 / n) < 0.1);  // 2 cm noise
}

TEST_CASE("IDM vehicles stop at a red light and go on green") {
  PluginRegistry reg;
  reg.scan({ONESTACK_PLUGIN_DIR});
  const auto s = scenario_file("idm",
                               "ego: {start: {x: -240, y: 5.25, yaw_deg: 180}, goals: [{x: -245, y: 5.25}]}\n"
                               "actors: [{id: car, type: vehicle, start: {x: -100, y: -5.25, yaw_deg: 0}, goals: [{x: 100, y: -5.25}], speed: 10}]\n"
                               "lights: {programs: [{id: 100000, phases: [{state: red, duration_s: 30}, {state: green, duration_s: 60}]}]}\n");
  reg.add_builtin(&kProbe, "test");
  auto p = pipeline(reg, s, "cocar", "  - {name: probe, component: test_probe}\n");
  Probe::seen.clear();
  make_scheduler(p->config().scheduler)->run(*p, from_seconds(45.0));
  double x_at_25 = 0, v_at_25 = -1, x_at_45 = 0;
  for (const auto& [t, x, v] : Probe::seen) {
    if (std::abs(t - 25) < 0.01) x_at_25 = x, v_at_25 = v;
    if (std::abs(t - 45) < 0.01) x_at_45 = x;
  }
  CHECK(x_at_25 < -16);                 // before the stop line at x = -16
  CHECK(x_at_25 > -30);                 // and close to it
  CHECK(v_at_25 == Approx(0).margin(0.05));
  CHECK(x_at_45 > 20);                  // through the intersection after the light turned green
}

namespace {
// Records every object of a topic at every step: (t, id, x, y, v).
struct Track {
  double t, x, y, v;
  std::uint64_t id;
};
struct AllProbe final : Component {
  static inline std::map<std::string, std::vector<Track>> seen;  // by topic
  Context* ctx = nullptr;
  Reader<msgs::ObjectList>* in = nullptr;
  std::string topic;
  void configure(Context& c) override {
    ctx = &c;
    topic = c.params().get_string("topic");
    in = c.reader<msgs::ObjectList>(topic);
    c.set_default_trigger(Trigger::on_message(topic));
  }
  void step() override {
    if (auto l = in->latest())
      for (const auto& o : l->objects) seen[topic].push_back({to_seconds(ctx->now()), o.position.x, o.position.y, o.velocity, o.id});
  }
};
const ComponentFactory kAllProbe{"test_all_probe", "generic", "",
                                 []() {
                                   ParamSchema s;
                                   s.add_string("topic", "sim/objects", "topic");
                                   return s;
                                 },
                                 []() -> Component* { return new AllProbe(); }};

std::vector<Track> of(const std::string& topic, std::uint64_t id) {
  std::vector<Track> out;
  for (const auto& t : AllProbe::seen[topic])
    if (t.id == id) out.push_back(t);
  return out;
}
Track at(const std::vector<Track>& tr, double t) {
  for (const auto& x : tr)
    if (x.t >= t - 1e-6) return x;
  return tr.empty() ? Track{NAN, NAN, NAN, NAN, 0} : tr.back();
}

std::string urban_scenario(const std::string& name, const std::string& body) {
  const std::string path = std::filesystem::temp_directory_path() / ("onestack_sim_" + name + ".yaml");
  std::ofstream(path) << "scenario: " << name << "\nmap: " << kSrc << "/configs/maps/urban_right.osm\n" << body;
  return path;
}

// map + world + probes; the ego stands (scripted, no script).
void run_world(const std::string& scen, const std::string& map, double duration, const std::string& extra = "") {
  PluginRegistry reg;
  reg.scan({ONESTACK_PLUGIN_DIR});
  reg.add_builtin(&kAllProbe, "test");
  const std::string yaml = "components:\n  - {name: map, component: lanelet2_map_loader, params: {file: " + kSrc + "/configs/maps/" + map +
                           "}}\n  - {name: ego, component: sim_scripted_ego, params: {scenario: " + scen +
                           "}}\n  - {name: world, component: sim_world, params: {scenario: " + scen +
                           "}}\n  - {name: probe, component: test_all_probe}\n" + extra;
  Pipeline p(PipelineConfig::parse(yaml, kSrc + "/configs/test.yaml"), reg);
  topics::apply_topic_table(p);
  AllProbe::seen.clear();
  make_scheduler(p.config().scheduler)->run(p, from_seconds(duration));
}
}  // namespace

TEST_CASE("perception stand-in: a roof sensor does not see behind a truck or a building") {
  // Town: the ego (CoCar, roof sensor 1.76 m) at x = -200 in the outer eastbound lane; a
  // 3.2 m high truck 15 m ahead hides a pedestrian right behind it; one beside the road is
  // in plain view.
  const auto s = scenario_file("occlusion", "ego: {start: {x: -200, y: -5.25, yaw_deg: 0}, goals: [{x: -100, y: -5.25}]}\n"
                                            "actors:\n"
                                            "  - {id: truck, type: parked_car, start: {x: -180, y: -5.25, yaw_deg: 0}, length: 8, width: 2.5, height: 3.2}\n"
                                            "  - {id: hidden, type: pedestrian, path: [{x: -175, y: -5.25}, {x: -175, y: -5.2}], speed: 0}\n"
                                            "  - {id: open, type: pedestrian, path: [{x: -175, y: 12}, {x: -175, y: 12.1}], speed: 0}\n");
  run_world(s, "town_right.osm", 1.0,
            "  - {name: perception, component: ground_truth_perception, params: {vehicle: " + kSrc + "/vehicles/cocar.yaml}}\n"
            "  - {name: probe2, component: test_all_probe, params: {topic: perception/objects}}\n");
  CHECK(!of("perception/objects", 1).empty());  // the truck
  CHECK(of("perception/objects", 2).empty());   // behind it
  CHECK(!of("perception/objects", 3).empty());
  CHECK(!of("sim/objects", 2).empty());         // the world has it
  // Urban: approaching the junction J1 from the south, a car on the west arm is behind the
  // corner building; a car ahead on the north arm is seen.
  const auto u = urban_scenario("occlusion_building", "ego: {start: {x: -98.5, y: 75, yaw_deg: 90}, goals: [{x: -98.5, y: 200}]}\n"
                                                      "actors:\n"
                                                      "  - {id: west, type: parked_car, start: {x: -118, y: 98.5, yaw_deg: 0}}\n"
                                                      "  - {id: north, type: parked_car, start: {x: -101.5, y: 125, yaw_deg: -90}}\n");
  run_world(u, "urban_right.osm", 1.0,
            "  - {name: perception, component: ground_truth_perception, params: {vehicle: " + kSrc + "/vehicles/cocar.yaml}}\n"
            "  - {name: probe2, component: test_all_probe, params: {topic: perception/objects}}\n");
  CHECK(of("perception/objects", 1).empty());
  CHECK(!of("perception/objects", 2).empty());
  // Without occlusion both are reported.
  run_world(u, "urban_right.osm", 1.0,
            "  - {name: perception, component: ground_truth_perception, params: {vehicle: " + kSrc +
                "/vehicles/cocar.yaml, occlusion: false}}\n  - {name: probe2, component: test_all_probe, params: {topic: perception/objects}}\n");
  CHECK(!of("perception/objects", 1).empty());
}

TEST_CASE("actors: a cut-in on cue, emergency braking on cue, a cyclist") {
  const auto s = scenario_file("cut_in", "ego: {start: {x: -240, y: 5.25, yaw_deg: 180}, goals: [{x: -245, y: 5.25}]}\n"
                                         "actors:\n"
                                         "  - {id: cutter, type: vehicle, start: {x: -240, y: -5.25, yaw_deg: 0}, goals: [{x: -20, y: -1.75}], speed: 8, initial_speed: 8,"
                                         " lane_change: {at_s: 2, to: left}, mobil: false}\n"
                                         "  - {id: braker, type: vehicle, start: {x: -150, y: -5.25, yaw_deg: 0}, goals: [{x: -20, y: -5.25}], speed: 10, initial_speed: 10,"
                                         " brake: {at_s: 2, decel: 6}, mobil: false}\n"
                                         "  - {id: bike, type: cyclist, start: {x: -100, y: 5.25, yaw_deg: 180}, goals: [{x: -200, y: 5.25}]}\n");
  run_world(s, "town_right.osm", 8.0);
  const auto cutter = of("sim/objects", 1), braker = of("sim/objects", 2), bike = of("sim/objects", 3);
  // Its route would change lanes where it crosses over (x in [-198, -172]); the cue at 2 s
  // (x = -224) moves it to the inner lane before (a diagonal over max(12 m, 2.5 s)).
  CHECK(at(cutter, 1.9).y == Approx(-5.25).margin(0.05));   // still in the outer lane
  CHECK(at(cutter, 5.0).x < -198);
  CHECK(at(cutter, 5.0).y == Approx(-1.75).margin(0.05));   // in the inner lane after the cue (2.5 s diagonal)
  // 10 m/s braking at 6 m/s^2 from t = 2: standstill after 1.67 s, 8.33 m further.
  CHECK(at(braker, 5.0).v == 0);
  CHECK(at(braker, 5.0).x - at(braker, 2.0).x == Approx(10 * 10 / 12.0).margin(0.6));
  CHECK(at(bike, 8.0).v > 4.0);  // towards a cyclist's default desired speed, 5 m/s
  CHECK(at(bike, 8.0).v <= 5.0);
}

TEST_CASE("actors: MOBIL overtakes a slow car when the other lane is free") {
  const auto s = scenario_file("mobil", "ego: {start: {x: -240, y: 5.25, yaw_deg: 180}, goals: [{x: -245, y: 5.25}]}\n"
                                        "actors:\n"
                                        "  - {id: slow, type: vehicle, start: {x: -190, y: -5.25, yaw_deg: 0}, goals: [{x: 100, y: -5.25}], speed: 4, initial_speed: 4}\n"
                                        "  - {id: fast, type: vehicle, start: {x: -230, y: -5.25, yaw_deg: 0}, goals: [{x: 100, y: -5.25}], speed: 12, initial_speed: 10}\n");
  run_world(s, "town_right.osm", 20.0);
  const auto slow = of("sim/objects", 1), fast = of("sim/objects", 2);
  bool left = false;
  for (const auto& p : fast) left = left || std::abs(p.y + 1.75) < 0.1;
  CHECK(left);                                  // it moved to the inner lane
  CHECK(at(fast, 20).x > at(slow, 20).x + 10);  // and passed
  // With MOBIL off it stays behind.
  const auto s2 = scenario_file("no_mobil", "ego: {start: {x: -240, y: 5.25, yaw_deg: 180}, goals: [{x: -245, y: 5.25}]}\n"
                                            "actors:\n"
                                            "  - {id: slow, type: vehicle, start: {x: -190, y: -5.25, yaw_deg: 0}, goals: [{x: 100, y: -5.25}], speed: 4, initial_speed: 4}\n"
                                            "  - {id: fast, type: vehicle, start: {x: -230, y: -5.25, yaw_deg: 0}, goals: [{x: 100, y: -5.25}], speed: 12, initial_speed: 10, mobil: false}\n");
  run_world(s2, "town_right.osm", 20.0);
  CHECK(at(of("sim/objects", 2), 20).x < at(of("sim/objects", 1), 20).x);
}

TEST_CASE("actors: right before left at an unmarked junction, the priority road at a T") {
  // J2 (-20, 100): 'south' comes up street C, 'west' along street D; 'south' is on the
  // right of 'west', so 'west' waits although it would arrive first.
  const auto s = urban_scenario("rbl", "ego: {start: {x: 100, y: 180, yaw_deg: 90}, goals: [{x: 101.5, y: 240}]}\n"
                                       "actors:\n"
                                       "  - {id: west, type: vehicle, start: {x: -60, y: 98.5, yaw_deg: 0}, goals: [{x: 40, y: 98.5}], speed: 8, initial_speed: 8}\n"
                                       "  - {id: south, type: vehicle, start: {x: -18.5, y: 55, yaw_deg: 90}, goals: [{x: -18.5, y: 190}], speed: 8, initial_speed: 8}\n");
  run_world(s, "urban_right.osm", 18.0);
  const auto west = of("sim/objects", 1), south = of("sim/objects", 2);
  double west_enters = INFINITY, south_leaves = INFINITY, west_min_v = 99;
  for (const auto& p : west) {
    if (p.x > -28 && !std::isfinite(west_enters)) west_enters = p.t;
    if (p.x < -28) west_min_v = std::min(west_min_v, p.v);
  }
  for (const auto& p : south)
    if (p.y > 108 && !std::isfinite(south_leaves)) south_leaves = p.t;
  CHECK(west_min_v < 1.0);              // it stopped
  CHECK(west_enters > south_leaves);    // and went after 'south' had crossed
  CHECK(at(west, 18).x > -12);          // then drove through
  // Turned off, 'west' does not wait.
  const auto n = urban_scenario("rbl_off", "ego: {start: {x: 100, y: 180, yaw_deg: 90}, goals: [{x: 101.5, y: 240}]}\n"
                                           "actors:\n"
                                           "  - {id: west, type: vehicle, start: {x: -60, y: 98.5, yaw_deg: 0}, goals: [{x: 40, y: 98.5}], speed: 8, initial_speed: 8, yields: false}\n"
                                           "  - {id: south, type: vehicle, start: {x: -18.5, y: 55, yaw_deg: 90}, goals: [{x: -18.5, y: 190}], speed: 8, initial_speed: 8, yields: false}\n");
  run_world(n, "urban_right.osm", 14.0);
  double min_v = 99;
  for (const auto& p : of("sim/objects", 1)) min_v = std::min(min_v, p.v);
  CHECK(min_v > 5);
  // JA: leaving street A onto the arterial, 'side' yields to 'main' (the right_of_way element).
  const auto t = urban_scenario("priority", "ego: {start: {x: 200, y: 180, yaw_deg: 90}, goals: [{x: 101.5, y: 240}]}\n"
                                            "actors:\n"
                                            "  - {id: main, type: vehicle, start: {x: -160, y: -1.75, yaw_deg: 0}, goals: [{x: 40, y: -1.75}], speed: 12, initial_speed: 12, mobil: false}\n"
                                            "  - {id: side, type: vehicle, start: {x: -101.5, y: 40, yaw_deg: -90}, goals: [{x: 40, y: -1.75}], speed: 8, initial_speed: 6}\n");
  run_world(t, "urban_right.osm", 14.0);
  const auto side = of("sim/objects", 2), main = of("sim/objects", 1);
  double side_min_v = 99, side_out = INFINITY, main_past = INFINITY;
  for (const auto& p : side) {
    if (p.y > 15) side_min_v = std::min(side_min_v, p.v);
    if (p.y < 5 && !std::isfinite(side_out)) side_out = p.t;
  }
  for (const auto& p : main)
    if (p.x > -88 && !std::isfinite(main_past)) main_past = p.t;
  CHECK(side_min_v < 1.0);
  CHECK(side_out > main_past);
}

TEST_CASE("sensors: RTK float windows and outages from the scenario, odometry with bias") {
  const auto s = scenario_file("faults", "ego: {start: {x: -200, y: -5.25, yaw_deg: 0}, speed: 10, goals: [{x: -100, y: -5.25}]}\n"
                                         "sensors: {gnss_float_s: [1.0, 2.0], gnss_outages_s: [2.5, 3.0], gnss_float_noise_m: 0.5,"
                                         " odometry_speed_scale: 1.05, odometry_yaw_rate_bias: 0.01}\n");
  PluginRegistry reg;
  reg.scan({ONESTACK_PLUGIN_DIR});
  auto p = pipeline(reg, s, "cocar", "  - {name: gnss, component: sim_gnss_imu, params: {scenario: $S, vehicle: $V}}\n");
  auto* fixes = static_cast<Topic<msgs::GnssFix>*>(p->topic(topics::kGnss))->add_reader("test", ReaderOptions::queue(1000));
  auto* state = static_cast<Topic<msgs::VehicleState>*>(p->topic(topics::kVehicleState))->add_reader("test", ReaderOptions::queue(1000));
  auto* truth = static_cast<Topic<msgs::Pose>*>(p->topic("sim/ground_truth"))->add_reader("test", ReaderOptions::queue(1000));
  make_scheduler(p->config().scheduler)->run(*p, from_seconds(3.5));
  int fl = 0, fixed = 0, in_outage = 0;
  while (auto f = fixes->take()) {
    const double t = to_seconds(f->stamp);
    if (t >= 2.5 && t < 3.0) ++in_outage;
    if (f->status == msgs::GnssFix::Status::kRtkFloat) {
      ++fl;
      CHECK(t >= 1.0);
      CHECK(t < 2.0);
      CHECK(f->position_covariance[0] == Approx(0.25));
    } else {
      ++fixed;
    }
  }
  CHECK(fl == 10);
  CHECK(fixed == 21);  // 10 Hz over 0..3.5 s (36) minus the float second (10) and the 0.5 s outage (5)
  CHECK(in_outage == 0);
  // sim_vehicle's odometry, sample for sample: the true speed times 1.05, the yaw rate plus
  // the bias (no command: the speed decays from 10 m/s).
  int moving = 0;
  for (int i = 0; i < 50; ++i) {
    auto st = state->take();
    auto tr = truth->take();
    REQUIRE(st);
    REQUIRE(tr);
    REQUIRE(st->stamp == tr->stamp);
    moving += tr->linear_velocity.x > 1;
    CHECK(st->speed == Approx(1.05 * tr->linear_velocity.x));
    CHECK(st->yaw_rate == Approx(tr->angular_velocity.z + 0.01).margin(1e-9));
  }
  CHECK(moving > 10);
}

TEST_CASE("the ego starts at its body centre when the scenario says so (CommonRoad)") {
  PluginRegistry reg;
  reg.scan({ONESTACK_PLUGIN_DIR});
  const auto s = scenario_file("start_center", "ego: {start: {x: -200, y: -5.25, yaw_deg: 0}, start_at: center, goals: [{x: -100, y: -5.25}]}\n");
  auto p = pipeline(reg, s, "cocar", "");
  auto* truth = static_cast<Topic<msgs::Pose>*>(p->topic("sim/ground_truth"))->add_reader("test", ReaderOptions::queue(10));
  make_scheduler(p->config().scheduler)->run(*p, from_seconds(0.001));
  auto first = truth->take();
  REQUIRE(first);
  CHECK(first->pose.position.x == Approx(-200 - (4.63 / 2 - 0.90)));  // the rear axle, 1.415 m behind the centre
}

TEST_CASE("LiDAR rays hit the map's static geometry: the urban town's noise wall") {
  // The CoCar at x = -200 in the arterial's outer eastbound lane (y = -5.25); the noise wall
  // runs along y = -12 (0.2 m thick, 3 m high). The front-right sensor (3.40, -0.85), yawed
  // -60 deg, sees it straight to the car's right at sensor azimuth -30 deg: 5.8 m.
  PluginRegistry reg;
  reg.scan({ONESTACK_PLUGIN_DIR});
  const auto s = urban_scenario("lidar_wall", "ego: {start: {x: -200, y: -5.25, yaw_deg: 0}, goals: [{x: -100, y: -5.25}]}\n");
  const std::string v = kSrc + "/vehicles/cocar.yaml";
  const std::string yaml = "components:\n  - {name: map, component: lanelet2_map_loader, params: {file: " + kSrc +
                           "/configs/maps/urban_right.osm}}\n  - {name: ego, component: sim_scripted_ego, params: {scenario: " + s +
                           "}}\n  - {name: lidar, component: sim_lidar, params: {scenario: " + s + ", vehicle: " + v + "}}\n";
  Pipeline p(PipelineConfig::parse(yaml, kSrc + "/configs/test.yaml"), reg);
  auto* right = static_cast<Topic<msgs::PointCloud>*>(p.topic("sensors/lidar/2"))->add_reader("test", ReaderOptions::latest());
  make_scheduler(p.config().scheduler)->run(p, from_seconds(0.3));
  auto cloud = right->latest();
  REQUIRE(cloud);
  bool wall = false;
  for (const auto& pt : cloud->points) {
    const double az = std::atan2(pt.y, pt.x) * 180 / M_PI, r = std::hypot(pt.x, pt.y);
    if (std::abs(az + 30) < 0.5 && pt.z > -0.2 && std::abs(r - 5.8) < 0.3) wall = true;
  }
  CHECK(wall);
}

namespace {
// Commands 10 m/s with no acceleration at 50 Hz until `until_s`, then falls silent (a
// hung controller).
struct Commander final : Component {
  static inline double until_s = 1.0;
  Context* ctx = nullptr;
  Writer<msgs::ControlCommand> out;
  void configure(Context& c) override {
    ctx = &c;
    out = c.writer<msgs::ControlCommand>(topics::kControlCommand);
    c.set_default_trigger(Trigger::periodic(50));
  }
  void step() override {
    if (to_seconds(ctx->now()) > until_s + 1e-9) return;
    msgs::ControlCommand cmd;
    cmd.stamp = ctx->now();
    cmd.velocity = 10;
    cmd.acceleration = 0;
    out.publish(cmd);
  }
};
const ComponentFactory kCommander{"test_commander", "generic", "", []() { return ParamSchema{}; },
                                  []() -> Component* { return new Commander(); }};
}  // namespace

TEST_CASE("the simulated vehicle brakes when its controller falls silent (command timeout)") {
  PluginRegistry reg;
  reg.scan({ONESTACK_PLUGIN_DIR});
  reg.add_builtin(&kCommander, "test");
  const auto s = scenario_file("command_timeout", "ego: {start: {x: -200, y: -5.25, yaw_deg: 0}, speed: 10, goals: [{x: 100, y: -5.25}]}\n");
  for (const double timeout_ms : {200.0, 0.0}) {
    CAPTURE(timeout_ms);
    auto pp = pipeline(reg, s, "cocar", "  - {name: ctrl, component: test_commander}\n",
                       ", command_timeout_ms: " + std::to_string(timeout_ms));
    Pipeline& p = *pp;
    auto* state = static_cast<Topic<msgs::VehicleState>*>(p.topic(topics::kVehicleState))->add_reader("test", ReaderOptions::queue(1000));
    std::map<int, double> speed;  // per 0.1 s
    make_scheduler(p.config().scheduler)->run(p, from_seconds(4.5));
    while (auto m = state->take()) speed[static_cast<int>(std::lround(to_seconds(m->stamp) * 10))] = m->speed;
    REQUIRE(speed.count(10));
    REQUIRE(speed.count(45));
    CHECK(speed[10] == Approx(10).margin(0.3));  // commanded until 1.0 s
    CHECK(speed[12] == Approx(10).margin(0.3));  // within the timeout: the last command holds
    if (timeout_ms > 0) {
      CHECK(speed[20] < 9.0);   // braking since 1.2 s (jerk-limited towards 6 m/s²)
      CHECK(speed[45] < 0.05);  // at a standstill
    } else {
      CHECK(speed[20] == Approx(10).margin(0.3));  // off: the last command holds for ever
      CHECK(speed[45] == Approx(10).margin(0.3));
    }
  }
}
