#pragma once
// Vehicle descriptions (vehicles/<name>.yaml) and the kinematic models the simulator,
// the controller and the planner share: a front-steered bicycle about the rear axle
// (Ackermann cars) and symmetric dual-axle steering about the centre between the axles
// (shuttles), both with actuator delay, first-order steering dynamics and rate limits.
#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "onestack/msgs/geometry.hpp"
#include "onestack/msgs/planning.hpp"
#include "onestack/runtime/time.hpp"

namespace onestack::vehicles {

enum class SteeringKind { kFrontAckermann, kDualAxle };
enum class ReferencePoint { kRearAxleCenter, kAxlesCenter };

struct SensorMount {
  std::string name;
  std::string type;  // gnss_ins | imu | lidar
  double x = 0, y = 0, z = 0, roll = 0, pitch = 0, yaw = 0;  // in the vehicle reference frame
  double rate_hz = 10;
  double noise = 0;  // m (gnss, lidar range) or unit noise (imu)
  // lidar
  int layers = 0;
  double vfov_min = 0, vfov_max = 0;  // rad
  double hfov = 0;                    // rad
  double resolution = 0;              // rad
  double range = 0;                   // m
  std::size_t rays_per_scan() const;
};

struct VehicleDescription {
  std::string name, description, file;
  double length = 0, width = 0, height = 0, wheelbase = 0, front_overhang = 0, rear_overhang = 0;
  ReferencePoint reference = ReferencePoint::kRearAxleCenter;
  SteeringKind steering = SteeringKind::kFrontAckermann;
  double max_steer = 0;       // rad, road-wheel angle (each axle for dual-axle)
  double max_steer_rate = 0;  // rad/s
  double steer_time_constant = 0.1;  // s
  double max_speed = 0, max_reverse_speed = 0, max_acceleration = 0, max_deceleration = 0, max_jerk = 0;
  double actuator_delay = 0;  // s
  std::vector<SensorMount> sensors;

  // Strict parsing: unknown keys, wrong types and out-of-range values fail with file:line:column.
  static VehicleDescription load(const std::filesystem::path& file);
  static VehicleDescription parse(const std::string& text, const std::string& file_name);

  // Distance from the reference point forward to the centre of the body box.
  double reference_to_center() const;
  // Corners of the body (front-left, front-right, rear-right, rear-left) at a reference pose.
  std::array<msgs::Point2, 4> footprint(double x, double y, double yaw) const;
  // Largest curvature the steering allows (1/m).
  double max_curvature() const;
  // Road-wheel angles for a path curvature (inverse kinematics): front, rear.
  std::pair<double, double> steering_for_curvature(double curvature) const;
  // Path curvature of the reference point for given road-wheel angles.
  double curvature_for_steering(double front, double rear) const;
  std::vector<const SensorMount*> lidars() const;
};

struct VehicleState {
  double x = 0, y = 0, yaw = 0;  // reference point in the world frame
  double v = 0;                  // m/s along the heading
  double a = 0;                  // m/s^2, applied
  double front_steer = 0, rear_steer = 0;  // rad, actual
  double yaw_rate = 0;           // rad/s
  double odometer = 0;           // m
};

// Integrates a VehicleDescription under control commands (deterministic, fixed step).
class VehicleModel {
 public:
  explicit VehicleModel(VehicleDescription d);
  const VehicleDescription& description() const { return d_; }
  void reset(const VehicleState& s);
  // Queues a command; it takes effect actuator_delay after `now`.
  void command(const msgs::ControlCommand& c, runtime::Time now);
  // Advances by dt seconds to time now + dt.
  void step(double dt, runtime::Time now);
  const VehicleState& state() const { return s_; }

 private:
  VehicleDescription d_;
  VehicleState s_;
  // Commands in flight, oldest from queue_head_: a vector compacted in place, so that a
  // steady command rate allocates nothing (a deque allocates a block every few commands).
  std::vector<std::pair<runtime::Time, msgs::ControlCommand>> queue_;
  std::size_t queue_head_ = 0;
  msgs::ControlCommand active_;
  bool has_command_ = false;
};

}  // namespace onestack::vehicles
