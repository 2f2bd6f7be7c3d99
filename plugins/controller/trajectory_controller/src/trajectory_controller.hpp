#pragma once
// Trajectory-tracking controller (paper Sec. II-G2; the laws in
// shared/reference/algorithms/controller.md):
// - the vehicle's reference point is predicted over the actuator delay (bicycle model, the
//   commands still in flight, first-order steering lag) and projected onto the trajectory by
//   interpolation on a segment, searched monotonically near the last projection;
// - curvature feed-forward from the trajectory a steering-lag ahead, plus feedback on the
//   lateral and heading error in curvature space (error dynamics of natural frequency
//   `bandwidth` in time, damping `damping`), mapped to road-wheel angles through the vehicle's
//   inverse kinematics (per axle for dual-axle steering), clamped and rate-limited;
// - speed and acceleration from the trajectory at the predicted point, lowered ahead of
//   sections that need more steering rate than the vehicle has (reached within a comfort
//   deceleration), with feedback on the speed error and a jerk limit.
#include <algorithm>
#include <array>
#include <cmath>
#include <optional>

#include "onestack/stages/controller_stage.hpp"
#include "onestack/vehicles/vehicle.hpp"

namespace onestack::plugins {
namespace rt = onestack::runtime;

class TrajectoryController final : public stages::ControllerStage {
 public:
  static rt::ParamSchema schema() {
    rt::ParamSchema s;
    s.add_string("vehicle", "", "vehicle file (wheelbase, steering kind and limits, delay, steering lag)")
        .add_double("delay", -1, "s", "actuator delay the pose is predicted over (-1: the vehicle file's)", -1, 2)
        .add_double("steer_lag", -1, "s", "steering time constant (-1: the vehicle file's)", -1, 2)
        .add_double("bandwidth", 0.9, "rad/s", "natural frequency of the lateral error dynamics in time", 0.05, 10)
        .add_double("damping", 1.0, "", "damping ratio of the lateral error dynamics", 0.1, 3)
        .add_double("max_spatial_gain", 0.25, "1/m", "cap on the spatial natural frequency (bandwidth / speed) at low speed", 0.01, 10)
        .add_double("max_approach_angle", 0.2, "rad", "largest angle the feedback turns towards the path at a large lateral error", 0.05, 1.5)
        .add_double("min_speed", 1.0, "m/s", "speed below which the gains stop growing", 0.1, 10)
        .add_double("search_window", 20, "m", "projection search ahead of the last projection (same trajectory generation)", 1, 200)
        .add_double("speed_gain", 0.8, "1/s", "acceleration per m/s of speed error", 0, 10)
        .add_double("max_accel", 2.0, "m/s^2", "acceleration command limit", 0.1, 10)
        .add_double("max_decel", 5.0, "m/s^2", "deceleration command limit", 0.1, 15)
        .add_double("max_jerk", 2.5, "m/s^3", "rate limit of the acceleration command (not applied to braking harder than 4 m/s^2)", 0.1, 50)
        .add_bool("steer_rate_speed_limit", true, "lower the speed where the trajectory needs more steering rate than the vehicle has")
        .add_double("steer_rate_share", 0.75, "", "share of the vehicle's steering rate the speed limit may plan with (the rest is for feedback)", 0.05, 1)
        .add_double("steer_rate_preview", 2.0, "s", "the speed limit looks this far ahead of the delay", 0, 20)
        .add_double("curvature_rate_baseline", 2.0, "m", "the speed limit takes dkappa/ds over this distance (a planner's point-to-point noise is no section to slow for)", 0.1, 50)
        .add_double("comfort_decel", 1.5, "m/s^2", "deceleration the speed limit is reached with", 0.1, 10);
    return s;
  }

  void start() override {
    last_ = rt::Time{0};
    last_a_ = 0;
    last_front_ = last_rear_ = last_kappa_ = 0;
    history_n_ = 0;
    generation_ = 0;
    index_ = 0;
    has_projection_ = false;
  }
  void configure(rt::Context& ctx) override {
    apply(ctx.params(), [&](const std::string& f) { return ctx.resolve_path(f); });
  }

