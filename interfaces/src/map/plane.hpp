#pragma once
// Plane geometry the map library's sources share (internal, not installed).
#include "onestack/msgs/geometry.hpp"

namespace onestack::map::plane {

// z of (a - o) x (b - o): positive when b is left of the line from o through a.
inline double cross(const msgs::Point2& o, const msgs::Point2& a, const msgs::Point2& b) {
  return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}
// p strictly left of the line from a through b.
inline bool left_of(const msgs::Point2& a, const msgs::Point2& b, const msgs::Point2& p) { return cross(a, b, p) > 0; }

}  // namespace onestack::map::plane
