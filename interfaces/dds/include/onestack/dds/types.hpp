#pragma once
// The DDS types onestack speaks, with their ROS 2 names: generated C++ (fastddsgen, from
// interfaces/dds/idl) plus a registry the external tools use to read any of them as JSON.
#include <functional>
#include <memory>
#include <string_view>
#include <vector>

#include <fastdds/dds/topic/TopicDataType.hpp>
#include <nlohmann/json.hpp>

#include "builtin_interfaces/msg/TimePubSubTypes.h"
#include "diagnostic_msgs/msg/DiagnosticArrayPubSubTypes.h"
#include "geometry_msgs/msg/PoseStampedPubSubTypes.h"
#include "nav_msgs/msg/OccupancyGridPubSubTypes.h"
#include "nav_msgs/msg/OdometryPubSubTypes.h"
#include "onestack_msgs/msg/CommandStatusPubSubTypes.h"
#include "onestack_msgs/msg/ControlCommandPubSubTypes.h"
#include "onestack_msgs/msg/CurvepointsPubSubTypes.h"
#include "onestack_msgs/msg/DrivingAreaPubSubTypes.h"
#include "onestack_msgs/msg/MapInfoPubSubTypes.h"
#include "onestack_msgs/msg/MissionRequestPubSubTypes.h"
#include "onestack_msgs/msg/MissionStatusPubSubTypes.h"
#include "onestack_msgs/msg/ObjectListPubSubTypes.h"
#include "onestack_msgs/msg/OperatorCommandPubSubTypes.h"
#include "onestack_msgs/msg/RoutePubSubTypes.h"
#include "onestack_msgs/msg/VehicleStatePubSubTypes.h"
#include "sensor_msgs/msg/PointCloud2PubSubTypes.h"
#include "tf2_msgs/msg/TFMessagePubSubTypes.h"

namespace onestack::dds {

namespace ros {
using Time = builtin_interfaces::msg::dds_::Time_;
using Header = std_msgs::msg::dds_::Header_;
using PoseStamped = geometry_msgs::msg::dds_::PoseStamped_;
using Odometry = nav_msgs::msg::dds_::Odometry_;
using OccupancyGrid = nav_msgs::msg::dds_::OccupancyGrid_;
using PointCloud2 = sensor_msgs::msg::dds_::PointCloud2_;
using PointField = sensor_msgs::msg::dds_::PointField_;
using DiagnosticArray = diagnostic_msgs::msg::dds_::DiagnosticArray_;
using DiagnosticStatus = diagnostic_msgs::msg::dds_::DiagnosticStatus_;
using KeyValue = diagnostic_msgs::msg::dds_::KeyValue_;
using Curvepoints = onestack_msgs::msg::dds_::Curvepoints_;
using ObjectList = onestack_msgs::msg::dds_::ObjectList_;
using DrivingArea = onestack_msgs::msg::dds_::DrivingArea_;
using MissionRequest = onestack_msgs::msg::dds_::MissionRequest_;
using MissionStatus = onestack_msgs::msg::dds_::MissionStatus_;
using Route = onestack_msgs::msg::dds_::Route_;
using OperatorCommand = onestack_msgs::msg::dds_::OperatorCommand_;
using VehicleState = onestack_msgs::msg::dds_::VehicleState_;
using ControlCommand = onestack_msgs::msg::dds_::ControlCommand_;
using MapInfo = onestack_msgs::msg::dds_::MapInfo_;
using TFMessage = tf2_msgs::msg::dds_::TFMessage_;
using CommandStatus = onestack_msgs::msg::dds_::CommandStatus_;
using TransformStamped = geometry_msgs::msg::dds_::TransformStamped_;
}  // namespace ros

// One DDS type: its registered name, its ROS 2 name, a factory for its TopicDataType and
// a JSON view of a sample (byte arrays are summarised, not dumped).
struct TypeInfo {
  std::string_view dds_name;  // "geometry_msgs::msg::dds_::PoseStamped_"
  std::string_view ros_name;  // "geometry_msgs/msg/PoseStamped"
  std::function<eprosima::fastdds::dds::TopicDataType*()> make_type;
  std::function<nlohmann::json(const void* sample)> to_json;
};

const std::vector<TypeInfo>& type_registry();
const TypeInfo* find_type(std::string_view dds_or_ros_name);

}  // namespace onestack::dds