  // Configuration from validated parameters (`resolve` turns a parameter path into a file).
  template <class Resolve>
  void apply(const rt::Params& p, Resolve resolve) {
    delay_ = p.get_double("delay");
    lag_ = p.get_double("steer_lag");
    bandwidth_ = p.get_double("bandwidth");
    damping_ = p.get_double("damping");
    max_spatial_ = p.get_double("max_spatial_gain");
    max_approach_ = p.get_double("max_approach_angle");
    baseline_ = p.get_double("curvature_rate_baseline");
    min_speed_ = p.get_double("min_speed");
    window_ = p.get_double("search_window");
    speed_gain_ = p.get_double("speed_gain");
    max_accel_ = p.get_double("max_accel");
    max_decel_ = p.get_double("max_decel");
    max_jerk_ = p.get_double("max_jerk");
    rate_limit_ = p.get_bool("steer_rate_speed_limit");
    rate_share_ = p.get_double("steer_rate_share");
    preview_ = p.get_double("steer_rate_preview");
    comfort_decel_ = p.get_double("comfort_decel");
    if (const std::string v = p.get_string("vehicle"); !v.empty()) vehicle_ = vehicles::VehicleDescription::load(resolve(v));
    else vehicle_ = default_vehicle();
    if (delay_ < 0) delay_ = vehicle_.actuator_delay;
    if (lag_ < 0) lag_ = vehicle_.steer_time_constant;
    max_decel_ = std::min(max_decel_, vehicle_.max_deceleration);
    comfort_decel_ = std::min(comfort_decel_, max_decel_);
    dual_ = vehicle_.steering == vehicles::SteeringKind::kDualAxle;
    // the lever between road-wheel angle and curvature: delta = atan(lever * kappa)
    lever_ = dual_ ? vehicle_.wheelbase / 2 : vehicle_.wheelbase;
  }

  // What one cycle found, for tests and diagnostics.
  struct Debug {
    double lateral_error = 0, heading_error = 0;  // of the predicted pose; left of the path and left of its heading positive
    double curvature_ff = 0, curvature_cmd = 0;
    double speed_ref = 0, speed_limit = INFINITY;  // the trajectory's, and the steering-rate limit's (inf: none)
    bool rate_limited = false;   // the steering command was cut to the vehicle's rate
    bool refused = false;        // the inputs were not usable: a braking command went out
    std::size_t segment = 0;
  };
  const Debug& debug() const { return debug_; }

