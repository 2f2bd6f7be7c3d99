#pragma once
// Three guards on the guards' common structure (stages::ConstraintGuard, paper Sec. II-G1):
// - InputGuard: missing, stale or broken inputs (pose, vehicle state) and an erroneous
//   trajectory (the vehicle off it, speeds beyond the vehicle's);
// - AreaGuard: the vehicle's footprint (from its file) leaving the driving area along the
//   trajectory;
// - LimitsGuard: curvature, curvature rate (the steering rate through the vehicle's
//   steering geometry, dual-axle included) and lateral acceleration beyond the vehicle's.
// Each checks from the vehicle's position on the trajectory over `horizon` seconds of it.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "onestack/stages/guard_stage.hpp"
#include "onestack/vehicles/vehicle.hpp"

namespace onestack::plugins::guards {
namespace rt = onestack::runtime;

// Visits the trajectory's points from index `from` (the vehicle's position) while the plan
// moves and the time since the vehicle (at the planned speeds) is within `horizon`:
// f(index, time) -> true to stop early.
template <class F>
void along_horizon(const msgs::Curvepoints& t, std::uint32_t from, double horizon, F&& f) {
  double time = 0;
  for (std::uint32_t i = from; i < t.num_valid && time <= horizon; ++i) {
    if (f(i, time)) return;
    if (i + 1 >= t.num_valid) break;
    const double va = t.points[i].velocity, vb = t.points[i + 1].velocity;
    if (va < 0.05 && vb < 0.05) break;  // the plan stops here
    time += t.spacing / std::max(0.3, 0.5 * (va + vb));
  }
}

inline vehicles::VehicleDescription load_vehicle(rt::Context& ctx) {
  const std::string v = ctx.params().get_string("vehicle");
  if (v.empty()) throw std::invalid_argument("vehicle: the vehicle file is needed (geometry and limits)");
  return vehicles::VehicleDescription::load(ctx.resolve_path(v));
}

// ---------------------------------------------------------------------------------------
class InputGuard final : public stages::ConstraintGuard {
 public:
  struct Options {
    vehicles::VehicleDescription vehicle;
    double max_input_age = 0.5, max_offset = 5.0;
  };
  static rt::ParamSchema schema() {
    rt::ParamSchema s;
    s.add_string("vehicle", "", "vehicle file: its top speed and limits (required)")
        .add_double("max_input_age", 0.5, "s", "a pose or vehicle state older than this (by its stamp) is a violation", 0.05, 10)
        .add_double("max_offset", 5.0, "m", "the vehicle's reference point farther than this from the trajectory is a violation (a gross error: another frame, another place)",
                    0.1, 20);
    add_common_params(s);
    return s;
  }
  InputGuard() = default;
  explicit InputGuard(Options o) : o_(std::move(o)) {}
  void configure(rt::Context& ctx) override {
    o_.vehicle = load_vehicle(ctx);
    o_.max_input_age = ctx.params().get_double("max_input_age");
    o_.max_offset = ctx.params().get_double("max_offset");
    configure_common(ctx, o_.vehicle.max_deceleration, o_.vehicle.max_acceleration, o_.vehicle.max_jerk);
  }

  Violation check(const stages::GuardInputs& in, const msgs::Curvepoints& t) override {
    const auto stale = [&](rt::Time stamp) { return rt::to_seconds(in.now - stamp) > o_.max_input_age; };
    if (!in.pose) return {"no pose yet", true};
    if (stale(in.pose->stamp)) return {"the pose is stale", true};
    const auto& p = in.pose->pose.position;
    if (!in.pose->valid || !std::isfinite(p.x) || !std::isfinite(p.y)) return {"the pose is invalid", true};
    if (!in.vehicle) return {"no vehicle state yet", true};
    if (stale(in.vehicle->stamp)) return {"the vehicle state is stale", true};
    if (!std::isfinite(in.vehicle->speed) || !std::isfinite(in.vehicle->acceleration))
      return {"the vehicle state is not finite", true};
    if (t.num_valid == 0) return {"the trajectory is empty", true};
    const auto at = stages::locate(t, p.x, p.y);
    const std::uint32_t j = std::min(at.index + 1, t.num_valid - 1);
    const double f = t.spacing > 0 ? std::clamp(at.along / t.spacing, 0.0, 1.0) : 0.0;
    const double nx = t.points[at.index].x + f * (t.points[j].x - t.points[at.index].x);
    const double ny = t.points[at.index].y + f * (t.points[j].y - t.points[at.index].y);
    if (std::hypot(p.x - nx, p.y - ny) > o_.max_offset) return {"the vehicle is off the trajectory", true};
    for (std::uint32_t i = at.index; i < t.num_valid; ++i)
      if (t.points[i].velocity > o_.vehicle.max_speed + 1e-6)
        return {"the trajectory asks for more than the vehicle's top speed", true};
    return {};
  }

