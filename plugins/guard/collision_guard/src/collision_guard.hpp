#pragma once
// Collision guard (paper Sec. II-G1): checks the trajectory against the predicted objects
// over a time horizon. Triggered (initially, and on a violation) it replaces the velocities
// by a braking profile; when the violation is gone it applies an acceleration profile from
// the vehicle's current speed up to the planned speeds, then passes the plan through.
#include <algorithm>
#include <cmath>

#include "onestack/stages/guard_stage.hpp"

namespace onestack::plugins {
namespace rt = onestack::runtime;

class CollisionGuard final : public stages::GuardStage {
 public:
  static rt::ParamSchema schema() {
    rt::ParamSchema s;
    s.add_double("horizon", 3.0, "s", "look this far ahead along the trajectory", 0.5, 20)
        .add_double("ego_radius", 1.1, "m", "radius of each of the ego's three covering circles", 0.2, 5)
        .add_double("ego_length", 4.6, "m", "length covered by the circles", 0.5, 30)
        .add_double("margin", 0.3, "m", "extra clearance", 0, 5)
        .add_double("brake_decel", 4.0, "m/s^2", "braking profile deceleration", 0.5, 10)
        .add_double("recover_accel", 1.0, "m/s^2", "acceleration profile after a release", 0.1, 10)
        .add_bool("use_costmap", true, "also brake for the costmap: a cell within the inscribed radius of an obstacle (253, 254) under the body's centre line");
    return s;
  }
  void configure(rt::Context& ctx) override {
    const auto& p = ctx.params();
    horizon_ = p.get_double("horizon");
    radius_ = p.get_double("ego_radius");
    length_ = p.get_double("ego_length");
    margin_ = p.get_double("margin");
    brake_ = p.get_double("brake_decel");
    recover_ = p.get_double("recover_accel");
    use_costmap_ = p.get_bool("use_costmap");
  }
  void start() override { state_ = State::kTriggered; }

  bool guard(const stages::GuardInputs& in, msgs::Curvepoints& out) override {
    const bool violation = (in.objects && collides(*in.trajectory, *in.objects)) ||
                           (use_costmap_ && in.costmap && blocked(*in.trajectory, *in.costmap));
    const double v0 = in.vehicle ? std::max(0.0, in.vehicle->speed) : 0;
    if (violation) state_ = State::kTriggered;
    else if (state_ == State::kTriggered) state_ = State::kRecovering;
    if (state_ == State::kTriggered && violation) {
      stages::cap_velocity_profile(out, v0, -brake_);
      return true;
    }
    if (state_ == State::kTriggered || state_ == State::kRecovering) {
      const bool capped = stages::cap_velocity_profile(out, v0, recover_);
      if (!capped) state_ = State::kNominal;
    }
    return false;
  }

 private:
  enum class State { kTriggered, kRecovering, kNominal };

  bool collides(const msgs::Curvepoints& t, const msgs::ObjectList& objects) const {
    double time = 0;
    for (std::uint32_t i = t.car_index; i + 1 < t.num_valid && time <= horizon_; ++i) {
      const auto& p = t.points[i];
      const double v = std::max(0.3, 0.5 * (p.velocity + t.points[i + 1].velocity));
      if (p.velocity < 0.05 && t.points[i + 1].velocity < 0.05) break;  // the plan stops here
      for (const auto& o : objects.objects) {
        const auto pos = predicted(o, time);
        const double r = radius_ + std::hypot(o.extent.x, o.extent.y) / 2 * 0.8 + margin_;
        for (double off : {-length_ / 3, 0.0, length_ / 3}) {
          const double cx = p.x + (off + length_ / 2 - 1.0) * std::cos(p.heading);
          const double cy = p.y + (off + length_ / 2 - 1.0) * std::sin(p.heading);
          if (std::hypot(cx - pos.x, cy - pos.y) < r) return true;
        }
      }
      time += t.spacing / v;
    }
    return false;
  }

  // The costmap is inflated by the vehicle's inscribed radius: a cell of 253 or 254 on the
  // body's centre line means the body touches an obstacle there (255, unknown, does not).
  bool blocked(const msgs::Curvepoints& t, const msgs::OccupancyGrid& g) const {
    if (!g.valid()) return false;  // an unusable grid: the objects still guard (the planner reports the grid)
    const auto cost = [&](double x, double y) -> int {
      const std::uint8_t* c = g.cell_at(x, y);
      return c ? *c : 0;
    };
    double time = 0;
    for (std::uint32_t i = t.car_index; i + 1 < t.num_valid && time <= horizon_; ++i) {
      const auto& p = t.points[i];
      const double v = std::max(0.3, 0.5 * (p.velocity + t.points[i + 1].velocity));
      if (p.velocity < 0.05 && t.points[i + 1].velocity < 0.05) break;  // the plan stops here
      const double c = std::cos(p.heading), s = std::sin(p.heading);
      for (double along = -1.0; along <= length_ - 1.0 + 1e-9; along += g.resolution) {
        const int k = cost(p.x + along * c, p.y + along * s);
        if (k == msgs::OccupancyGrid::kInscribed || k == msgs::OccupancyGrid::kLethal) return true;
      }
      time += t.spacing / v;
    }
    return false;
  }

  static msgs::Point2 predicted(const msgs::Object& o, double t) {
    if (!o.predictions.empty() && o.predictions.front().points.size() >= 2) {
      const auto& pts = o.predictions.front().points;
      for (std::size_t k = 1; k < pts.size(); ++k)
        if (pts[k].t >= t) {
          const double f = (t - pts[k - 1].t) / std::max(1e-6, pts[k].t - pts[k - 1].t);
          return {pts[k - 1].x + f * (pts[k].x - pts[k - 1].x), pts[k - 1].y + f * (pts[k].y - pts[k - 1].y)};
        }
      return {pts.back().x, pts.back().y};
    }
    return {o.position.x + o.velocity * std::cos(o.heading) * t, o.position.y + o.velocity * std::sin(o.heading) * t};
  }

  double horizon_ = 3, radius_ = 1.1, length_ = 4.6, margin_ = 0.3, brake_ = 4, recover_ = 1;
  bool use_costmap_ = true;
  State state_ = State::kTriggered;
};

}  // namespace onestack::plugins
