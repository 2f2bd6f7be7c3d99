#include "onestack/dds/types.hpp"

#include "onestack/dds/guarded_type.hpp"
#include "json_internal.hpp"

namespace onestack::dds {

namespace {

template <class T, class PubSub>
TypeInfo info(std::string_view dds_name, std::string_view ros_name) {
  return TypeInfo{dds_name, ros_name,
                  [] { return static_cast<eprosima::fastdds::dds::TopicDataType*>(new GuardedType<PubSub>(nullptr)); },
                  [](const void* sample) { return detail::to_json_of(*static_cast<const T*>(sample)); }};
}

}  // namespace

const std::vector<TypeInfo>& type_registry() {
  static const std::vector<TypeInfo> registry = {
      info<ros::PoseStamped, geometry_msgs::msg::dds_::PoseStamped_PubSubType>(
          "geometry_msgs::msg::dds_::PoseStamped_", "geometry_msgs/msg/PoseStamped"),
      info<ros::Odometry, nav_msgs::msg::dds_::Odometry_PubSubType>("nav_msgs::msg::dds_::Odometry_",
                                                                    "nav_msgs/msg/Odometry"),
      info<ros::TFMessage, tf2_msgs::msg::dds_::TFMessage_PubSubType>("tf2_msgs::msg::dds_::TFMessage_",
                                                                      "tf2_msgs/msg/TFMessage"),
      info<ros::OccupancyGrid, nav_msgs::msg::dds_::OccupancyGrid_PubSubType>("nav_msgs::msg::dds_::OccupancyGrid_",
                                                                              "nav_msgs/msg/OccupancyGrid"),
      info<ros::PointCloud2, sensor_msgs::msg::dds_::PointCloud2_PubSubType>("sensor_msgs::msg::dds_::PointCloud2_",
                                                                             "sensor_msgs/msg/PointCloud2"),
      info<ros::DiagnosticArray, diagnostic_msgs::msg::dds_::DiagnosticArray_PubSubType>(
          "diagnostic_msgs::msg::dds_::DiagnosticArray_", "diagnostic_msgs/msg/DiagnosticArray"),
      info<ros::Curvepoints, onestack_msgs::msg::dds_::Curvepoints_PubSubType>(
          "onestack_msgs::msg::dds_::Curvepoints_", "onestack_msgs/msg/Curvepoints"),
      info<ros::ObjectList, onestack_msgs::msg::dds_::ObjectList_PubSubType>("onestack_msgs::msg::dds_::ObjectList_",
                                                                             "onestack_msgs/msg/ObjectList"),
      info<ros::DrivingArea, onestack_msgs::msg::dds_::DrivingArea_PubSubType>(
          "onestack_msgs::msg::dds_::DrivingArea_", "onestack_msgs/msg/DrivingArea"),
      info<ros::MissionRequest, onestack_msgs::msg::dds_::MissionRequest_PubSubType>(
          "onestack_msgs::msg::dds_::MissionRequest_", "onestack_msgs/msg/MissionRequest"),
      info<ros::MissionStatus, onestack_msgs::msg::dds_::MissionStatus_PubSubType>(
          "onestack_msgs::msg::dds_::MissionStatus_", "onestack_msgs/msg/MissionStatus"),
      info<ros::Route, onestack_msgs::msg::dds_::Route_PubSubType>("onestack_msgs::msg::dds_::Route_",
                                                                   "onestack_msgs/msg/Route"),
      info<ros::OperatorCommand, onestack_msgs::msg::dds_::OperatorCommand_PubSubType>(
          "onestack_msgs::msg::dds_::OperatorCommand_", "onestack_msgs/msg/OperatorCommand"),
      info<ros::CommandStatus, onestack_msgs::msg::dds_::CommandStatus_PubSubType>(
          "onestack_msgs::msg::dds_::CommandStatus_", "onestack_msgs/msg/CommandStatus"),
      info<ros::VehicleState, onestack_msgs::msg::dds_::VehicleState_PubSubType>(
          "onestack_msgs::msg::dds_::VehicleState_", "onestack_msgs/msg/VehicleState"),
      info<ros::ControlCommand, onestack_msgs::msg::dds_::ControlCommand_PubSubType>(
          "onestack_msgs::msg::dds_::ControlCommand_", "onestack_msgs/msg/ControlCommand"),
      info<ros::MapInfo, onestack_msgs::msg::dds_::MapInfo_PubSubType>("onestack_msgs::msg::dds_::MapInfo_",
                                                                       "onestack_msgs/msg/MapInfo"),
  };
  return registry;
}

const TypeInfo* find_type(std::string_view name) {
  for (const auto& t : type_registry())
    if (t.dds_name == name || t.ros_name == name) return &t;
  return nullptr;
}

}  // namespace onestack::dds
