#pragma once
// Collision guard (paper Sec. II-G1): checks the trajectory against the predicted objects
// over a time horizon, at the times the trajectory reaches each point: with `geometry:
// footprint` the vehicle's own body box (from its file) against each object's oriented box,
// apart by at least `margin` (separating axes); with `circles` (the default) three circles
// along the ego against each object's bounding circle. A missing or stale object list (or costmap,
// when it is used) is a violation, not a pass. Triggered (initially, and on a violation) it
// replaces the velocities by a braking profile; when the violation is gone it applies an
// acceleration profile from the vehicle's current speed up to the planned speeds, then
// passes the plan through. Both profiles stay within the vehicle's limits.
#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <string_view>

#include "onestack/stages/guard_stage.hpp"
#include "onestack/vehicles/vehicle.hpp"

namespace onestack::plugins {
namespace rt = onestack::runtime;

// Two convex quadrilaterals (corners in order) overlap: no separating axis among their edges.
inline bool quads_overlap(const std::array<msgs::Point2, 4>& a, const std::array<msgs::Point2, 4>& b) {
  for (const auto* q : {&a, &b})
    for (int i = 0; i < 4; ++i) {
      const msgs::Point2 p = (*q)[i], n = (*q)[(i + 1) % 4];
      const double ax = -(n.y - p.y), ay = n.x - p.x;  // the edge's normal
      double amin = 1e300, amax = -1e300, bmin = 1e300, bmax = -1e300;
      for (const auto& c : a) {
        const double d = c.x * ax + c.y * ay;
        amin = std::min(amin, d), amax = std::max(amax, d);
      }
      for (const auto& c : b) {
        const double d = c.x * ax + c.y * ay;
        bmin = std::min(bmin, d), bmax = std::max(bmax, d);
      }
      if (amax < bmin || bmax < amin) return false;
    }
  return true;
}

// An object's box at a pose, grown by `margin` on every side (front-left, front-right,
// rear-right, rear-left).
inline std::array<msgs::Point2, 4> object_box(double x, double y, double heading, double length, double width, double margin) {
  const double hl = std::max(0.0, length) / 2 + margin, hw = std::max(0.0, width) / 2 + margin;
  const double c = std::cos(heading), s = std::sin(heading);
  auto at = [&](double a, double b) { return msgs::Point2{x + c * a - s * b, y + s * a + c * b}; };
  return {at(hl, hw), at(hl, -hw), at(-hl, -hw), at(-hl, hw)};
}

class CollisionGuard final : public stages::GuardStage {
 public:
  struct Options {
    vehicles::VehicleDescription vehicle;
    double horizon = 3.0, ego_radius = 1.1, ego_length = 4.6, margin = 0.3, brake_decel = 4.0, recover_accel = 1.0,
           max_input_age = 0.5;
    bool use_costmap = true;
    bool footprint = false;  // the vehicle's body box against oriented object boxes; else the circles
  };

  static rt::ParamSchema schema() {
    rt::ParamSchema s;
    s.add_string("vehicle", "", "vehicle file: its limits bound the braking and acceleration profiles (required)")
        .add_double("horizon", 3.0, "s", "look this far ahead along the trajectory", 0.5, 20)
        .add_string("geometry", "circles", "what is checked: three circles along the ego against each object's bounding circle, "
                    "or the vehicle's footprint box against each object's oriented box (separating axes)", {"circles", "footprint"})
        .add_double("ego_radius", 1.1, "m", "geometry circles: radius of each of the ego's three covering circles", 0.2, 5)
        .add_double("ego_length", 4.6, "m", "geometry circles: length covered by the circles", 0.5, 30)
        .add_double("margin", 0.3, "m", "extra clearance (footprint: between the body box and an object's box)", 0, 5)
        .add_double("brake_decel", 4.0, "m/s^2", "braking profile deceleration (at most the vehicle's max_deceleration)", 0.5, 10)
        .add_double("recover_accel", 1.0, "m/s^2",
                    "acceleration profile after a release (at most the vehicle's max_acceleration)", 0.1, 10)
        .add_double("max_input_age", 0.5, "s", "an object list or costmap older than this (by its stamp) is a violation", 0.05, 10)
        .add_bool("use_costmap", true,
                  "also brake for the costmap: a cell within the inscribed radius of an obstacle (253, 254) under the "
                  "body's centre line; a missing or stale costmap is then a violation (unless no component writes one)");
    return s;
  }

