#pragma once
// onestack messages <-> their DDS (ROS 2 layout) counterparts. Outbound conversions are
// total; inbound ones validate and return "" or the reason a sample is rejected.
#include <cstdint>
#include <string>
#include <vector>

#include "onestack/dds/types.hpp"
#include "onestack/map/lanelet_map.hpp"
#include "onestack/msgs/curvepoints.hpp"
#include "onestack/msgs/environment.hpp"
#include "onestack/msgs/operator.hpp"
#include "onestack/msgs/planning.hpp"
#include "onestack/msgs/pose.hpp"
#include "onestack/msgs/sensors.hpp"
#include "onestack/runtime/diagnostics.hpp"

namespace onestack::dds {

inline constexpr const char* kWorldFrame = "map";
inline constexpr const char* kVehicleFrame = "base_link";

ros::Time to_ros_time(runtime::Time t);
runtime::Time from_ros_time(const ros::Time& t);

ros::PoseStamped to_pose_stamped(const msgs::Pose& pose);
ros::Odometry to_odometry(const msgs::Pose& pose);
// The vehicle in the world for /tf: one transform map -> base_link at the pose's stamp;
// none while the pose is not valid.
ros::TFMessage to_tf(const msgs::Pose& pose);

// A fixed frame on the vehicle (a sensor mount) for /tf_static: offset and roll, pitch,
// yaw (rad, applied in that order about the fixed axes: R = Rz(yaw) Ry(pitch) Rx(roll))
// in the vehicle frame base_link.
struct FrameMount {
  std::string frame;  // child frame id, e.g. "lidar_0"
  double x = 0, y = 0, z = 0, roll = 0, pitch = 0, yaw = 0;
};
// All mounts in one message, as tf2's static broadcaster sends them (base_link -> each).
ros::TFMessage to_tf_static(const std::vector<FrameMount>& mounts, runtime::Time stamp);
// Components and topic watches as DiagnosticStatus entries: components by name, topics as
// "topic <name>" with writer, rate_hz, delay_ms and silent_s values; levels as ROS 2's.
ros::DiagnosticArray to_dds(const runtime::DiagnosticSummary& summary);
// x, y, z, intensity (FLOAT32), ring, flags (UINT16); 20-byte little-endian points in the
// sensor frame "lidar_<sensor_id>".
ros::PointCloud2 to_dds(const msgs::PointCloud& cloud);
// Costs (0 free .. 254 lethal, 255 unknown) as occupancy 0..100 and -1.
ros::OccupancyGrid to_dds(const msgs::OccupancyGrid& grid);
ros::Curvepoints to_dds(const msgs::Curvepoints& trajectory);
ros::ObjectList to_dds(const msgs::ObjectList& objects);
ros::DrivingArea to_dds(const msgs::DrivingArea& area);
ros::MissionStatus to_dds(const msgs::MissionStatus& status);
ros::Route to_dds(const msgs::Route& route);
ros::VehicleState to_dds(const msgs::VehicleState& state);
ros::ControlCommand to_dds(const msgs::ControlCommand& command);
// The map's metadata (file name, projection, origin, counts, bounding box), not its geometry.
ros::MapInfo to_dds(const map::LaneletMap& map);
ros::MissionRequest to_dds(const msgs::MissionRequest& request);
ros::OperatorCommand to_dds(const msgs::OperatorCommand& command);

// Limits applied to inbound samples.
struct InboundLimits {
  std::size_t max_goals = 64;
  std::size_t max_string = 256;
  double max_coordinate = 1e7;  // m, |x| and |y| in the world frame
};

// Validates and converts; "" on success, otherwise the reason (naming the field).
std::string from_dds(const ros::MissionRequest& in, msgs::MissionRequest& out, const InboundLimits& limits = {});
std::string from_dds(const ros::OperatorCommand& in, msgs::OperatorCommand& out, const InboundLimits& limits = {});

// Recorded samples back into messages (replay): each the inverse of its to_dds on every
// field the DDS form carries; "" or the reason the sample is not onestack's layout.
// Not carried, so left as they are in `out`: a cloud's sensor_pose, a pose's reference;
// a pose from Odometry is valid (the shipped localization publishes only valid poses).
std::string from_dds(const ros::PointCloud2& in, msgs::PointCloud& out);
std::string from_dds(const ros::Odometry& in, msgs::Pose& out);
std::string from_dds(const ros::VehicleState& in, msgs::VehicleState& out);

}  // namespace onestack::dds
