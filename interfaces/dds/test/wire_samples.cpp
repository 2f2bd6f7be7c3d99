// Writes one serialized CDR sample per bridged DDS type (exactly the bytes Fast DDS puts on
// the wire) with the field values we expect, for an independent decoder to check:
//   <dir>/<pkg>_msg_<Type>.cdr   payload incl. the 4-byte encapsulation header
//   <dir>/<pkg>_msg_<Type>.json  {"type": "<pkg>/msg/<Type>", "expected": {...every field...}}
#include <cmath>
#include <filesystem>
#include <set>
#include <vector>
#include <fstream>
#include <iostream>

#include "onestack/dds/convert.hpp"

using namespace onestack;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

std::set<std::string> g_emitted;

// `repeats_allowed`: regexes of field paths (after the type) whose value may repeat another
// field's because the conversion fixes it (hardware ids, point field layouts); every other
// value in a sample is distinct, so the decoder would notice two swapped fields.
template <class PubSub, class T>
void emit(const fs::path& dir, const T& sample, json expected_override = nullptr,
          std::vector<std::string> repeats_allowed = {}) {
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
  std::ofstream(dir / (stem + ".json"))
      << json{{"type", info->ros_name}, {"expected", expected}, {"repeats_allowed", repeats_allowed}}.dump(1) << "\n";
  g_emitted.insert(std::string(info->ros_name));
}

// A unit quaternion with four different components.
msgs::Quaternion tilted(double k) {
  const double x = 0.11 * k, y = -0.23 * k, z = 0.37 * k;
  return {std::sqrt(1 - x * x - y * y - z * z), x, y, z};
}

