// JSON views of the DDS types (for `onestack echo`, the tests and logs). Field names are
// the ROS 2 ones; byte arrays (point cloud data, grid cells) are summarised.
#include <nlohmann/json.hpp>

#include "onestack/dds/types.hpp"
#include "json_internal.hpp"

using nlohmann::json;

namespace builtin_interfaces::msg::dds_ {
void to_json(json& j, const Time_& v) { j = {{"sec", v.sec()}, {"nanosec", v.nanosec()}}; }
}  // namespace builtin_interfaces::msg::dds_

namespace std_msgs::msg::dds_ {
void to_json(json& j, const Header_& v) { j = {{"stamp", v.stamp()}, {"frame_id", v.frame_id()}}; }
}  // namespace std_msgs::msg::dds_

namespace geometry_msgs::msg::dds_ {
void to_json(json& j, const Point_& v) { j = {{"x", v.x()}, {"y", v.y()}, {"z", v.z()}}; }
void to_json(json& j, const Vector3_& v) { j = {{"x", v.x()}, {"y", v.y()}, {"z", v.z()}}; }
void to_json(json& j, const Quaternion_& v) { j = {{"x", v.x()}, {"y", v.y()}, {"z", v.z()}, {"w", v.w()}}; }
void to_json(json& j, const Pose_& v) { j = {{"position", v.position()}, {"orientation", v.orientation()}}; }
void to_json(json& j, const PoseStamped_& v) { j = {{"header", v.header()}, {"pose", v.pose()}}; }
void to_json(json& j, const PoseWithCovariance_& v) { j = {{"pose", v.pose()}, {"covariance", v.covariance()}}; }
void to_json(json& j, const Twist_& v) { j = {{"linear", v.linear()}, {"angular", v.angular()}}; }
void to_json(json& j, const TwistWithCovariance_& v) { j = {{"twist", v.twist()}, {"covariance", v.covariance()}}; }
void to_json(json& j, const Transform_& v) { j = {{"translation", v.translation()}, {"rotation", v.rotation()}}; }
void to_json(json& j, const TransformStamped_& v) {
  j = {{"header", v.header()}, {"child_frame_id", v.child_frame_id()}, {"transform", v.transform()}};
}
}  // namespace geometry_msgs::msg::dds_

namespace tf2_msgs::msg::dds_ {
void to_json(json& j, const TFMessage_& v) { j = {{"transforms", v.transforms()}}; }
}  // namespace tf2_msgs::msg::dds_

namespace nav_msgs::msg::dds_ {
void to_json(json& j, const Odometry_& v) {
  j = {{"header", v.header()}, {"child_frame_id", v.child_frame_id()}, {"pose", v.pose()}, {"twist", v.twist()}};
}
void to_json(json& j, const MapMetaData_& v) {
  j = {{"map_load_time", v.map_load_time()}, {"resolution", v.resolution()}, {"width", v.width()},
       {"height", v.height()}, {"origin", v.origin()}};
}
void to_json(json& j, const OccupancyGrid_& v) {
  std::size_t unknown = 0, occupied = 0;
  for (char c : v.data()) unknown += c < 0, occupied += c >= 50;
  j = {{"header", v.header()}, {"info", v.info()},
       {"data", {{"cells", v.data().size()}, {"unknown", unknown}, {"occupied", occupied}}}};
}
}  // namespace nav_msgs::msg::dds_

namespace sensor_msgs::msg::dds_ {
void to_json(json& j, const PointField_& v) {
  j = {{"name", v.name()}, {"offset", v.offset()}, {"datatype", v.datatype()}, {"count", v.count()}};
}
void to_json(json& j, const PointCloud2_& v) {
  j = {{"header", v.header()}, {"height", v.height()}, {"width", v.width()}, {"fields", v.fields()},
       {"is_bigendian", v.is_bigendian()}, {"point_step", v.point_step()}, {"row_step", v.row_step()},
       {"data", {{"bytes", v.data().size()}}}, {"is_dense", v.is_dense()}};
}
}  // namespace sensor_msgs::msg::dds_

namespace diagnostic_msgs::msg::dds_ {
void to_json(json& j, const KeyValue_& v) { j = {{"key", v.key()}, {"value", v.value()}}; }
void to_json(json& j, const DiagnosticStatus_& v) {
  j = {{"level", v.level()}, {"name", v.name()}, {"message", v.message()}, {"hardware_id", v.hardware_id()},
       {"values", v.values()}};
}
void to_json(json& j, const DiagnosticArray_& v) { j = {{"header", v.header()}, {"status", v.status()}}; }
}  // namespace diagnostic_msgs::msg::dds_

