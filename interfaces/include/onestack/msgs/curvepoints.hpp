#pragma once
// The motion pipeline's trajectory (paper Sec. II): spatially equidistant points in
// Cartesian world coordinates, each with heading, curvature, velocity and acceleration.
// Top level: stamp, a strictly increasing generation number, the number of valid
// points in the fixed-capacity array, the geodetic reference point of the Cartesian
// frame, and the car index: points before it are prefix / history, from it on the future.
#include <array>
#include <cmath>
#include <cstdint>
#include <string>

#include "onestack/msgs/geometry.hpp"
#include "onestack/runtime/time.hpp"

namespace onestack::msgs {

struct CurvePoint {
  double x = 0, y = 0;     // m, world frame
  double heading = 0;      // rad
  double curvature = 0;    // 1/m, positive to the left
  double velocity = 0;     // m/s
  double acceleration = 0; // m/s^2
};

struct Curvepoints {
  static constexpr std::string_view kTypeName = "onestack.msgs.Curvepoints";
  static constexpr std::size_t kCapacity = 512;
  runtime::Time stamp{0};
  std::uint64_t generation = 0;  // strictly monotonically increasing per producer
  std::uint32_t num_valid = 0;   // valid entries in points
  std::uint32_t car_index = 0;   // first point at or ahead of the vehicle
  double spacing = 0.5;          // m between consecutive points
  GeoPoint reference;            // geodetic origin of the Cartesian frame
  std::array<CurvePoint, kCapacity> points{};

  bool push_back(const CurvePoint& p) {
    if (num_valid >= kCapacity) return false;
    points[num_valid++] = p;
    return true;
  }
  const CurvePoint* begin() const { return points.data(); }
  const CurvePoint* end() const { return points.data() + num_valid; }

  // "" if the contract holds, else what is wrong: counts in range, finite values and
  // equidistant spacing (within `tolerance` relative to `spacing`).
  std::string contract_violation(double tolerance = 0.05) const {
    if (num_valid > kCapacity) return "num_valid exceeds the capacity";
    if (car_index > num_valid) return "car_index beyond num_valid";
    if (!(spacing > 0)) return "spacing must be > 0";
    for (std::uint32_t i = 0; i < num_valid; ++i) {
      const auto& p = points[i];
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.heading) ||
          !std::isfinite(p.curvature) || !std::isfinite(p.velocity) || !std::isfinite(p.acceleration))
        return "point " + std::to_string(i) + " is not finite";
      if (i > 0) {
        const double d = std::hypot(p.x - points[i - 1].x, p.y - points[i - 1].y);
        if (std::abs(d - spacing) > tolerance * spacing + 1e-9)
          return "points " + std::to_string(i - 1) + ".." + std::to_string(i) + " are " + std::to_string(d) +
                 " m apart, spacing is " + std::to_string(spacing) + " m";
      }
    }
    return "";
  }
};

}  // namespace onestack::msgs
