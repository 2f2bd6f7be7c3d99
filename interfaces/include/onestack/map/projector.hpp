#pragma once
// Geodetic <-> local Cartesian conversion: UTM in the zone of the origin, with the
// origin's UTM coordinates subtracted (as Lanelet2's UtmProjector). The simulator's GNSS
// and the localization use the same projector, so a fix round-trips exactly.
#include "onestack/msgs/geometry.hpp"

namespace onestack::map {

class Projector {
 public:
  explicit Projector(msgs::GeoPoint origin);
  msgs::Point2 forward(double lat, double lon) const;
  msgs::GeoPoint reverse(double x, double y) const;
  const msgs::GeoPoint& origin() const { return origin_; }

 private:
  msgs::GeoPoint origin_;
  int zone_ = 0;
  bool north_ = true;
  double ox_ = 0, oy_ = 0;
};

}  // namespace onestack::map