namespace onestack_msgs::msg::dds_ {
void to_json(json& j, const GeoPoint_& v) {
  j = {{"latitude", v.latitude()}, {"longitude", v.longitude()}, {"altitude", v.altitude()}};
}
void to_json(json& j, const Curvepoint_& v) {
  j = {{"x", v.x()}, {"y", v.y()}, {"heading", v.heading()}, {"curvature", v.curvature()},
       {"velocity", v.velocity()}, {"acceleration", v.acceleration()}};
}
void to_json(json& j, const Curvepoints_& v) {
  j = {{"header", v.header()}, {"generation", v.generation()}, {"car_index", v.car_index()},
       {"spacing", v.spacing()}, {"reference", v.reference()}, {"points", v.points()}};
}
void to_json(json& j, const PredictedPoint_& v) {
  j = {{"t", v.t()}, {"x", v.x()}, {"y", v.y()}, {"heading", v.heading()}, {"velocity", v.velocity()}};
}
void to_json(json& j, const PredictedTrajectory_& v) { j = {{"probability", v.probability()}, {"points", v.points()}}; }
void to_json(json& j, const Object_& v) {
  j = {{"id", v.id()}, {"classification", v.classification()}, {"class_confidence", v.class_confidence()},
       {"position", v.position()}, {"extent", v.extent()}, {"heading", v.heading()}, {"velocity", v.velocity()},
       {"acceleration", v.acceleration()}, {"yaw_rate", v.yaw_rate()}, {"covariance", v.covariance()},
       {"predictions", v.predictions()}};
}
void to_json(json& j, const ObjectList_& v) { j = {{"header", v.header()}, {"objects", v.objects()}}; }
void to_json(json& j, const DrivingArea_& v) {
  j = {{"header", v.header()}, {"route_revision", v.route_revision()}, {"left", v.left()}, {"right", v.right()},
       {"speed_limit", v.speed_limit()}};
}
void to_json(json& j, const Waypoint_& v) {
  j = {{"x", v.x()}, {"y", v.y()}, {"heading", v.heading()}, {"has_heading", v.has_heading()},
       {"lanelet_id", v.lanelet_id()}};
}
void to_json(json& j, const MissionRequest_& v) {
  j = {{"header", v.header()}, {"mission_id", v.mission_id()}, {"kind", v.kind()},
       {"goals", v.goals()},   {"source", v.source()},         {"sequence_number", v.sequence_number()}};
}
void to_json(json& j, const MissionStatus_& v) {
  j = {{"header", v.header()}, {"mission_id", v.mission_id()}, {"state", v.state()}, {"reason", v.reason()},
       {"goals_reached", v.goals_reached()}, {"goals_total", v.goals_total()}, {"remaining_m", v.remaining_m()}};
}
void to_json(json& j, const RouteSegment_& v) {
  j = {{"lanelet_id", v.lanelet_id()}, {"change_after", v.change_after()}, {"length", v.length()}};
}
void to_json(json& j, const Route_& v) {
  j = {{"header", v.header()}, {"mission_id", v.mission_id()}, {"revision", v.revision()},
       {"segments", v.segments()}, {"length", v.length()}, {"has_goal", v.has_goal()}, {"goal", v.goal()}};
}
void to_json(json& j, const OperatorCommand_& v) {
  j = {{"header", v.header()}, {"command", v.command()}, {"source", v.source()}, {"reason", v.reason()},
       {"sequence_number", v.sequence_number()}};
}
void to_json(json& j, const CommandStatus_& v) {
  j = {{"header", v.header()}, {"topic", v.topic()},       {"source", v.source()},
       {"sequence_number", v.sequence_number()}, {"accepted", v.accepted()}, {"reason", v.reason()}};
}
void to_json(json& j, const VehicleState_& v) {
  j = {{"header", v.header()}, {"speed", v.speed()}, {"acceleration", v.acceleration()}, {"yaw_rate", v.yaw_rate()},
       {"front_steering", v.front_steering()}, {"rear_steering", v.rear_steering()}, {"odometer", v.odometer()},
       {"autonomous", v.autonomous()}};
}
void to_json(json& j, const MapInfo_& v) {
  j = {{"header", v.header()}, {"source", v.source()}, {"projection", v.projection()}, {"origin", v.origin()},
       {"lanelets", v.lanelets()}, {"areas", v.areas()}, {"regulatory_elements", v.regulatory_elements()},
       {"warnings", v.warnings()}, {"errors", v.errors()}, {"min", v.min()}, {"max", v.max()}};
}
void to_json(json& j, const ControlCommand_& v) {
  j = {{"header", v.header()}, {"mode", v.mode()}, {"curvature", v.curvature()},
       {"front_steering", v.front_steering()}, {"rear_steering", v.rear_steering()},
       {"acceleration", v.acceleration()}, {"velocity", v.velocity()}, {"emergency_stop", v.emergency_stop()}};
}
}  // namespace onestack_msgs::msg::dds_

namespace onestack::dds::detail {
#define ONESTACK_DDS_JSON(T) \
  json to_json_of(const T& v) { return json(v); }
ONESTACK_DDS_JSON(ros::PoseStamped)
ONESTACK_DDS_JSON(ros::Odometry)
ONESTACK_DDS_JSON(ros::OccupancyGrid)
ONESTACK_DDS_JSON(ros::PointCloud2)
ONESTACK_DDS_JSON(ros::DiagnosticArray)
ONESTACK_DDS_JSON(ros::Curvepoints)
ONESTACK_DDS_JSON(ros::ObjectList)
ONESTACK_DDS_JSON(ros::DrivingArea)
ONESTACK_DDS_JSON(ros::MissionRequest)
ONESTACK_DDS_JSON(ros::MissionStatus)
ONESTACK_DDS_JSON(ros::Route)
ONESTACK_DDS_JSON(ros::OperatorCommand)
ONESTACK_DDS_JSON(ros::VehicleState)
ONESTACK_DDS_JSON(ros::ControlCommand)
ONESTACK_DDS_JSON(ros::MapInfo)
ONESTACK_DDS_JSON(ros::TFMessage)
ONESTACK_DDS_JSON(ros::CommandStatus)
#undef ONESTACK_DDS_JSON
}  // namespace onestack::dds::detail
