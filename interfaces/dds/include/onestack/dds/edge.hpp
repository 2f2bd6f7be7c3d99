#pragma once
// Which DDS samples the edge makes of each in-process message type: one table for the DDS
// bridge (which writes them) and the recorder (which stores their CDR bytes).
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>

#include "onestack/dds/convert.hpp"
#include "onestack/runtime/diagnostics.hpp"

namespace onestack::dds {

// The DDS type of each in-process message type the edge converts with to_dds().
template <class Msg>
struct EdgeType;
#define ONESTACK_EDGE_TYPE(MSG, PUBSUB) \
  template <>                           \
  struct EdgeType<MSG> {                \
    using PubSub = PUBSUB;              \
  }
ONESTACK_EDGE_TYPE(map::LaneletMap, onestack_msgs::msg::dds_::MapInfo_PubSubType);
ONESTACK_EDGE_TYPE(runtime::DiagnosticSummary, diagnostic_msgs::msg::dds_::DiagnosticArray_PubSubType);
ONESTACK_EDGE_TYPE(msgs::PointCloud, sensor_msgs::msg::dds_::PointCloud2_PubSubType);
ONESTACK_EDGE_TYPE(msgs::OccupancyGrid, nav_msgs::msg::dds_::OccupancyGrid_PubSubType);
ONESTACK_EDGE_TYPE(msgs::Curvepoints, onestack_msgs::msg::dds_::Curvepoints_PubSubType);
ONESTACK_EDGE_TYPE(msgs::ObjectList, onestack_msgs::msg::dds_::ObjectList_PubSubType);
ONESTACK_EDGE_TYPE(msgs::DrivingArea, onestack_msgs::msg::dds_::DrivingArea_PubSubType);
ONESTACK_EDGE_TYPE(msgs::MissionStatus, onestack_msgs::msg::dds_::MissionStatus_PubSubType);
ONESTACK_EDGE_TYPE(msgs::Route, onestack_msgs::msg::dds_::Route_PubSubType);
ONESTACK_EDGE_TYPE(msgs::VehicleState, onestack_msgs::msg::dds_::VehicleState_PubSubType);
ONESTACK_EDGE_TYPE(msgs::ControlCommand, onestack_msgs::msg::dds_::ControlCommand_PubSubType);
ONESTACK_EDGE_TYPE(msgs::MissionRequest, onestack_msgs::msg::dds_::MissionRequest_PubSubType);
ONESTACK_EDGE_TYPE(msgs::OperatorCommand, onestack_msgs::msg::dds_::OperatorCommand_PubSubType);
#undef ONESTACK_EDGE_TYPE

// Calls `f.template operator()<Msg>()` for the in-process message type named `type_name`
// (a topic table type); false when the edge has no DDS form for it.
template <class F>
bool with_edge_message(std::string_view type_name, F&& f) {
  auto call = [&]<class Msg>() {
    f.template operator()<Msg>();
    return true;
  };
  if (type_name == msgs::Pose::kTypeName) return call.template operator()<msgs::Pose>();
  if (type_name == map::LaneletMap::kTypeName) return call.template operator()<map::LaneletMap>();
  if (type_name == runtime::DiagnosticSummary::kTypeName) return call.template operator()<runtime::DiagnosticSummary>();
  if (type_name == msgs::PointCloud::kTypeName) return call.template operator()<msgs::PointCloud>();
  if (type_name == msgs::OccupancyGrid::kTypeName) return call.template operator()<msgs::OccupancyGrid>();
  if (type_name == msgs::Curvepoints::kTypeName) return call.template operator()<msgs::Curvepoints>();
  if (type_name == msgs::ObjectList::kTypeName) return call.template operator()<msgs::ObjectList>();
  if (type_name == msgs::DrivingArea::kTypeName) return call.template operator()<msgs::DrivingArea>();
  if (type_name == msgs::MissionStatus::kTypeName) return call.template operator()<msgs::MissionStatus>();
  if (type_name == msgs::Route::kTypeName) return call.template operator()<msgs::Route>();
  if (type_name == msgs::VehicleState::kTypeName) return call.template operator()<msgs::VehicleState>();
  if (type_name == msgs::ControlCommand::kTypeName) return call.template operator()<msgs::ControlCommand>();
  if (type_name == msgs::MissionRequest::kTypeName) return call.template operator()<msgs::MissionRequest>();
  if (type_name == msgs::OperatorCommand::kTypeName) return call.template operator()<msgs::OperatorCommand>();
  return false;
}

// The pose's sibling DDS topic: ".../pose" -> ".../odometry".
inline std::string odometry_name(const std::string& pose_name) {
  return pose_name.substr(0, pose_name.rfind('/') + 1) + "odometry";
}
inline constexpr const char* kTfTopic = "rt/tf";

// Calls `g.template operator()<PubSub>(dds_name, convert)` for each DDS form of Msg, where
// `convert(const Msg&)` returns the sample and `dds_name` derives from the topic's DDS name.
// A pose is three: PoseStamped on its name, nav_msgs/Odometry on the sibling ".../odometry",
// and the transform map -> base_link on rt/tf; the map is its metadata (MapInfo).
template <class Msg, class G>
void for_each_edge_form(const std::string& dds_name, G&& g) {
  if constexpr (std::is_same_v<Msg, msgs::Pose>) {
    g.template operator()<geometry_msgs::msg::dds_::PoseStamped_PubSubType>(
        dds_name, [](const msgs::Pose& m) { return to_pose_stamped(m); });
    g.template operator()<nav_msgs::msg::dds_::Odometry_PubSubType>(odometry_name(dds_name),
                                                                    [](const msgs::Pose& m) { return to_odometry(m); });
    g.template operator()<tf2_msgs::msg::dds_::TFMessage_PubSubType>(std::string(kTfTopic),
                                                                     [](const msgs::Pose& m) { return to_tf(m); });
  } else {
    g.template operator()<typename EdgeType<Msg>::PubSub>(dds_name, [](const Msg& m) { return to_dds(m); });
  }
}

}  // namespace onestack::dds
