#pragma once
// The PSO planner's control space and the vehicle-model step of its rollout
// (docs/pso_planner.md): a particle is lateral-offset and speed knots over the horizon; the
// rollout (scene.cpp, it needs the reference) integrates equitemporal poses from the start
// state with the vehicle's internal limits saturated.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace onestack::pso {

// Internal (vehicle) limits of consecutive poses.
struct Limits {
  double v_max = 16.7;        // m/s
  double a_max = 2.0;         // m/s^2, acceleration
  double d_max = 4.0;         // m/s^2, deceleration (positive)
  double jerk_max = 2.5;      // m/s^3
  double kappa_max = 0.2;     // 1/m
  double kappa_rate_max = 0.1;  // 1/(m s): the steering rate over the steering lever
  double a_lat_max = 3.0;     // m/s^2
  // The curvature allowed at speed v: the vehicle's and the lateral acceleration's bound.
  double kappa_limit(double v) const { return v > 0.1 ? std::min(kappa_max, a_lat_max / (v * v)) : kappa_max; }
};

struct StartState {
  double x = 0, y = 0, heading = 0;
  double v = 0, a = 0, kappa = 0;
};

struct PoseSample {
  double t = 0, x = 0, y = 0, heading = 0, kappa = 0, v = 0, a = 0, s = 0;  // s: arc length driven
  double ch = 1, sh = 0;  // cos and sin of the heading (kept by the rollout; the costs read them)
  static PoseSample at(double x, double y, double heading, double kappa, double v, double a) {
    return {0, x, y, heading, kappa, v, a, 0, std::cos(heading), std::sin(heading)};
  }
};

// The first pose of every rollout: the start state with speed and curvature within the
// limits (the curvature allowed at that speed). The acceleration is the measured one: a
// vehicle braking harder than the plan's limit (a guard's braking profile) returns to the
// limits at the jerk rate instead of letting go of the brake at once.
inline PoseSample start_pose(const StartState& s, const Limits& lim) {
  const double v = std::clamp(s.v, 0.0, lim.v_max), kl = lim.kappa_limit(v);
  return PoseSample::at(s.x, s.y, s.heading, std::clamp(s.kappa, -kl, kl), v, s.a);
}

// Horizon T split into N knots at t_k = k T / N (k = 1..N). A particle holds N lateral
// offsets from the reference (m, left positive) then N speeds (m/s). The rollout steers
// towards the offset line with a pure-pursuit law (look-ahead max(min_lookahead, v ·
// lookahead_time)) and follows the speeds with time constant tau_v.
struct ControlSpace {
  double horizon = 8.0;  // s
  std::size_t knots = 8;
  double dt = 0.1;       // s between poses
  double tau_v = 0.6;    // s, speed-knot tracking time constant
  double lookahead_time = 1.0;  // s
  double min_lookahead = 4.0;   // m
  std::size_t dims() const { return 2 * knots; }
  double knot_time(std::size_t k) const { return static_cast<double>(k + 1) * horizon / static_cast<double>(knots); }
  std::size_t steps() const { return static_cast<std::size_t>(std::lround(horizon / dt)); }
};

// Piecewise-linear value of knot series `k0..` at time t (t = 0 is the start value).
inline double knot_value(const double* knots, std::size_t n, double start, double t, double horizon) {
  const double seg = horizon / static_cast<double>(n);
  if (t <= 0) return start;
  const double f = t / seg;
  const auto i = static_cast<std::size_t>(f);
  if (i >= n) return knots[n - 1];
  const double a = i == 0 ? start : knots[i - 1], b = knots[i];
  return a + (f - static_cast<double>(i)) * (b - a);
}

// One step of the bicycle-free point model: exact arc for curvature kappa over distance ds.
inline void advance(PoseSample& p, double ds, double kappa) {
  const double h1 = p.heading + kappa * ds, c1 = std::cos(h1), s1 = std::sin(h1);
  if (std::abs(kappa) * ds < 1e-6) {  // the chord at the mean heading, to second order
    p.x += ds * 0.5 * (p.ch + c1), p.y += ds * 0.5 * (p.sh + s1);
  } else {
    p.x += (s1 - p.sh) / kappa;
    p.y -= (c1 - p.ch) / kappa;
  }
  p.heading = h1, p.ch = c1, p.sh = s1;
  p.s += ds;
}

// Deceleration kept while the speed target is zero, so that a stop ends in finite time.
inline constexpr double kStopDecel = 0.5;  // m/s^2

// Integrates one step under targets (kappa_target, v_target, v_slope); limits saturated.
inline void step_pose(PoseSample& p, const Limits& lim, double dt, double kappa_target, double v_target, double v_slope,
                      double tau_v) {
  // Speed: follow the target's slope plus a correction, within acceleration and jerk.
  double a = v_slope + (v_target - p.v) / tau_v;
  if (v_target <= 0) a = std::min(a, -kStopDecel);  // reach a standstill, not only approach it
  // Within the limits, or, from a start outside them, no further out than the last step.
  a = std::clamp(a, std::min(-lim.d_max, p.a), std::max(lim.a_max, p.a));
  // Within the jerk limit the acceleration can still fall to zero (in steps of jerk·dt)
  // before v_max, and the deceleration before standstill: a²/2j + a·dt/2 <= the speed left.
  const auto ramp = [&](double left) {
    const double h = 0.5 * lim.jerk_max * dt;
    return -h + std::sqrt(h * h + 2 * lim.jerk_max * std::max(0.0, left));
  };
  a = std::clamp(a, -ramp(p.v), ramp(lim.v_max - p.v));
  a = std::clamp(a, p.a - lim.jerk_max * dt, p.a + lim.jerk_max * dt);
  double v1 = p.v + a * dt;
  // The lateral bound at the new speed must be reachable at the curvature rate: the speed
  // waits for the steering, not the other way round.
  const double k_reach = std::abs(p.kappa) - lim.kappa_rate_max * dt;
  if (k_reach > 0 && v1 * v1 * k_reach > lim.a_lat_max) v1 = std::min(v1, std::max(p.v, std::sqrt(lim.a_lat_max / k_reach))), a = (v1 - p.v) / dt;
  if (v1 > lim.v_max) v1 = lim.v_max, a = (v1 - p.v) / dt;
  if (v1 < 0) v1 = 0, a = -p.v / dt;
  const double ds = 0.5 * (p.v + v1) * dt;
  // Curvature: rate and magnitude (the lateral bound at the new speed).
  double k = std::clamp(kappa_target, p.kappa - lim.kappa_rate_max * dt, p.kappa + lim.kappa_rate_max * dt);
  const double kl = lim.kappa_limit(std::max(v1, p.v));
  k = std::clamp(k, -kl, kl);
  advance(p, ds, 0.5 * (p.kappa + k));
  p.kappa = k, p.v = v1, p.a = a, p.t += dt;
}

// Distance to a standstill braking as hard as the limits allow (jerk included) from `s`.
inline double braking_distance(const StartState& s, const Limits& lim, double dt = 0.05) {
  PoseSample p = start_pose(s, lim);
  for (int i = 0; i < 100000 && p.v > 0; ++i) step_pose(p, lim, dt, p.kappa, 0.0, -lim.d_max, 1e-3);
  return p.s;
}

}  // namespace onestack::pso
