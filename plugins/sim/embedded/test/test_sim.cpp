// The embedded simulator's components in small pipelines.
#include <cmath>
#include <cstring>
#include <fstream>

#include <catch2/catch.hpp>

#include "onestack/map/osm_loader.hpp"
#include "onestack/map/projector.hpp"
#include "onestack/runtime/plugin.hpp"
#include "onestack/msgs/environment.hpp"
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

std::unique_ptr<Pipeline> pipeline(PluginRegistry& reg, const std::string& scenario, const std::string& vehicle,
                                   const std::string& extra) {
  const std::string v = kSrc + "/vehicles/" + vehicle + ".yaml";
  const std::string yaml = "components:\n  - {name: map, component: lanelet2_map_loader, params: {file: " + kSrc +
                           "/configs/maps/town_right.osm}}\n  - {name: vehicle, component: sim_vehicle, params: {scenario: " +
                           scenario + ", vehicle: " + v + "}}\n  - {name: world, component: sim_world, params: {scenario: " +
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