  std::optional<msgs::ControlCommand> control(const stages::ControllerInputs& in) override {
    const auto& t = *in.trajectory;
    // Inputs the laws cannot use (too short a trajectory, non-finite values): brake at the
    // comfort deceleration with the wheels held, and keep no state from them.
    if (!usable(in)) return refuse();
    const double v = std::max(0.0, in.vehicle ? in.vehicle->speed : in.pose->linear_velocity.x);
    double kappa_now = last_kappa_;
    if (in.vehicle) kappa_now = vehicle_.curvature_for_steering(in.vehicle->front_steering, dual_ ? in.vehicle->rear_steering : 0.0);
    const double accel = in.vehicle ? in.vehicle->acceleration : 0.0;
    // the cycle's time step for the rate and jerk limits: a nominal cycle when there is no
    // previous command, time went backwards or stood still, and at most 0.1 s after a stall
    const bool has_last = has_projection_;  // a cycle ran since start()
    const double dt_raw = has_last ? rt::to_seconds(in.now - last_) : 0.0;
    const double dt = dt_raw > 0 ? std::min(dt_raw, 0.1) : 0.02;
    if (!has_last && in.vehicle) last_front_ = in.vehicle->front_steering, last_rear_ = in.vehicle->rear_steering, last_a_ = accel;
    // 1. The pose when this command takes effect.
    const Prediction ahead_of_delay =
        predict({in.pose->pose.position.x, in.pose->pose.position.y, in.pose->pose.orientation.yaw()}, v, accel, kappa_now, in.now);
    const Pose2& p = ahead_of_delay.pose;
    // 2. Projection and errors.
    const Projection pr = project(t, p);
    const double s_end = static_cast<double>(t.num_valid - 1) * t.spacing;
    const double psi_ref = pr.heading;
    const double ey = -(p.x - pr.x) * std::sin(psi_ref) + (p.y - pr.y) * std::cos(psi_ref);
    const double epsi = std::remainder(p.yaw - psi_ref, 2 * M_PI);
    // 3. Feed-forward a steering lag ahead (the wheels get there about that much later), and
    //    feedback with gains scheduled on the speed: for small errors
    //    kappa = kappa_ff - w^2 e_y - 2 zeta w e_psi, so e'' + 2 zeta w e' + w^2 e = 0 along the
    //    path, w = bandwidth / v (capped at low speed). Written as a heading to approach the
    //    path with, atan(w e_y / (2 zeta)), capped at max_approach_angle, so a large offset (a
    //    replanned path beside the vehicle) is approached at a bounded angle.
    const double kappa_ff = sample(t, std::min(s_end, pr.s + v * lag_)).curvature;
    const double w = std::min(max_spatial_, bandwidth_ / std::max(v, min_speed_));
    const double approach = std::clamp(std::atan(w * ey / (2 * damping_)), -max_approach_, max_approach_);
    double kappa = kappa_ff - 2 * damping_ * w * std::sin(epsi + approach);
    const double kmax = vehicle_.max_curvature();
    kappa = std::clamp(kappa, -kmax, kmax);
    // 4. Road-wheel angles (inverse kinematics), clamped, rate-limited per axle.
    auto [front, rear] = vehicle_.steering_for_curvature(kappa);
    bool cut = false;
    const auto limit = [&](double target, double last) {
      target = std::clamp(target, -vehicle_.max_steer, vehicle_.max_steer);
      if (vehicle_.max_steer_rate > 0) {
        const double limited = std::clamp(target, last - vehicle_.max_steer_rate * dt, last + vehicle_.max_steer_rate * dt);
        cut = cut || limited != target;
        target = limited;
      }
      return target;
    };
    front = limit(front, last_front_);
    rear = dual_ ? limit(rear, last_rear_) : 0.0;
    const double kappa_out = vehicle_.curvature_for_steering(front, rear);
    // 5. Speed: the trajectory's at the predicted point (at least a metre ahead, so a plan
    //    from standstill gets the vehicle moving), lowered for the steering rate.
    const CurveSample ahead = sample(t, std::min(s_end, std::max(pr.s, pr.s - ahead_of_delay.travelled + 1.0)));
    const RateLimit bound = rate_limit_ ? steer_rate_speed(t, pr.s, v) : RateLimit{};
    const double v_target = std::min(ahead.velocity, bound.speed);
    double a = ahead.acceleration + speed_gain_ * (v_target - v);
    if (bound.speed < ahead.velocity) {
      // where the bound binds, follow it: while above it and it still falls towards a section
      // ahead, at the comfort deceleration it was drawn with; else back to it by the feedback
      const double follow = v > bound.speed && bound.braking ? -comfort_decel_ : 0.0;
      a = std::min(a, std::max(-comfort_decel_, follow + speed_gain_ * (v_target - v)));
    }
    if (v_target < 0.05 && v < 0.3) a = -1.0;  // hold at standstill (gently: no jerk when the wheels stop)
    a = std::clamp(a, -max_decel_, max_accel_);
    if (a > -4.0) a = std::clamp(a, last_a_ - max_jerk_ * dt, last_a_ + max_jerk_ * dt);

    remember(in.now, kappa_out);
    last_ = in.now;
    last_a_ = a;
    last_front_ = front;
    last_rear_ = rear;
    last_kappa_ = kappa_out;
    debug_ = {ey, epsi, kappa_ff, kappa_out, ahead.velocity, bound.speed, cut, false, pr.segment};

    msgs::ControlCommand c;
    c.mode = msgs::ControlCommand::Mode::kAxleSteering;
    c.front_steering = front;
    c.rear_steering = rear;
    c.curvature = kappa_out;
    c.velocity = v_target;
    c.acceleration = a;
    return c;
  }

 private:
  struct RateLimit {
    double speed = INFINITY;  // the bound here (inf: none ahead)
    bool braking = false;     // it comes from a section still ahead (its braking branch)
  };

  static bool finite(double x) { return std::isfinite(x); }
  bool usable(const stages::ControllerInputs& in) const {
    const auto& t = *in.trajectory;
    if (t.num_valid < 2 || t.num_valid > msgs::Curvepoints::kCapacity || !(t.spacing > 0.01) || !finite(t.spacing)) return false;
    const auto& q = in.pose->pose;
    if (!finite(q.position.x) || !finite(q.position.y) || !finite(q.orientation.yaw())) return false;
    if (in.vehicle && !(finite(in.vehicle->speed) && finite(in.vehicle->acceleration) && finite(in.vehicle->front_steering) &&
                        finite(in.vehicle->rear_steering) && std::abs(in.vehicle->speed) < 200))
      return false;
    if (!in.vehicle && !(finite(in.pose->linear_velocity.x) && std::abs(in.pose->linear_velocity.x) < 200)) return false;
    for (std::uint32_t i = 0; i < t.num_valid; ++i) {
      const auto& c = t.points[i];
      if (!finite(c.x) || !finite(c.y) || !finite(c.heading) || !finite(c.curvature) || !finite(c.velocity) || !finite(c.acceleration))
        return false;
    }
    return true;
  }
  msgs::ControlCommand refuse() {
    msgs::ControlCommand c;
    c.mode = msgs::ControlCommand::Mode::kAxleSteering;
    c.front_steering = last_front_;
    c.rear_steering = last_rear_;
    c.curvature = last_kappa_;
    c.velocity = 0;
    c.acceleration = -comfort_decel_;
    debug_ = {};
    debug_.refused = true;
    return c;
  }

