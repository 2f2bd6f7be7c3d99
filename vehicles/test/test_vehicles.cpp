#include <cmath>

#include <catch2/catch.hpp>

#include "onestack/runtime/error.hpp"
#include "onestack/vehicles/vehicle.hpp"

using namespace onestack;
using namespace onestack::vehicles;

namespace {
const std::string kDir = std::string(ONESTACK_SOURCE_DIR) + "/vehicles/";

msgs::ControlCommand curvature(double k, double a) {
  msgs::ControlCommand c;
  c.curvature = k;
  c.acceleration = a;
  return c;
}

// Drives `model` for `seconds` at 100 Hz with a fixed command.
void drive(VehicleModel& m, const msgs::ControlCommand& c, double seconds, double& t) {
  for (int i = 0; i < static_cast<int>(seconds * 100 + 0.5); ++i) {
    m.command(c, runtime::from_seconds(t));
    m.step(0.01, runtime::from_seconds(t));
    t += 0.01;
  }
}
}  // namespace

TEST_CASE("the shipped vehicles load with the paper's sensor setups") {
  auto car = VehicleDescription::load(kDir + "cocar.yaml");
  CHECK(car.name == "cocar");
  CHECK(car.steering == SteeringKind::kFrontAckermann);
  CHECK(car.reference == ReferencePoint::kRearAxleCenter);
  CHECK(car.length == Approx(4.63));
  CHECK(car.lidars().size() == 5);
  CHECK(car.lidars()[0]->layers == 4);
  CHECK(car.lidars()[0]->rays_per_scan() == 4 * 440);
  auto shuttle = VehicleDescription::load(kDir + "ez10_shuttle.yaml");
  CHECK(shuttle.steering == SteeringKind::kDualAxle);
  CHECK(shuttle.reference == ReferencePoint::kAxlesCenter);
  CHECK(shuttle.lidars().size() == 6);
  std::size_t rays = 0;
  for (const auto* l : shuttle.lidars()) rays += l->rays_per_scan();
  CHECK(rays == 6 * 16 * 1800);  // about 170k rays a frame
  CHECK(shuttle.max_speed < car.max_speed);
  CHECK(shuttle.max_steer_rate < car.max_steer_rate);
}

TEST_CASE("vehicle files are checked strictly with file:line:column") {
  auto error = [](const std::string& yaml) {
    try {
      VehicleDescription::parse(yaml, "v.yaml");
    } catch (const runtime::ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string base =
      "name: t\ndimensions: {length: 4, width: 2, height: 1.5, wheelbase: 2.5, front_overhang: 0.8, rear_overhang: 0.7}\n"
      "reference_point: rear_axle_center\nsteering: {kind: front_ackermann, max_angle_deg: 30, max_rate_deg_s: 30, "
      "time_constant_s: 0.1}\nlimits: {max_speed: 10, max_reverse_speed: 1, max_acceleration: 2, max_deceleration: 5, "
      "max_jerk: 3}\nactuator_delay_s: 0.1\n";
  CHECK(error(base).empty());
  CHECK(error(base + "wheels: 4\n").rfind("v.yaml:7:1: unknown key 'wheels' in the vehicle file", 0) == 0);
  CHECK(error(base + "sensors:\n  - {name: l, type: radar, pose: {x: 0, y: 0, z: 0}, rate_hz: 10}\n") ==
        "v.yaml:8:21: sensor type: 'radar' is not one of gnss_ins, imu, lidar");
  std::string bad = base;
  bad.replace(bad.find("max_speed: 10"), 13, "max_speed: -1");
  CHECK(error(bad).find("v.yaml:5:21: max_speed = -1 is out of range") == 0);
  std::string wrong_len = base;
  wrong_len.replace(wrong_len.find("length: 4"), 9, "length: 5");
  CHECK(error(wrong_len).find("front_overhang + wheelbase + rear_overhang must equal length") != std::string::npos);
}

TEST_CASE("footprint is placed around the reference point") {
  auto car = VehicleDescription::load(kDir + "cocar.yaml");
  auto fp = car.footprint(0, 0, 0);
  CHECK(fp[0].x == Approx(car.wheelbase + car.front_overhang));  // front from the rear axle
  CHECK(fp[2].x == Approx(-car.rear_overhang));
  CHECK(fp[0].y == Approx(car.width / 2));
  auto shuttle = VehicleDescription::load(kDir + "ez10_shuttle.yaml");
  auto fs = shuttle.footprint(0, 0, M_PI / 2);
  CHECK(fs[0].y == Approx(shuttle.length / 2));  // symmetric about the axles' centre
}

TEST_CASE("steady circle: the driven radius matches the commanded curvature, for both steering kinds") {
  for (const char* name : {"cocar.yaml", "ez10_shuttle.yaml"}) {
    INFO(name);
    VehicleModel m(VehicleDescription::load(kDir + name));
    m.reset({0, 0, 0, 3.0, 0, 0, 0, 0, 0});
    const double k = 0.05;  // R = 20 m
    double t = 0;
    drive(m, curvature(k, 0), 5.0, t);  // settle the steering
    const auto s0 = m.state();
    drive(m, curvature(k, 0), 4.0, t);
    const auto s1 = m.state();
    const double dyaw = std::remainder(s1.yaw - s0.yaw, 2 * M_PI);
    CHECK(dyaw / (s1.odometer - s0.odometer) == Approx(k).epsilon(0.01));
    CHECK(s1.v == Approx(s0.v));  // zero acceleration holds the speed (it braked only before the first command arrived)
    CHECK(s0.v > 2.5);
  }
}

TEST_CASE("actuator delay, steering rate limit, acceleration and jerk limits") {
  auto d = VehicleDescription::load(kDir + "ez10_shuttle.yaml");
  VehicleModel m(d);
  m.reset({});
  double t = 0;
  // Full steering request: nothing happens during the 0.2 s delay, then the rate limit rules.
  drive(m, curvature(d.max_curvature(), 0), 0.19, t);
  CHECK(m.state().front_steer == 0);
  drive(m, curvature(d.max_curvature(), 0), 1.0, t);
  CHECK(m.state().front_steer <= d.max_steer_rate * 1.01 + 1e-9);
  CHECK(m.state().front_steer > 0);
  CHECK(m.state().rear_steer == Approx(-m.state().front_steer));  // opposite phase
  // Acceleration far beyond the limit: jerk-limited ramp, then the speed limit.
  VehicleModel a(d);
  a.reset({});
  t = 0;
  drive(a, curvature(0, 50), 0.2 + 0.3, t);
  CHECK(a.state().a == Approx(d.max_jerk * 0.3).margin(0.03));
  drive(a, curvature(0, 50), 20, t);
  CHECK(a.state().v == Approx(d.max_speed));
  // Braking stops at zero, it never reverses.
  drive(a, curvature(0, -50), 20, t);
  CHECK(a.state().v == 0);
}