 private:
  Options o_;
};

// ---------------------------------------------------------------------------------------
class AreaGuard final : public stages::ConstraintGuard {
 public:
  struct Options {
    vehicles::VehicleDescription vehicle;
    double horizon = 3.0, tolerance = 0.2, max_input_age = 1.0;
  };
  static rt::ParamSchema schema() {
    rt::ParamSchema s;
    s.add_string("vehicle", "", "vehicle file: its footprint and limits (required)")
        .add_double("horizon", 3.0, "s", "look this far ahead along the trajectory", 0.5, 20)
        .add_double("tolerance", 0.2, "m", "how far a corner of the footprint may lie outside the driving area (below the judge's 0.3 m)", 0, 2)
        .add_double("max_input_age", 1.0, "s", "a driving area older than this (by its stamp) is a violation", 0.05, 10);
    add_common_params(s);
    return s;
  }
  AreaGuard() = default;
  explicit AreaGuard(Options o) : o_(std::move(o)) {}
  void configure(rt::Context& ctx) override {
    o_.vehicle = load_vehicle(ctx);
    o_.horizon = ctx.params().get_double("horizon");
    o_.tolerance = ctx.params().get_double("tolerance");
    o_.max_input_age = ctx.params().get_double("max_input_age");
    configure_common(ctx, o_.vehicle.max_deceleration, o_.vehicle.max_acceleration, o_.vehicle.max_jerk);
    polygon_.reserve(2048);
  }

  Violation check(const stages::GuardInputs& in, const msgs::Curvepoints& t) override {
    if (!in.area) return {"no driving area yet", true};
    if (rt::to_seconds(in.now - in.area->stamp) > o_.max_input_age) return {"the driving area is stale", true};
    const auto& a = *in.area;
    if (a.left.size() < 2 || a.right.size() < 2) return {"the driving area is unusable", true};
    polygon_.assign(a.left.begin(), a.left.end());
    polygon_.insert(polygon_.end(), a.right.rbegin(), a.right.rend());
    for (const auto& q : polygon_)
      if (!std::isfinite(q.x) || !std::isfinite(q.y)) return {"the driving area is unusable", true};
    // The area's ends: a corner past the end line (or before the start line) is not judged.
    const msgs::Point2 s0{(a.left[0].x + a.right[0].x) / 2, (a.left[0].y + a.right[0].y) / 2};
    const msgs::Point2 s1{(a.left[1].x + a.right[1].x) / 2, (a.left[1].y + a.right[1].y) / 2};
    const std::size_t nl = a.left.size(), nr = a.right.size();
    const msgs::Point2 e1{(a.left[nl - 1].x + a.right[nr - 1].x) / 2, (a.left[nl - 1].y + a.right[nr - 1].y) / 2};
    const msgs::Point2 e0{(a.left[nl - 2].x + a.right[nr - 2].x) / 2, (a.left[nl - 2].y + a.right[nr - 2].y) / 2};
    const auto beyond_ends = [&](const msgs::Point2& c) {
      return (c.x - e1.x) * (e1.x - e0.x) + (c.y - e1.y) * (e1.y - e0.y) > 0 ||
             (c.x - s0.x) * (s1.x - s0.x) + (c.y - s0.y) * (s1.y - s0.y) < 0;
    };
    bool out = false;
    along_horizon(t, stages::vehicle_position(in, t).index, o_.horizon, [&](std::uint32_t i, double) {
      const auto& p = t.points[i];
      for (const auto& c : o_.vehicle.footprint(p.x, p.y, p.heading)) {
        if (beyond_ends(c) || inside(c)) continue;
        if (distance_to_boundary(c) > o_.tolerance) return out = true;
      }
      return false;
    });
    if (out) return {"the footprint leaves the driving area along the trajectory"};
    return {};
  }

 private:
  bool inside(const msgs::Point2& p) const {  // even-odd rule
    bool in = false;
    for (std::size_t i = 0, j = polygon_.size() - 1; i < polygon_.size(); j = i++) {
      const auto &a = polygon_[i], &b = polygon_[j];
      if ((a.y > p.y) != (b.y > p.y) && p.x < (b.x - a.x) * (p.y - a.y) / (b.y - a.y) + a.x) in = !in;
    }
    return in;
  }
  double distance_to_boundary(const msgs::Point2& p) const {
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0, j = polygon_.size() - 1; i < polygon_.size(); j = i++) {
      const auto &a = polygon_[j], &b = polygon_[i];
      const double dx = b.x - a.x, dy = b.y - a.y, l2 = dx * dx + dy * dy;
      const double f = l2 > 0 ? std::clamp(((p.x - a.x) * dx + (p.y - a.y) * dy) / l2, 0.0, 1.0) : 0.0;
      best = std::min(best, std::hypot(a.x + f * dx - p.x, a.y + f * dy - p.y));
    }
    return best;
  }