  struct Pose2 {
    double x, y, yaw;
  };
  struct CurveSample {
    double x, y, heading, curvature, velocity, acceleration;
  };
  struct Projection {
    double x, y, heading, s;  // s: arc length of the predicted pose's projection
    std::size_t segment;
  };

  static vehicles::VehicleDescription default_vehicle() {
    vehicles::VehicleDescription d;
    d.wheelbase = 2.8, d.max_steer = 0.55, d.max_steer_rate = 0.7, d.steer_time_constant = 0.1;
    d.max_deceleration = 6, d.actuator_delay = 0.1;
    return d;
  }

  // The trajectory interpolated at arc length s (clamped to it).
  static CurveSample sample(const msgs::Curvepoints& t, double s) {
    const double f = std::clamp(s / t.spacing, 0.0, static_cast<double>(t.num_valid - 1));
    const std::size_t i = std::min<std::size_t>(static_cast<std::size_t>(f), t.num_valid - 2);
    const double l = f - static_cast<double>(i);
    const auto &a = t.points[i], &b = t.points[i + 1];
    const auto lerp = [&](double u, double w) { return u + l * (w - u); };
    return {lerp(a.x, b.x), lerp(a.y, b.y), a.heading + l * std::remainder(b.heading - a.heading, 2 * M_PI),
            lerp(a.curvature, b.curvature), lerp(a.velocity, b.velocity), lerp(a.acceleration, b.acceleration)};
  }

  // Nearest point on the polyline, searched from the last projection onwards within the
  // window while the trajectory is the same generation (monotone: no jump back at loops),
  // over all segments after a new plan.
  Projection project(const msgs::Curvepoints& t, const Pose2& p) {
    const std::size_t segments = t.num_valid - 1;
    // a new plan: from a little before its car index (its history prefix is behind the vehicle)
    std::size_t first = t.car_index > 4 ? std::min<std::size_t>(t.car_index - 4, segments - 1) : 0, last = segments - 1;
    if (has_projection_ && t.generation == generation_ && index_ < segments) {
      first = index_ >= 2 ? index_ - 2 : 0;  // a little back: the predicted pose may fall behind when braking
      last = std::min(segments - 1, index_ + static_cast<std::size_t>(std::ceil(window_ / t.spacing)));
    }
    double best = INFINITY, best_l = 0;
    std::size_t bi = first;
    for (std::size_t i = first; i <= last; ++i) {
      const auto &a = t.points[i], &b = t.points[i + 1];
      const double dx = b.x - a.x, dy = b.y - a.y, len2 = dx * dx + dy * dy;
      const double l = len2 > 0 ? std::clamp(((p.x - a.x) * dx + (p.y - a.y) * dy) / len2, 0.0, 1.0) : 0.0;
      const double ex = a.x + l * dx - p.x, ey = a.y + l * dy - p.y, d2 = ex * ex + ey * ey;
      if (d2 < best) best = d2, bi = i, best_l = l;
    }
    generation_ = t.generation;
    index_ = bi;
    has_projection_ = true;
    const double s = (static_cast<double>(bi) + best_l) * t.spacing;
    const CurveSample c = sample(t, s);
    return {c.x, c.y, c.heading, s, bi};
  }

  // Bicycle model over the delay: the commands issued in the last `delay` seconds still
  // act, each through the first-order steering lag and the rate limit; speed follows the
  // current acceleration.
  struct Prediction {
    Pose2 pose;
    double travelled;  // m driven over the delay
  };
  Prediction predict(Pose2 p, double v, double accel, double kappa, rt::Time now) const {
    if (!(delay_ > 0)) return {p, 0.0};
    const int steps = std::max(1, static_cast<int>(std::ceil(delay_ / 0.01)));
    const double h = delay_ / steps;
    double travelled = 0;
    for (int k = 0; k < steps; ++k) {
      const double tk = k * h;
      const double target = command_at(now + rt::from_seconds(tk - delay_), kappa);
      double dk = lag_ > 0 ? (target - kappa) * std::min(1.0, h / lag_) : (target - kappa);
      // the steering's rate limit, in curvature: dkappa/ddelta = (1 + (lever kappa)^2) / lever
      if (vehicle_.max_steer_rate > 0) {
        const double rate = vehicle_.max_steer_rate * (1 + lever_ * lever_ * kappa * kappa) / lever_;
        dk = std::clamp(dk, -rate * h, rate * h);
      }
      kappa += dk;
      const double vk = std::max(0.0, v + accel * tk);
      p.yaw += vk * kappa * h;
      p.x += vk * std::cos(p.yaw) * h;
      p.y += vk * std::sin(p.yaw) * h;
      travelled += vk * h;
    }
    return {p, travelled};
  }

