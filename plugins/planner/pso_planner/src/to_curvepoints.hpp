#pragma once
// The plan's equitemporal poses as the stage's Curvepoints: one history point a spacing
// behind the start (car_index 1), then a point every `spacing` along the driven arc with
// heading, curvature, speed and acceleration interpolated; a plan that stops gets a
// zero-speed tail of `tail` points along its last heading, so the controller and the guards
// always have a path.
#include <algorithm>
#include <cmath>
#include <vector>

#include "onestack/msgs/curvepoints.hpp"
#include "rollout.hpp"

namespace onestack::pso {

inline void to_curvepoints(const std::vector<PoseSample>& poses, double spacing, msgs::Curvepoints& out, int tail = 8) {
  out.num_valid = 0;
  out.spacing = spacing;
  if (poses.empty()) return;
  const auto& a0 = poses.front();
  out.push_back({a0.x - spacing * std::cos(a0.heading), a0.y - spacing * std::sin(a0.heading), a0.heading, a0.kappa, a0.v, a0.a});
  out.car_index = 1;
  std::size_t j = 1;
  for (double s = 0; out.num_valid < msgs::Curvepoints::kCapacity; s += spacing) {
    while (j < poses.size() && poses[j].s < s) ++j;
    if (j >= poses.size()) break;
    const auto& a = poses[j - 1];
    const auto& b = poses[j];
    const double len = b.s - a.s;
    const double f = len > 1e-9 ? std::clamp((s - a.s) / len, 0.0, 1.0) : 1.0;
    const auto lerp = [f](double x, double y) { return x + f * (y - x); };
    out.push_back({lerp(a.x, b.x), lerp(a.y, b.y), a.heading + f * std::remainder(b.heading - a.heading, 2 * M_PI),
                   lerp(a.kappa, b.kappa), lerp(a.v, b.v), lerp(a.a, b.a)});
  }
  auto last = out.points[out.num_valid - 1];
  if (poses.back().v >= 0.05 && out.num_valid >= 4) return;  // a plan that moves less than 1.5 m ends here too
  last.velocity = 0, last.acceleration = 0;
  out.points[out.num_valid - 1] = last;
  for (int k = 1; k <= tail && out.num_valid < msgs::Curvepoints::kCapacity; ++k)
    out.push_back({last.x + k * spacing * std::cos(last.heading), last.y + k * spacing * std::sin(last.heading), last.heading, 0, 0, 0});
}

}  // namespace onestack::pso
