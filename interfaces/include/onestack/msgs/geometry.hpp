#pragma once
// Geometry value types shared by the messages: points, orientation, poses, the geodetic
// reference point of a local Cartesian frame.
#include <cmath>

namespace onestack::msgs {

struct Point2 {
  double x = 0, y = 0;
};

struct Vector3 {
  double x = 0, y = 0, z = 0;
};

struct Quaternion {
  double w = 1, x = 0, y = 0, z = 0;
  static Quaternion from_yaw(double yaw) { return {std::cos(yaw / 2), 0, 0, std::sin(yaw / 2)}; }
  double yaw() const { return std::atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z)); }
};

// Rigid-body transform: position and orientation of a frame in its parent.
struct Pose3 {
  Vector3 position;
  Quaternion orientation;
};

// WGS84 latitude / longitude in degrees, altitude in metres.
struct GeoPoint {
  double latitude = 0, longitude = 0, altitude = 0;
};

}  // namespace onestack::msgs