msgs::Pose pose() {
  msgs::Pose p;
  p.stamp = runtime::Time(1'700'000'123'456'789'000LL);
  p.pose.position = {12.5, -3.25, 0.125};
  p.pose.orientation = tilted(1);
  p.linear_velocity = {4.5, 0.375, -0.0625};
  p.angular_velocity = {0.03125, -0.046875, -0.1875};
  for (int i = 0; i < 36; ++i) p.covariance[i] = 100 + i * 0.5;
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
    // onestack's pose has no twist covariance: zeros.
    emit<nav_msgs::msg::dds_::Odometry_PubSubType>(dir, dds::to_odometry(pose()), nullptr, {R"(\.twist\.covariance\[\d+\])"});
    auto tf = dds::to_tf_static({{"lidar_0", 3.7, 0.26, 0.45, 0.135, -0.0725, 1.05}, {"lidar_1", -0.8, -0.85, 0.55, 0.021, 0.043, 2.5}},
                                runtime::Time(1'234'000'000'567));
    tf.transforms().push_back(dds::to_tf(pose()).transforms().front());
    // The mounts' common stamp and parent frame are one value by design.
    emit<tf2_msgs::msg::dds_::TFMessage_PubSubType>(dir, tf, nullptr,
                                                    {R"(\.transforms\[[12]\]\.header\.(stamp\..*|frame_id))",
                                                     R"(\.transforms\[2\]\.child_frame_id)"});

    runtime::DiagnosticSummary d;
    d.stamp = runtime::Time(5'000'000'017);
    d.components.push_back({"planner", runtime::Level::kWarn, "slow", {{"cycle_ms", "12.5"}, {"ünïcode", "ok"}}});
    d.components.push_back({"guard", runtime::Level::kStale, "no input", {}});
    d.topics.push_back({"localization/pose", "localization", 500, 49.9, 0.25, 0.01, runtime::Level::kError, "late"});
    // Every status names the same hardware; the frame id is empty, as ROS's aggregator sends it.
    emit<diagnostic_msgs::msg::dds_::DiagnosticArray_PubSubType>(dir, dds::to_dds(d), nullptr,
                                                                 {R"(\.status\[[12]\]\.hardware_id)"});

    msgs::PointCloud cloud;
    cloud.stamp = runtime::Time(2'000'000'131);
    cloud.sensor_id = 3;
    for (int i = 0; i < 5; ++i)
      cloud.points.push_back({1.5f * i, -0.5f * i, 0.25f, 0.75f, static_cast<std::uint16_t>(i), 0x8001});
    auto pc2 = dds::to_dds(cloud);
    // The point layout (datatype, count per field) is fixed by the conversion; data is bytes.
    emit<sensor_msgs::msg::dds_::PointCloud2_PubSubType>(
        dir, pc2, {{"data", pc2.data()}},
        {R"(\.fields\[\d\]\.(datatype|count))", R"(\.height)"});

    msgs::OccupancyGrid grid;
    grid.stamp = runtime::Time(3'000'000'029);
    grid.resolution = 0.35;
    grid.width = 4, grid.height = 2;
    grid.origin.position = {-10.5, 5.5, 0.0875};
    grid.origin.orientation = tilted(0.5);
    grid.cells = {0, 10, 126, 252, 253, 254, 255, 0};
    auto og = dds::to_dds(grid);
    json cells = json::array();
    for (char c : og.data()) cells.push_back(static_cast<int>(static_cast<signed char>(c)));
    // map_load_time is the grid's stamp by design.
    emit<nav_msgs::msg::dds_::OccupancyGrid_PubSubType>(dir, og, {{"data", cells}}, {R"(\.info\.map_load_time\..*)"});

    msgs::Curvepoints cp;
    cp.stamp = runtime::Time(4'000'000'041);
    cp.generation = 0x1'0000'0001ULL;  // beyond 32 bits
    cp.spacing = 0.75;
    cp.car_index = 1;
    cp.reference = {48.1, 11.5, 520};
    for (int i = 0; i < 3; ++i)
      cp.push_back({0.7 + 0.75 * i, 2.25 + 0.3 * i, 0.05 + 0.1 * i, 0.013 + 0.01 * i, 5.3 - i, -0.45 - 0.2 * i});
    emit<onestack_msgs::msg::dds_::Curvepoints_PubSubType>(dir, dds::to_dds(cp));

    msgs::ObjectList ol;
    ol.stamp = runtime::Time(16'000'000'053);
    for (int k = 0; k < 2; ++k) {
      msgs::Object o;
      o.id = 42 + k;
      o.classification = k == 0 ? msgs::ObjectClass::kPedestrian : msgs::ObjectClass::kCar;
      o.class_confidence = 0.91 - 0.1 * k;
      o.position = {3.3 + k, 4.4 + k, 0.95 + k};
      o.extent = {0.61 + k, 0.67 + k, 1.81 + k};
      o.heading = 1.53 + k, o.velocity = 1.27 + k, o.acceleration = -0.11 - k, o.yaw_rate = 0.023 + k;
      for (int i = 0; i < 25; ++i) o.covariance[i] = 200 + 30 * k + i;
      if (k == 0) o.predictions.push_back({0.83, {{0.5, 3.35, 4.45, 1.55, 1.29}, {1.5, 3.15, 5.25, 1.57, 1.31}}});
      ol.objects.push_back(o);
    }
    emit<onestack_msgs::msg::dds_::ObjectList_PubSubType>(dir, dds::to_dds(ol));

    msgs::DrivingArea da;
    da.stamp = runtime::Time(7'000'000'067);
    da.route_revision = 9;
    da.left = {{0.15, 1.75}, {10.25, 1.85}};
    da.right = {{0.35, -1.65}, {10.45, -1.95}};
    da.speed_limit = {13.9, 8.3};
    // Boundary points are 2-D: their z is 0 by design.
    emit<onestack_msgs::msg::dds_::DrivingArea_PubSubType>(dir, dds::to_dds(da), nullptr,
                                                           {R"(\.(left|right)\[\d\]\.z)"});

    msgs::MissionRequest mr;
    mr.stamp = runtime::Time(8'000'000'071);
    mr.mission_id = "delivery-7";
    mr.kind = msgs::MissionRequest::Kind::kAppend;
    mr.goals = {{150.5, 118.25, 0.0, false, 17}, {10.75, -5.5, 1.57, true, 4984315}};
    auto mrd = dds::to_dds(mr);
    mrd.source("console-3");
    mrd.sequence_number(0x2'0000'0005ULL);
    // A goal without a heading carries heading 0.
    emit<onestack_msgs::msg::dds_::MissionRequest_PubSubType>(dir, mrd);

    msgs::MissionStatus ms;
    ms.stamp = runtime::Time(9'000'000'083);
    ms.mission_id = "delivery-8";
    ms.state = msgs::MissionStatus::State::kDriving;
    ms.reason = "replanned";
    ms.goals_reached = 1, ms.goals_total = 3, ms.remaining_m = 123.5;
    emit<onestack_msgs::msg::dds_::MissionStatus_PubSubType>(dir, dds::to_dds(ms));

    msgs::Route r;
    r.stamp = runtime::Time(10'000'000'097);
    r.mission_id = "delivery-9";
    r.revision = 3;
    r.segments = {{1001, msgs::RouteSegment::Change::kLeft, 25.5}, {-7, msgs::RouteSegment::Change::kNone, 10.125}};
    r.length = 35.625;
    r.has_goal = true;
    r.goal = {150.5, 118.75};
    // The goal is 2-D: z 0 by design.
    emit<onestack_msgs::msg::dds_::Route_PubSubType>(dir, dds::to_dds(r), nullptr, {R"(\.goal\.z)"});

    msgs::OperatorCommand oc;
    oc.stamp = runtime::Time(11'000'000'101);
    oc.command = msgs::OperatorCommand::Kind::kStop;
    oc.source = "console";
    oc.reason = "pedestrian on the track";
    auto ocd = dds::to_dds(oc);
    ocd.sequence_number(0x3'0000'0007ULL);
    emit<onestack_msgs::msg::dds_::OperatorCommand_PubSubType>(dir, ocd);

    dds::ros::CommandStatus st;
    st.header().stamp(dds::to_ros_time(runtime::Time(15'000'000'103)));
    st.header().frame_id("status");
    st.topic("operator/command");
    st.source("console-4");
    st.sequence_number(0x4'0000'0011ULL);
    st.accepted(false);
    st.reason("stale");
    emit<onestack_msgs::msg::dds_::CommandStatus_PubSubType>(dir, st);

    msgs::VehicleState vs;
    vs.stamp = runtime::Time(12'000'000'107);
    vs.speed = 8.5, vs.acceleration = -0.5, vs.yaw_rate = 0.1, vs.front_steering = 0.05, vs.rear_steering = -0.02;
    vs.odometer = 1234.5, vs.autonomous = true;
    emit<onestack_msgs::msg::dds_::VehicleState_PubSubType>(dir, dds::to_dds(vs));

    msgs::ControlCommand cc;
    cc.stamp = runtime::Time(13'000'000'109);
    cc.mode = msgs::ControlCommand::Mode::kAxleSteering;
    cc.curvature = 0.02, cc.front_steering = 0.1, cc.rear_steering = -0.05, cc.acceleration = 1.5, cc.velocity = 10;
    cc.emergency_stop = true;
    emit<onestack_msgs::msg::dds_::ControlCommand_PubSubType>(dir, dds::to_dds(cc));

    map::LaneletMap m;
    m.stamp = runtime::Time(14'000'000'113);
    m.source = "maps/town_right.osm";
    m.projection = "local_xy";
    m.origin = {49.0, 8.4, 115};
    m.points = {{1, -5.5, 2.5, 0.25, 0, 0}, {2, 120.0, 80.5, -1.0, 0, 0}};
    // An empty map: its element and issue counts are all 0.
    emit<onestack_msgs::msg::dds_::MapInfo_PubSubType>(
        dir, dds::to_dds(m), nullptr, {R"(\.(lanelets|areas|regulatory_elements|errors|warnings))"});
    for (const auto& t : dds::type_registry())
      if (!g_emitted.count(std::string(t.ros_name))) throw std::runtime_error("no sample of " + std::string(t.ros_name));
  } catch (const std::exception& e) {
    std::cerr << "dds_wire_samples: " << e.what() << "\n";
    return 1;
  }
  std::cout << "wrote " << g_emitted.size() << " samples (every registered type) to " << dir << "\n";
  return 0;
}
