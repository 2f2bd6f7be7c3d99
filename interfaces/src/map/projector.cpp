#include "onestack/map/projector.hpp"

#include <GeographicLib/UTMUPS.hpp>

namespace onestack::map {

Projector::Projector(msgs::GeoPoint origin) : origin_(origin) {
  double gamma = 0, k = 0;
  GeographicLib::UTMUPS::Forward(origin.latitude, origin.longitude, zone_, north_, ox_, oy_, gamma, k);
}

msgs::Point2 Projector::forward(double lat, double lon) const {
  int zone = 0;
  bool north = true;
  double x = 0, y = 0, gamma = 0, k = 0;
  GeographicLib::UTMUPS::Forward(lat, lon, zone, north, x, y, gamma, k, zone_);
  return {x - ox_, y - oy_};
}

msgs::GeoPoint Projector::reverse(double x, double y) const {
  double lat = 0, lon = 0, gamma = 0, k = 0;
  GeographicLib::UTMUPS::Reverse(zone_, north_, x + ox_, y + oy_, lat, lon, gamma, k);
  return {lat, lon, origin_.altitude};
}

}  // namespace onestack::map
