#pragma once
// Synthetic scans for the unit tests: a ray-cast sensor over a flat (or tilted) ground and
// boxes standing on it.
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "onestack/lidar/scan.hpp"

namespace onestack::lidar::test {

struct SimBox {
  double cx, cy, yaw, length, width, height;  // standing on the ground, sensor frame
};

struct SimSensor {
  int rows = 16;
  double el_min = -15 * std::numbers::pi / 180, el_max = 15 * std::numbers::pi / 180;
  int cols = 900;  // over 360 deg
  double height = 1.8;
  double max_range = 100;
  double slope = 0;  // ground rises along +x by this gradient
  double noise = 0;
  SensorLayout layout() const {
    SensorLayout l;
    l.name = "synthetic";
    l.rows = rows, l.cols = cols;
    l.az_step = 2 * std::numbers::pi / cols;
    l.az_min = -std::numbers::pi + l.az_step / 2;
    l.wraps = true;
    l.height = height, l.max_range = max_range;
    for (int r = 0; r < rows; ++r) l.ring_elevation.push_back(el_min + (el_max - el_min) * r / (rows - 1));
    return l;
  }
};

// Ray against a box: distance or INFINITY.
inline double hit_box(const SimBox& b, double h, double dx, double dy, double dz) {
  const double c = std::cos(b.yaw), s = std::sin(b.yaw);
  const double ox = 0 - b.cx, oy = 0 - b.cy;
  const double lx = ox * c + oy * s, ly = -ox * s + oy * c, lz = h;  // sensor in box frame (z above ground)
  const double ldx = dx * c + dy * s, ldy = -dx * s + dy * c;
  double t0 = 0, t1 = 1e30;
  const double o[3] = {lx, ly, lz}, d[3] = {ldx, ldy, dz};
  const double lo[3] = {-b.length / 2, -b.width / 2, 0}, hi[3] = {b.length / 2, b.width / 2, b.height};
  for (int k = 0; k < 3; ++k) {
    if (std::abs(d[k]) < 1e-12) {
      if (o[k] < lo[k] || o[k] > hi[k]) return INFINITY;
      continue;
    }
    double a = (lo[k] - o[k]) / d[k], e = (hi[k] - o[k]) / d[k];
    if (a > e) std::swap(a, e);
    t0 = std::max(t0, a), t1 = std::min(t1, e);
    if (t0 > t1) return INFINITY;
  }
  return t0 > 1e-6 ? t0 : INFINITY;
}

inline std::vector<Point> cast(const SimSensor& s, const std::vector<SimBox>& boxes, unsigned seed = 1) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0, 1);
  std::vector<Point> pts;
  const auto layout = s.layout();
  for (int r = 0; r < s.rows; ++r) {
    const double el = layout.ring_elevation[r];
    for (int c = 0; c < s.cols; ++c) {
      const double az = layout.az_min + c * layout.az_step;
      const double dx = std::cos(el) * std::cos(az), dy = std::cos(el) * std::sin(az), dz = std::sin(el);
      double best = s.max_range;
      // ground z = -height + slope * x  ->  t dz = -height + slope t dx
      const double denom = dz - s.slope * dx;
      if (denom < -1e-9) best = std::min(best, -s.height / denom);
      for (const auto& b : boxes) best = std::min(best, hit_box(b, s.height, dx, dy, dz));
      if (best >= s.max_range) continue;
      const double rr = best + s.noise * n(rng);
      pts.push_back({static_cast<float>(rr * dx), static_cast<float>(rr * dy), static_cast<float>(rr * dz), 1.f,
                     static_cast<std::uint16_t>(r), 0});
    }
  }
  return pts;
}

}  // namespace onestack::lidar::test
