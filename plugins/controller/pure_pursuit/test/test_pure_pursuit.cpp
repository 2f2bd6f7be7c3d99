// The tracker in closed loop with the vehicle model (no runtime): it converges onto an
// offset straight trajectory and follows a circle, for both steering kinds.
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include <catch2/catch.hpp>

#include "onestack/vehicles/vehicle.hpp"
#include "pure_pursuit.hpp"

using namespace onestack;

namespace {
std::shared_ptr<msgs::Curvepoints> circle(double radius, double v, double x0, double y0) {
  auto t = std::make_shared<msgs::Curvepoints>();
  t->spacing = 0.5;
  const double dphi = 0.5 / radius;
  for (int i = 0; i < 500; ++i) {
    const double phi = -M_PI / 2 + i * dphi;
    t->push_back({x0 + radius * std::cos(phi), y0 + radius * (std::sin(phi) + 1), phi + M_PI / 2, 1 / radius, v, 0});
  }
  return t;
}

// Drives `steps` cycles of 20 ms; returns the final lateral distance to the circle.
double drive(const char* vehicle_file, double radius, double start_offset) {
  auto d = vehicles::VehicleDescription::load(std::string(ONESTACK_SOURCE_DIR) + "/vehicles/" + vehicle_file);
  vehicles::VehicleModel model(d);
  model.reset({0, start_offset, 0, 3.0, 0, 0, 0, 0, 0});
  plugins::PurePursuit pp;
  runtime::Params params = runtime::Params::defaults(plugins::PurePursuit::schema());
  params.set("vehicle", std::string(ONESTACK_SOURCE_DIR) + "/vehicles/" + vehicle_file);
  pp.apply(params, [](const std::string& f) { return f; });
  pp.start();
  stages::ControllerInputs in;
  in.trajectory = circle(radius, 3.0, 0, 0);
  double err = 0;
  for (int k = 0; k < 1000; ++k) {
    const auto now = runtime::from_seconds(k * 0.02);
    const auto& s = model.state();
    auto pose = std::make_shared<msgs::Pose>();
    pose->pose.position = {s.x, s.y, 0};
    pose->pose.orientation = msgs::Quaternion::from_yaw(s.yaw);
    auto vs = std::make_shared<msgs::VehicleState>();
    vs->speed = s.v;
    in.pose = pose;
    in.vehicle = vs;
    in.now = now;
    auto cmd = pp.control(in);
    REQUIRE(cmd);
    model.command(*cmd, now);
    model.step(0.02, now);
    err = std::abs(std::hypot(model.state().x, model.state().y - radius) - radius);
    if (std::getenv("PP_DEBUG") && k % 50 == 0)
      std::printf("%s t %.1f x %.2f y %.2f yaw %.2f v %.2f k %.4f fs %.3f rs %.3f err %.2f\n", vehicle_file, k * 0.02, model.state().x,
                  model.state().y, model.state().yaw, model.state().v, cmd->curvature, model.state().front_steer, model.state().rear_steer, err);
  }
  return err;
}
}  // namespace

TEST_CASE("pure pursuit converges onto the path and holds a circle") {
  // Start 1 m beside a circle of R 30 m, speed 3 m/s, 20 s of driving.
  CHECK(drive("cocar.yaml", 30, -1.0) < 0.15);
  CHECK(drive("ez10_shuttle.yaml", 30, -1.0) < 0.15);
}
