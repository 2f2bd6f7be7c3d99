#pragma once
// Localization output (paper Sec. II): the rigid-body transform world -> vehicle
// reference frame plus velocity, broadcast to every component.
#include <array>
#include <cstdint>

#include "onestack/msgs/geometry.hpp"
#include "onestack/runtime/time.hpp"

namespace onestack::msgs {

struct Pose {
  static constexpr std::string_view kTypeName = "onestack.msgs.Pose";
  runtime::Time stamp{0};
  Pose3 pose;                       // world -> vehicle reference point
  Vector3 linear_velocity;          // vehicle frame, m/s
  Vector3 angular_velocity;         // vehicle frame, rad/s
  std::array<double, 36> covariance{};  // x y z roll pitch yaw, row-major
  GeoPoint reference;               // geodetic origin of the world frame
  bool valid = false;
  std::uint8_t reserved_[7]{};  // explicit padding: byte-comparable
};

}  // namespace onestack::msgs
