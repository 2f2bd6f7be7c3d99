#pragma once
// Raw sensor messages: GNSS fix, IMU, vehicle state / wheel odometry, point clouds.
#include <array>
#include <cstdint>
#include <vector>

#include "onestack/msgs/geometry.hpp"
#include "onestack/runtime/time.hpp"

namespace onestack::msgs {

struct GnssFix {
  static constexpr std::string_view kTypeName = "onestack.msgs.GnssFix";
  enum class Status : std::int8_t { kNoFix = -1, kFix = 0, kSbas = 1, kRtkFloat = 2, kRtkFixed = 3 };
  runtime::Time stamp{0};
  Status status = Status::kNoFix;
  std::uint8_t reserved_[7]{};  // explicit padding: byte-comparable
  GeoPoint position;
  std::array<double, 9> position_covariance{};  // ENU, m^2
  double heading = 0;        // rad, ENU (dual antenna / INS), NaN if unknown
  double heading_std = 0;
};

struct Imu {
  static constexpr std::string_view kTypeName = "onestack.msgs.Imu";
  runtime::Time stamp{0};
  Quaternion orientation;
  Vector3 angular_velocity;     // rad/s
  Vector3 linear_acceleration;  // m/s^2
};

// Vehicle state / odometry from the vehicle bus (or the simulator).
struct VehicleState {
  static constexpr std::string_view kTypeName = "onestack.msgs.VehicleState";
  runtime::Time stamp{0};
  double speed = 0;               // m/s, signed along the heading
  double acceleration = 0;        // m/s^2
  double yaw_rate = 0;            // rad/s
  double front_steering = 0;      // rad, road-wheel angle
  double rear_steering = 0;       // rad (dual-axle steering only)
  double odometer = 0;            // m, travelled distance
  bool autonomous = false;        // driving mode engaged
  std::uint8_t reserved_[7]{};
};

struct PointXYZI {
  float x = 0, y = 0, z = 0, intensity = 0;
  std::uint16_t ring = 0;  // laser layer
  std::uint16_t flags = 0; // e.g. ground label set by preprocessing
};

// One sensor's scan in its own frame; published from the topic's loan pool.
struct PointCloud {
  static constexpr std::string_view kTypeName = "onestack.msgs.PointCloud";
  runtime::Time stamp{0};
  std::uint32_t sensor_id = 0;
  Pose3 sensor_pose;               // sensor in the vehicle frame
  std::vector<PointXYZI> points;   // capacity is kept across loans
};

}  // namespace onestack::msgs