  CollisionGuard() = default;
  explicit CollisionGuard(Options o) { set(std::move(o)); }

  void configure(rt::Context& ctx) override {
    ctx_ = &ctx;
    const auto& p = ctx.params();
    const std::string v = p.get_string("vehicle");
    if (v.empty()) throw std::invalid_argument("vehicle: the vehicle file is needed (its limits bound the profiles)");
    Options o;
    o.vehicle = vehicles::VehicleDescription::load(ctx.resolve_path(v));
    o.horizon = p.get_double("horizon");
    o.margin = p.get_double("margin");
    o.footprint = p.get_string("geometry") == "footprint";
    o.ego_radius = p.get_double("ego_radius");
    o.ego_length = p.get_double("ego_length");
    o.brake_decel = p.get_double("brake_decel");
    o.recover_accel = p.get_double("recover_accel");
    o.max_input_age = p.get_double("max_input_age");
    o.use_costmap = p.get_bool("use_costmap");
    set(std::move(o));
    if (brake_ < o_.brake_decel) ctx.log().info("brake_decel {} m/s^2 above the vehicle's max_deceleration: {} m/s^2 used", o_.brake_decel, brake_);
  }
  void start() override { state_ = State::kTriggered; }

  // The last violation's reason ("" when none).
  std::string_view violation() const override { return why_; }