  Options o_;
  std::vector<msgs::Point2> polygon_;  // reserved for 2048 points; a larger area grows it once
};

// ---------------------------------------------------------------------------------------
class LimitsGuard final : public stages::ConstraintGuard {
 public:
  struct Options {
    vehicles::VehicleDescription vehicle;
    double horizon = 3.0, max_lateral_acceleration = 4.0, tolerance = 0.1, rate_window = 2.0;
  };
  static rt::ParamSchema schema() {
    rt::ParamSchema s;
    s.add_string("vehicle", "", "vehicle file: its steering geometry and limits (required)")
        .add_double("horizon", 3.0, "s", "look this far ahead along the trajectory", 0.5, 20)
        .add_double("max_lateral_acceleration", 4.0, "m/s^2", "planned v^2 * curvature above this is a violation", 0.5, 15)
        .add_double("tolerance", 0.1, "", "relative excess over the curvature and curvature-rate limits tolerated", 0, 2)
        .add_double("rate_window", 2.0, "m", "the curvature rate is measured over this length of trajectory", 0.5, 20);
    add_common_params(s);
    return s;
  }
  LimitsGuard() = default;
  explicit LimitsGuard(Options o) : o_(std::move(o)) {}
  void configure(rt::Context& ctx) override {
    o_.vehicle = load_vehicle(ctx);
    const auto& p = ctx.params();
    o_.horizon = p.get_double("horizon");
    o_.max_lateral_acceleration = p.get_double("max_lateral_acceleration");
    o_.tolerance = p.get_double("tolerance");
    o_.rate_window = p.get_double("rate_window");
    configure_common(ctx, o_.vehicle.max_deceleration, o_.vehicle.max_acceleration, o_.vehicle.max_jerk);
  }

  // The fastest change of path curvature the steering rate allows at curvature k (1/m/s):
  // the steering rate times dk/d(steering angle) of the vehicle's own geometry.
  double curvature_rate_limit(double k) const {
    const auto& v = o_.vehicle;
    const auto [front, rear] = v.steering_for_curvature(k);
    constexpr double h = 1e-4;
    const double rear_sign = front != 0 ? rear / front : (v.steering == vehicles::SteeringKind::kDualAxle ? -1.0 : 0.0);
    const double dk = (v.curvature_for_steering(front + h, rear + rear_sign * h) -
                       v.curvature_for_steering(front - h, rear - rear_sign * h)) / (2 * h);
    return v.max_steer_rate * std::abs(dk);
  }

  Violation check(const stages::GuardInputs& in, const msgs::Curvepoints& t) override {
    const double k_max = o_.vehicle.max_curvature() * (1 + o_.tolerance);
    const auto w = static_cast<std::uint32_t>(std::max(1.0, std::ceil(o_.rate_window / t.spacing)));
    // A section that turns faster than the steering follows, or is too fast for the lateral
    // acceleration, at the planned speed is a violation only once even the braking profile
    // arrives there too fast: until then braking (or the controllers' own slowing for the
    // steering rate) can still make it drivable.
    const stages::TrajectoryPosition at = stages::vehicle_position(in, t);
    braking_speeds(in, t, at, false, braking_);
    const char* why = nullptr;
    along_horizon(t, at.index, o_.horizon, [&](std::uint32_t i, double) {
      const auto& p = t.points[i];
      if (std::abs(p.curvature) > k_max) return (why = "the trajectory is curvier than the steering allows"), true;
      // Too fast for the curve, and too near for the braking profile to slow down for it.
      const double vb = std::min(p.velocity, braking_.points[i].velocity);
      if (vb * vb * std::abs(p.curvature) > o_.max_lateral_acceleration)
        return (why = "the trajectory's lateral acceleration exceeds the limit, too near to slow down"), true;
      if (i + w < t.num_valid) {
        const auto& q = t.points[i + w];
        // The speed the steering rate allows over the window, against the plan's and the
        // braking profile's speeds there.
        const double dkds = std::abs(q.curvature - p.curvature) / (w * t.spacing);
        const double limit = curvature_rate_limit(std::max(std::abs(p.curvature), std::abs(q.curvature)));
        const double v_ok = dkds > 1e-9 ? limit * (1 + o_.tolerance) / dkds : std::numeric_limits<double>::infinity();
        const double v_plan = 0.5 * (p.velocity + q.velocity);
        const double v_brake = braking_.points[i].velocity;  // entering the window
        if (v_plan > v_ok && v_brake > v_ok)
          return (why = "the trajectory's curvature changes faster than the steering can follow, too near to slow down"), true;
      }
      return false;
    });
    if (why) return {why};
    return {};
  }

 private:
  Options o_;
  msgs::Curvepoints braking_;  // the normal braking profile's speeds along the trajectory
};

}  // namespace onestack::plugins::guards
