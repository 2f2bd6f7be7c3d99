// Writes one serialized CDR sample per bridged DDS type (exactly the bytes Fast DDS puts on
// the wire) with the field values we expect, for an independent decoder to check:
//   <dir>/<pkg>_msg_<Type>.cdr   payload incl. the 4-byte encapsulation header
//   <dir>/<pkg>_msg_<Type>.json  {"type": "<pkg>/msg/<Type>", "expected": {...every field...}}
#include <filesystem>
#include <fstream>
#include <iostream>

#include "onestack/dds/convert.hpp"

using namespace onestack;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

template <class PubSub, class T>
void emit(const fs::path& dir, const T& sample, json expected_override = nullptr) {
  PubSub type;
  const dds::TypeInfo* info = dds::find_type(type.getName());
  if (!info) throw std::runtime_error(std::string("not in the registry: ") + type.getName());
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(const_cast<T*>(&sample))());
  if (!type.serialize(const_cast<T*>(&sample), &payload)) throw std::runtime_error("serialize failed");
  std::string stem(info->ros_name);
  for (auto& c : stem)
    if (c == '/') c = '_';
  std::ofstream(dir / (stem + ".cdr"), std::ios::binary).write(reinterpret_cast<const char*>(payload.data), payload.length);
  json expected = info->to_json(&sample);
  if (!expected_override.is_null()) expected.update(expected_override);
  std::ofstream(dir / (stem + ".json")) << json{{"type", info->ros_name}, {"expected", expected}}.dump(1) << "\n";
}