  bool guard(const stages::GuardInputs& in, msgs::Curvepoints& out) override {
    why_ = inputs_missing(in);
    if (!*why_ && collides(*in.trajectory, *in.objects)) why_ = kObjectAhead;
    if (!*why_ && o_.use_costmap && in.costmap && blocked(*in.trajectory, *in.costmap)) why_ = kObstacleAhead;
    const bool violation = *why_ != '\0';
    if (ctx_ && why_ != logged_) {  // each change of reason once (static texts: compared by address)
      // Inputs gone missing or stale are a fault of the stack (warn); an object ahead is not.
      const bool input_fault = violation && why_ != kObjectAhead && why_ != kObstacleAhead;
      ctx_->log().log(input_fault ? spdlog::level::warn : spdlog::level::info, "{}{}", violation ? "triggered: " : "released",
                      why_);
      logged_ = why_;
    }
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
  static constexpr const char* kObjectAhead = "an object within the margin along the trajectory";
  static constexpr const char* kObstacleAhead = "an obstacle in the costmap on the path";

  void set(Options o) {
    o_ = std::move(o);
    // The profiles stay within what the vehicle can do.
    brake_ = o_.vehicle.max_deceleration > 0 ? std::min(o_.brake_decel, o_.vehicle.max_deceleration) : o_.brake_decel;
    recover_ = o_.vehicle.max_acceleration > 0 ? std::min(o_.recover_accel, o_.vehicle.max_acceleration) : o_.recover_accel;
  }

  // Missing, stale or unusable inputs: what is wrong, or "".
  const char* inputs_missing(const stages::GuardInputs& in) const {
    const auto age = [&](rt::Time stamp) { return rt::to_seconds(in.now - stamp); };
    if (!in.objects) return "no object list yet";
    if (age(in.objects->stamp) > o_.max_input_age) return "the object list is stale";
    if (o_.use_costmap && (in.costmap || in.costmap_written)) {  // a pipeline without a costmap source checks objects only
      if (!in.costmap) return "no costmap yet";
      if (age(in.costmap->stamp) > o_.max_input_age) return "the costmap is stale";
      if (!in.costmap->valid()) return "the costmap is unusable";
    }
    return "";
  }

  bool collides(const msgs::Curvepoints& t, const msgs::ObjectList& objects) const {
    double time = 0;
    for (std::uint32_t i = t.car_index; i + 1 < t.num_valid && time <= o_.horizon; ++i) {
      const auto& p = t.points[i];
      const double v = std::max(0.3, 0.5 * (p.velocity + t.points[i + 1].velocity));
      if (p.velocity < 0.05 && t.points[i + 1].velocity < 0.05) break;  // the plan stops here
      std::array<msgs::Point2, 4> body{};
      if (o_.footprint) body = o_.vehicle.footprint(p.x, p.y, p.heading);
      for (const auto& o : objects.objects) {
        const auto at = predicted(o, time);
        if (o_.footprint) {
          if (quads_overlap(body, object_box(at.x, at.y, at.heading, o.extent.x, o.extent.y, o_.margin))) return true;
          continue;
        }
        const double r = o_.ego_radius + std::hypot(o.extent.x, o.extent.y) / 2 * 0.8 + o_.margin;
        for (double off : {-o_.ego_length / 3, 0.0, o_.ego_length / 3}) {
          const double cx = p.x + (off + o_.ego_length / 2 - 1.0) * std::cos(p.heading);
          const double cy = p.y + (off + o_.ego_length / 2 - 1.0) * std::sin(p.heading);
          if (std::hypot(cx - at.x, cy - at.y) < r) return true;
        }
      }
      time += t.spacing / v;
    }
    return false;
  }

  // The costmap is inflated by the vehicle's inscribed radius: a cell of 253 or 254 on the
  // body's centre line means the body touches an obstacle there (255, unknown, does not).
  bool blocked(const msgs::Curvepoints& t, const msgs::OccupancyGrid& g) const {
    const auto cost = [&](double x, double y) -> int {
      const std::uint8_t* c = g.cell_at(x, y);
      return c ? *c : 0;
    };
    // The body's centre line, rear to front (from the vehicle file; with the circles, the
    // circles' length from 1 m behind the reference point).
    const double to_centre = o_.footprint ? o_.vehicle.reference_to_center() : o_.ego_length / 2 - 1.0,
                 half = o_.footprint ? o_.vehicle.length / 2 : o_.ego_length / 2;
    double time = 0;
    for (std::uint32_t i = t.car_index; i + 1 < t.num_valid && time <= o_.horizon; ++i) {
      const auto& p = t.points[i];
      const double v = std::max(0.3, 0.5 * (p.velocity + t.points[i + 1].velocity));
      if (p.velocity < 0.05 && t.points[i + 1].velocity < 0.05) break;  // the plan stops here
      const double c = std::cos(p.heading), s = std::sin(p.heading);
      for (double along = to_centre - half; along <= to_centre + half + 1e-9; along += g.resolution) {
        const int k = cost(p.x + along * c, p.y + along * s);
        if (k == msgs::OccupancyGrid::kInscribed || k == msgs::OccupancyGrid::kLethal) return true;
      }
      time += t.spacing / v;
    }
    return false;
  }

  struct At {
    double x, y, heading;
  };
  // Where an object is t s after its list's stamp: on its most probable prediction, else
  // at constant velocity.
  static At predicted(const msgs::Object& o, double t) {
    const msgs::PredictedTrajectory* best = nullptr;
    for (const auto& p : o.predictions)
      if (p.points.size() >= 2 && (!best || p.probability > best->probability)) best = &p;
    if (best) {
      const auto& pts = best->points;
      for (std::size_t k = 1; k < pts.size(); ++k)
        if (pts[k].t >= t) {
          const double f = std::clamp((t - pts[k - 1].t) / std::max(1e-6, pts[k].t - pts[k - 1].t), 0.0, 1.0);
          const double dh = std::remainder(pts[k].heading - pts[k - 1].heading, 2 * M_PI);
          return {pts[k - 1].x + f * (pts[k].x - pts[k - 1].x), pts[k - 1].y + f * (pts[k].y - pts[k - 1].y),
                  pts[k - 1].heading + f * dh};
        }
      return {pts.back().x, pts.back().y, pts.back().heading};
    }
    return {o.position.x + o.velocity * std::cos(o.heading) * t, o.position.y + o.velocity * std::sin(o.heading) * t, o.heading};
  }

  Options o_;
  double brake_ = 4, recover_ = 1;
  State state_ = State::kTriggered;
  const char* why_ = "";  // static texts: reporting allocates nothing
  const char* logged_ = "";
  rt::Context* ctx_ = nullptr;
};

}  // namespace onestack::plugins
