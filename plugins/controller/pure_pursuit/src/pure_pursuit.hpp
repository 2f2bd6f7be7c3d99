#pragma once
// Geometric path tracker (paper Sec. II-G2, first version): projects the reference point
// onto the trajectory, steers by pure pursuit towards a look-ahead point, and takes speed
// and acceleration from the trajectory at a temporal look-ahead that covers the actuator
// delay. For steering-rate-limited vehicles it lowers the speed where the trajectory's
// curvature changes faster than the steering can follow.
#include <algorithm>
#include <cmath>
#include <optional>

#include "onestack/stages/controller_stage.hpp"
#include "onestack/vehicles/vehicle.hpp"

namespace onestack::plugins {
namespace rt = onestack::runtime;

class PurePursuit final : public stages::ControllerStage {
 public:
  static rt::ParamSchema schema() {
    rt::ParamSchema s;
    s.add_string("vehicle", "", "vehicle file (wheelbase, steering limits, actuator delay)")
        .add_double("lookahead_time", 0.9, "s", "look-ahead distance per m/s", 0.1, 5)
        .add_double("min_lookahead", 3.0, "m", "shortest look-ahead distance", 0.5, 50)
        .add_double("speed_gain", 0.8, "1/s", "acceleration per m/s of speed error", 0, 10)
        .add_double("delay", -1, "s", "actuator delay to look ahead for (-1: from the vehicle file)", -1, 2)
        .add_double("max_accel", 2.0, "m/s^2", "acceleration command limit", 0.1, 10)
        .add_double("max_decel", 5.0, "m/s^2", "deceleration command limit", 0.1, 15)
        .add_double("max_jerk", 2.5, "m/s^3", "comfort limit on the acceleration command's rate (not applied to braking harder than 4 m/s^2)", 0.1, 50);
    return s;
  }
  void start() override {
    last_ = rt::Time{0};
    last_a_ = 0;
  }
  void configure(rt::Context& ctx) override {
    apply(ctx.params(), [&](const std::string& f) { return ctx.resolve_path(f); });
  }

  // Configuration from validated parameters (`resolve` turns a parameter path into a file).
  template <class Resolve>
  void apply(const rt::Params& p, Resolve resolve) {
    lookahead_time_ = p.get_double("lookahead_time");
    min_lookahead_ = p.get_double("min_lookahead");
    gain_ = p.get_double("speed_gain");
    delay_ = p.get_double("delay");
    max_accel_ = p.get_double("max_accel");
    max_decel_ = p.get_double("max_decel");
    max_jerk_ = p.get_double("max_jerk");
    if (const std::string v = p.get_string("vehicle"); !v.empty()) {
      const auto d = vehicles::VehicleDescription::load(resolve(v));
      if (delay_ < 0) delay_ = d.actuator_delay;
      max_curvature_ = d.max_curvature();
      // Curvature rate the steering can deliver (at straight wheels, the conservative point).
      curvature_rate_ = d.max_steer_rate * (d.steering == vehicles::SteeringKind::kDualAxle ? 2.0 : 1.0) / d.wheelbase;
      max_decel_ = std::min(max_decel_, d.max_deceleration);
      // Look farther ahead when the steering answers late: delay plus the steering lag.
      lookahead_time_ += d.actuator_delay + 2 * d.steer_time_constant;
    }
    if (delay_ < 0) delay_ = 0.1;
  }

  std::optional<msgs::ControlCommand> control(const stages::ControllerInputs& in) override {
    const auto& t = *in.trajectory;
    if (t.num_valid < 2) return std::nullopt;
    const double x = in.pose->pose.position.x, y = in.pose->pose.position.y, yaw = in.pose->pose.orientation.yaw();
    const double v = in.vehicle ? in.vehicle->speed : in.pose->linear_velocity.x;
    // Projection: the nearest point (search the whole trajectory; it is short).
    std::size_t k = 0;
    double best = INFINITY;
    for (std::uint32_t i = 0; i < t.num_valid; ++i) {
      const double d = std::hypot(t.points[i].x - x, t.points[i].y - y);
      if (d < best) best = d, k = i;
    }
    const double ld = std::max(min_lookahead_, std::abs(v) * lookahead_time_);
    std::size_t j = std::min<std::size_t>(t.num_valid - 1, k + static_cast<std::size_t>(ld / t.spacing));
    // Look-ahead point in the vehicle frame.
    const double dx = t.points[j].x - x, dy = t.points[j].y - y;
    const double lx = dx * std::cos(yaw) + dy * std::sin(yaw), ly = -dx * std::sin(yaw) + dy * std::cos(yaw);
    const double dist2 = lx * lx + ly * ly;
    double kappa = dist2 > 1e-6 ? 2 * ly / dist2 : t.points[k].curvature;
    kappa = std::clamp(kappa, -max_curvature_, max_curvature_);
    // Speed at the temporal look-ahead (covers the actuator delay).
    // (at least one metre ahead, so a plan that starts from standstill gets the car moving)
    const double ahead = std::max(1.0, std::max(0.0, v) * delay_);
    const std::size_t m = std::min<std::size_t>(t.num_valid - 1, k + static_cast<std::size_t>(std::ceil(ahead / t.spacing)));
    double v_target = t.points[m].velocity;
    double a_ff = t.points[m].acceleration;
    // Steering-rate limit: v <= (d kappa / dt)_max / |d kappa / ds| over the next points.
    if (curvature_rate_ > 0) {
      double dkds = 0;
      for (std::size_t i = k; i + 1 < t.num_valid && i < k + 40; ++i)
        dkds = std::max(dkds, std::abs(t.points[i + 1].curvature - t.points[i].curvature) / t.spacing);
      if (dkds > 1e-6) v_target = std::min(v_target, curvature_rate_ / dkds);
    }
    msgs::ControlCommand c;
    c.mode = msgs::ControlCommand::Mode::kCurvature;
    c.curvature = kappa;
    c.velocity = v_target;
    double a = a_ff + gain_ * (v_target - v);
    if (v_target < 0.05 && v < 0.3) a = -1.0;  // hold at standstill (gently: no jerk when the wheels stop)
    a = std::clamp(a, -max_decel_, max_accel_);
    // Comfort: limit the command's rate of change, except when braking hard is asked for.
    const double dt = last_.count() > 0 ? rt::to_seconds(in.now - last_) : 0.0;
    if (dt > 0 && dt < 0.5 && a > -4.0) a = std::clamp(a, last_a_ - max_jerk_ * dt, last_a_ + max_jerk_ * dt);
    last_ = in.now;
    last_a_ = a;
    c.acceleration = a;
    return c;
  }

 private:
  double lookahead_time_ = 0.9, min_lookahead_ = 3, gain_ = 0.8, delay_ = -1, max_accel_ = 2, max_decel_ = 5;
  double max_curvature_ = 0.3, curvature_rate_ = 0, max_jerk_ = 2.5, last_a_ = 0;
  rt::Time last_{0};
};

}  // namespace onestack::plugins