  // Curvature commanded at time `at` (the latest command issued at or before it).
  double command_at(rt::Time at, double fallback) const {
    double k = fallback;
    bool found = false;
    for (std::size_t n = 0; n < history_n_; ++n) {
      const auto& [stamp, kappa] = history_[(history_head_ + kHistory - 1 - n) % kHistory];
      if (stamp <= at) {
        k = kappa, found = true;
        break;
      }
    }
    // older than every remembered command: the oldest one was active then, if any
    if (!found && history_n_ > 0) k = history_[(history_head_ + kHistory - history_n_) % kHistory].second;
    return k;
  }
  void remember(rt::Time now, double kappa) {
    history_[history_head_] = {now, kappa};
    history_head_ = (history_head_ + 1) % kHistory;
    history_n_ = std::min(history_n_ + 1, kHistory);
  }

  // Highest speed at which the steering can follow the curvature changes ahead: over the
  // points from s to s + v (delay + preview) + the braking distance, each needs
  // v_i <= share * rate_max * (1 + (lever kappa)^2) / (lever |dkappa/ds|) and is reached from
  // here within the comfort deceleration: v <= sqrt(v_i^2 + 2 a (s_i - s - onset)), the onset
  // being the distance covered while the delay passes and the deceleration builds up.
  RateLimit steer_rate_speed(const msgs::Curvepoints& t, double s, double v) const {
    RateLimit out;
    if (!(vehicle_.max_steer_rate > 0)) return out;
    // s is where this command takes effect (after the delay); from there the deceleration
    // still has to build up at the jerk limit
    const double jerk = std::min(max_jerk_, vehicle_.max_jerk > 0 ? vehicle_.max_jerk : max_jerk_);
    const double onset = v * comfort_decel_ / jerk;
    const double reach = v * preview_ + onset + v * v / (2 * comfort_decel_) + 2 * t.spacing;
    const std::size_t first = static_cast<std::size_t>(std::max(0.0, s / t.spacing));
    const std::size_t last = std::min<std::size_t>(t.num_valid - 1, first + static_cast<std::size_t>(std::ceil(reach / t.spacing)));
    const std::size_t span = std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(baseline_ / t.spacing)));
    for (std::size_t i = first; i < last; ++i) {
      const std::size_t j = std::min<std::size_t>(t.num_valid - 1, i + span);
      if (j == i) break;
      const double k0 = t.points[i].curvature, k1 = t.points[j].curvature;
      const double dk = std::abs(k1 - k0) / (static_cast<double>(j - i) * t.spacing);
      if (dk < 1e-9) continue;
      // dδ/dκ = lever / (1 + (lever κ)^2) is largest at the smallest |κ| between (0 across a sign change)
      const double kn = k0 * k1 <= 0 ? 0.0 : std::min(std::abs(k0), std::abs(k1));
      const double vi = rate_share_ * vehicle_.max_steer_rate * (1 + lever_ * lever_ * kn * kn) / (lever_ * dk);
      const double ds = std::max(0.0, static_cast<double>(i) * t.spacing - s - onset);
      const double here = std::sqrt(vi * vi + 2 * comfort_decel_ * ds);
      if (here < out.speed) out = {here, ds > 0};
    }
    return out;
  }

  static constexpr std::size_t kHistory = 128;  // 2.5 s of commands at 50 Hz
  vehicles::VehicleDescription vehicle_;
  double delay_ = 0.1, lag_ = 0.1, bandwidth_ = 0.9, damping_ = 1, max_spatial_ = 0.25, max_approach_ = 0.2, baseline_ = 2,
         min_speed_ = 1, window_ = 20;
  double speed_gain_ = 0.8, max_accel_ = 2, max_decel_ = 5, max_jerk_ = 2.5;
  bool rate_limit_ = true, dual_ = false;
  double rate_share_ = 0.75, preview_ = 2, comfort_decel_ = 1.5, lever_ = 2.8;
  rt::Time last_{0};
  double last_a_ = 0, last_front_ = 0, last_rear_ = 0, last_kappa_ = 0;
  std::array<std::pair<rt::Time, double>, kHistory> history_{};
  std::size_t history_head_ = 0, history_n_ = 0;
  std::uint64_t generation_ = 0;
  std::size_t index_ = 0;
  bool has_projection_ = false;
  Debug debug_;
};

}  // namespace onestack::plugins
