#include "onestack/lidar/lshape.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace onestack::lidar {

Box fit_box(std::span<const Vec2> xy, const BoxParams& p) {
  Box b;
  b.points = xy.size();
  if (xy.empty()) return b;
  const std::size_t stride = std::max<std::size_t>(1, (xy.size() + p.max_points - 1) / std::max(1, p.max_points));
  double best_q = -std::numeric_limits<double>::infinity(), best_theta = 0;
  if (xy.size() >= 3) {
    // Closeness of the rectangle at angle theta: each point's distance to the nearer of the
    // two edges on either axis (Zhang et al. 2017).
    const auto closeness = [&](double theta) {
      const double c = std::cos(theta), s = std::sin(theta);
      double min1 = 1e300, max1 = -1e300, min2 = 1e300, max2 = -1e300;
      for (std::size_t i = 0; i < xy.size(); i += stride) {
        const double c1 = xy[i].x * c + xy[i].y * s, c2 = -xy[i].x * s + xy[i].y * c;
        min1 = std::min(min1, c1), max1 = std::max(max1, c1), min2 = std::min(min2, c2), max2 = std::max(max2, c2);
      }
      double q = 0;
      for (std::size_t i = 0; i < xy.size(); i += stride) {
        const double c1 = xy[i].x * c + xy[i].y * s, c2 = -xy[i].x * s + xy[i].y * c;
        const double d1 = std::min(max1 - c1, c1 - min1), d2 = std::min(max2 - c2, c2 - min2);
        q += 1.0 / std::max(std::min(d1, d2), p.d0);
      }
      return q;
    };
    // Coarse to fine: every coarse_step over [0, 90) deg, then every angle_step around the
    // best coarse angle.
    const int steps = std::max(1, static_cast<int>(std::lround(90.0 / p.angle_step_deg)));
    const int coarse = std::max(1, static_cast<int>(std::lround(p.coarse_step_deg / p.angle_step_deg)));
    const double unit = (std::numbers::pi / 2) / steps;
    int best_k = 0;
    for (int k = 0; k < steps; k += coarse) {
      const double q = closeness(k * unit);
      if (q > best_q + 1e-9) best_q = q, best_k = k;
    }
    const int centre = best_k;
    for (int k = centre - coarse + 1; k < centre + coarse; ++k) {
      if (k == centre) continue;
      const int kk = ((k % steps) + steps) % steps;
      const double q = closeness(kk * unit);
      if (q > best_q + 1e-9) best_q = q, best_k = kk;
    }
    best_theta = best_k * unit;
  }
  const double c = std::cos(best_theta), s = std::sin(best_theta);
  double min1 = 1e300, max1 = -1e300, min2 = 1e300, max2 = -1e300;
  for (const auto& v : xy) {  // the edges from every point
    const double c1 = v.x * c + v.y * s, c2 = -v.x * s + v.y * c;
    min1 = std::min(min1, c1), max1 = std::max(max1, c1), min2 = std::min(min2, c2), max2 = std::max(max2, c2);
  }
  const double m1 = (min1 + max1) / 2, m2 = (min2 + max2) / 2;
  b.cx = m1 * c - m2 * s;
  b.cy = m1 * s + m2 * c;
  b.yaw = best_theta;
  b.length = std::max(max1 - min1, p.min_extent);
  b.width = std::max(max2 - min2, p.min_extent);
  return b;
}

msgs::ObjectClass classify_box(const Box& b, double* confidence) {
  const double l = std::max(b.length, b.width), w = std::min(b.length, b.width), h = b.z_max - b.z_min;
  msgs::ObjectClass c = msgs::ObjectClass::kUnknown;
  double conf = 0.3;
  if (l <= 1.2 && w <= 1.0 && h >= 1.0 && h <= 2.2) c = msgs::ObjectClass::kPedestrian, conf = 0.6;
  else if (l > 1.2 && l <= 2.3 && w <= 1.0 && h >= 0.8 && h <= 2.2) c = msgs::ObjectClass::kBicycle, conf = 0.5;
  else if (l > 2.3 && l <= 6.0 && w <= 2.4 && h <= 2.6) c = msgs::ObjectClass::kCar, conf = 0.6;
  else if (l > 6.0 && l <= 20 && w <= 3.0) c = h > 2.6 ? msgs::ObjectClass::kBus : msgs::ObjectClass::kTruck, conf = 0.5;
  if (confidence) *confidence = conf;
  return c;
}

}  // namespace onestack::lidar