msgs::Pose pose() {
  msgs::Pose p;
  p.stamp = runtime::Time(1'700'000'123'456'789'000LL);
  p.pose.position = {12.5, -3.25, 0.125};
  p.pose.orientation = msgs::Quaternion::from_yaw(0.7);
  p.linear_velocity = {4.5, 0.25, 0};
  p.angular_velocity = {0, 0, -0.125};
  for (int i = 0; i < 36; ++i) p.covariance[i] = i * 0.5 - 3;
  p.valid = true;
  return p;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: dds_wire_samples OUTDIR\n";
    return 2;
  }
  const fs::path dir = argv[1];
  fs::create_directories(dir);
  try {
    emit<geometry_msgs::msg::dds_::PoseStamped_PubSubType>(dir, dds::to_pose_stamped(pose()));
    emit<nav_msgs::msg::dds_::Odometry_PubSubType>(dir, dds::to_odometry(pose()));
    auto tf = dds::to_tf_static({{"lidar_0", 3.7, 0.25, 0.45, 0.125, -0.0625, 1.0}, {"lidar_1", -0.8, -0.85, 0.5, 0, 0, 2.5}},
                                runtime::Time(1'234'000'000'567));
    tf.transforms().push_back(dds::to_tf(pose()).transforms().front());
    emit<tf2_msgs::msg::dds_::TFMessage_PubSubType>(dir, tf);

    runtime::DiagnosticSummary d;
    d.stamp = runtime::Time(5'000'000'001);
    d.components.push_back({"planner", runtime::Level::kWarn, "slow", {{"cycle_ms", "12.5"}, {"ünïcode", "ok"}}});
    d.components.push_back({"guard", runtime::Level::kStale, "", {}});
    d.topics.push_back({"localization/pose", "localization", 500, 49.9, 0.25, 0.01, runtime::Level::kOk, ""});
    emit<diagnostic_msgs::msg::dds_::DiagnosticArray_PubSubType>(dir, dds::to_dds(d));

    msgs::PointCloud cloud;
    cloud.stamp = runtime::Time(2'000'000'000);
    cloud.sensor_id = 3;
    for (int i = 0; i < 5; ++i)
      cloud.points.push_back({1.5f * i, -0.5f * i, 0.25f, 0.75f, static_cast<std::uint16_t>(i), 0x8001});
    auto pc2 = dds::to_dds(cloud);
    emit<sensor_msgs::msg::dds_::PointCloud2_PubSubType>(dir, pc2, {{"data", pc2.data()}});

    msgs::OccupancyGrid grid;
    grid.stamp = runtime::Time(3'000'000'000);
    grid.resolution = 0.25;
    grid.width = 4, grid.height = 2;
    grid.origin.position = {-10, 5, 0};
    grid.cells = {0, 10, 126, 252, 253, 254, 255, 0};
    auto og = dds::to_dds(grid);
    json cells = json::array();
    for (char c : og.data()) cells.push_back(static_cast<int>(static_cast<signed char>(c)));
    emit<nav_msgs::msg::dds_::OccupancyGrid_PubSubType>(dir, og, {{"data", cells}});

    msgs::Curvepoints cp;
    cp.stamp = runtime::Time(4'000'000'000);
    cp.generation = 0x1'0000'0001ULL;  // beyond 32 bits
    cp.spacing = 0.5;
    cp.car_index = 1;
    cp.reference = {48.1, 11.5, 520};
    for (int i = 0; i < 3; ++i) cp.push_back({0.5 * i, 0, 0, 0.01 * i, 5.0 - i, -0.5});
    emit<onestack_msgs::msg::dds_::Curvepoints_PubSubType>(dir, dds::to_dds(cp));

    msgs::ObjectList ol;
    ol.stamp = runtime::Time(6'000'000'000);
    msgs::Object o;
    o.id = 42;
    o.classification = msgs::ObjectClass::kPedestrian;
    o.class_confidence = 0.9;
    o.position = {3, 4, 0.9};
    o.extent = {0.6, 0.6, 1.8};
    o.heading = 1.5, o.velocity = 1.25, o.acceleration = -0.1, o.yaw_rate = 0.02;
    for (int i = 0; i < 25; ++i) o.covariance[i] = i;
    o.predictions.push_back({0.8, {{0, 3, 4, 1.5, 1.25}, {1, 3.1, 5.2, 1.5, 1.25}}});
    ol.objects = {o, o};
    ol.objects[1].id = 43;
    ol.objects[1].predictions.clear();
    emit<onestack_msgs::msg::dds_::ObjectList_PubSubType>(dir, dds::to_dds(ol));

    msgs::DrivingArea da;
    da.stamp = runtime::Time(7'000'000'000);
    da.route_revision = 9;
    da.left = {{0, 1.75}, {10, 1.75}};
    da.right = {{0, -1.75}, {10, -1.75}};
    da.speed_limit = {13.9, 8.3};
    emit<onestack_msgs::msg::dds_::DrivingArea_PubSubType>(dir, dds::to_dds(da));

    msgs::MissionRequest mr;
    mr.stamp = runtime::Time(8'000'000'000);
    mr.mission_id = "delivery-7";
    mr.kind = msgs::MissionRequest::Kind::kAppend;
    mr.goals = {{150, 118.25, 0, false, 0}, {10, -5, 1.57, true, 4984315}};
    emit<onestack_msgs::msg::dds_::MissionRequest_PubSubType>(dir, dds::to_dds(mr));

    msgs::MissionStatus ms;
    ms.stamp = runtime::Time(9'000'000'000);
    ms.mission_id = "delivery-7";
    ms.state = msgs::MissionStatus::State::kDriving;
    ms.reason = "";
    ms.goals_reached = 1, ms.goals_total = 2, ms.remaining_m = 123.5;
    emit<onestack_msgs::msg::dds_::MissionStatus_PubSubType>(dir, dds::to_dds(ms));

    msgs::Route r;
    r.stamp = runtime::Time(10'000'000'000);
    r.mission_id = "delivery-7";
    r.revision = 3;
    r.segments = {{1001, msgs::RouteSegment::Change::kLeft, 25.5}, {-7, msgs::RouteSegment::Change::kNone, 10}};
    r.length = 35.5;
    r.has_goal = true;
    r.goal = {150, 118.25};
    emit<onestack_msgs::msg::dds_::Route_PubSubType>(dir, dds::to_dds(r));

    msgs::OperatorCommand oc;
    oc.stamp = runtime::Time(11'000'000'000);
    oc.command = msgs::OperatorCommand::Kind::kStop;
    oc.source = "console";
    oc.reason = "pedestrian on the track";
    emit<onestack_msgs::msg::dds_::OperatorCommand_PubSubType>(dir, dds::to_dds(oc));

    msgs::VehicleState vs;
    vs.stamp = runtime::Time(12'000'000'000);
    vs.speed = 8.5, vs.acceleration = -0.5, vs.yaw_rate = 0.1, vs.front_steering = 0.05, vs.rear_steering = -0.02;
    vs.odometer = 1234.5, vs.autonomous = true;
    emit<onestack_msgs::msg::dds_::VehicleState_PubSubType>(dir, dds::to_dds(vs));

    msgs::ControlCommand cc;
    cc.stamp = runtime::Time(13'000'000'000);
    cc.mode = msgs::ControlCommand::Mode::kAxleSteering;
    cc.curvature = 0.02, cc.front_steering = 0.1, cc.rear_steering = -0.05, cc.acceleration = 1.5, cc.velocity = 10;
    cc.emergency_stop = true;
    emit<onestack_msgs::msg::dds_::ControlCommand_PubSubType>(dir, dds::to_dds(cc));

    map::LaneletMap m;
    m.stamp = runtime::Time(14'000'000'000);
    m.source = "maps/town_right.osm";
    m.projection = "local_xy";
    m.origin = {49.0, 8.4, 115};
    m.points = {{1, -5.5, 2.5, 0.25, 0, 0}, {2, 120.0, 80.5, -1.0, 0, 0}};
    emit<onestack_msgs::msg::dds_::MapInfo_PubSubType>(dir, dds::to_dds(m));
  } catch (const std::exception& e) {
    std::cerr << "dds_wire_samples: " << e.what() << "\n";
    return 1;
  }
  std::cout << "wrote " << dds::type_registry().size() << " samples to " << dir << "\n";
  return 0;
}
