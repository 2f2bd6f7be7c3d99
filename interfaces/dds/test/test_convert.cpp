#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>

#include "onestack/dds/convert.hpp"
#include "onestack/dds/guarded_type.hpp"
#include "onestack/dds/participant.hpp"
#include "dds_corpus.hpp"

using namespace onestack;
using eprosima::fastrtps::rtps::SerializedPayload_t;

namespace {

template <class PubSub, class Dds, class Msg>
std::string decode(const std::vector<std::uint8_t>& bytes, dds::Precheck precheck) {
  dds::DecodeFailures failures;
  dds::GuardedType<PubSub> type(&failures, precheck);
  SerializedPayload_t payload(static_cast<std::uint32_t>(bytes.size()));
  if (!bytes.empty()) std::memcpy(payload.data, bytes.data(), bytes.size());
  payload.length = static_cast<std::uint32_t>(bytes.size());
  Dds sample;
  if (!type.deserialize(&payload, &sample)) return failures.last();
  Msg msg;
  return dds::from_dds(sample, msg);
}

template <class PubSub, class T>
std::vector<std::uint8_t> serialize(T sample) {
  PubSub type;
  SerializedPayload_t payload(type.getSerializedSizeProvider(&sample)());
  REQUIRE(type.serialize(&sample, &payload));
  return {payload.data, payload.data + payload.length};
}

}  // namespace

TEST_CASE("every sample of the malformed inbound corpus is refused with its reason") {
  const auto entries = test::dds_malformed_corpus(ONESTACK_SOURCE_DIR);
  REQUIRE(entries.size() >= 19);
  for (const auto& e : entries) {
    INFO(e.name);
    std::string why;
    if (e.topic == "mission/request")
      why = decode<onestack_msgs::msg::dds_::MissionRequest_PubSubType, dds::ros::MissionRequest, msgs::MissionRequest>(
          e.bytes, &dds::precheck_mission_request);
    else if (e.topic == "operator/command")
      why = decode<onestack_msgs::msg::dds_::OperatorCommand_PubSubType, dds::ros::OperatorCommand,
                   msgs::OperatorCommand>(e.bytes, nullptr);
    else
      FAIL("unknown topic " << e.topic);
    INFO("reason: " << why);
    CHECK_FALSE(why.empty());
    CHECK(why.find(e.expect) != std::string::npos);
  }
}

TEST_CASE("a valid mission request round-trips through CDR and validation") {
  msgs::MissionRequest m;
  m.mission_id = "ok-1";
  m.kind = msgs::MissionRequest::Kind::kNew;
  m.goals = {{150, 118.25, 0, false, 0}, {-20, 3, 1.5, true, 77}};
  const auto bytes = serialize<onestack_msgs::msg::dds_::MissionRequest_PubSubType>(dds::to_dds(m));
  CHECK(decode<onestack_msgs::msg::dds_::MissionRequest_PubSubType, dds::ros::MissionRequest, msgs::MissionRequest>(
            bytes, &dds::precheck_mission_request) == "");
  dds::ros::MissionRequest d = dds::to_dds(m);
  msgs::MissionRequest back;
  REQUIRE(dds::from_dds(d, back) == "");
  REQUIRE(back.goals.size() == 2);
  CHECK(back.goals[1].lanelet_id == 77);
  CHECK(back.goals[1].has_heading);
  CHECK(back.goals[0].x == 150);
  // A cancel needs no goals.
  m.kind = msgs::MissionRequest::Kind::kCancel;
  m.goals.clear();
  d = dds::to_dds(m);
  CHECK(dds::from_dds(d, back) == "");
  CHECK(back.kind == msgs::MissionRequest::Kind::kCancel);
}

TEST_CASE("outbound conversions keep ROS 2 semantics") {
  SECTION("time: seconds and nanoseconds, also before the epoch") {
    const auto t = dds::to_ros_time(runtime::Time(-1));
    CHECK(t.sec() == -1);
    CHECK(t.nanosec() == 999'999'999u);
    CHECK(dds::from_ros_time(t) == runtime::Time(-1));
    CHECK(dds::from_ros_time(dds::to_ros_time(runtime::Time(1'700'000'000'123'456'789))) ==
          runtime::Time(1'700'000'000'123'456'789));
  }
  SECTION("tf: the vehicle in the map, the mounts on the vehicle (R = Rz(yaw) Ry(pitch) Rx(roll))") {
    msgs::Pose p;
    p.stamp = runtime::Time(2'500'000'000);
    p.pose.position = {10, -4, 0.5};
    p.pose.orientation = msgs::Quaternion::from_yaw(0.3);
    CHECK(dds::to_tf(p).transforms().empty());  // not valid (yet): no transform
    p.valid = true;
    const auto tf = dds::to_tf(p);
    REQUIRE(tf.transforms().size() == 1);
    const auto& t = tf.transforms()[0];
    CHECK(t.header().frame_id() == "map");
    CHECK(t.child_frame_id() == "base_link");
    CHECK(t.header().stamp().sec() == 2);
    CHECK(t.header().stamp().nanosec() == 500'000'000u);
    CHECK(t.transform().translation().x() == 10);
    CHECK(t.transform().translation().y() == -4);
    CHECK(t.transform().rotation().z() == Approx(std::sin(0.15)));

    const double roll = 0.4, pitch = -0.3, yaw = 2.0;
    const auto st = dds::to_tf_static({{"lidar_0", 3.7, 0, 0.45, 0, 0, M_PI / 3}, {"lidar_1", 1, 2, 3, roll, pitch, yaw}},
                                      runtime::Time(0));
    REQUIRE(st.transforms().size() == 2);
    const auto& a = st.transforms()[0];
    CHECK(a.header().frame_id() == "base_link");
    CHECK(a.child_frame_id() == "lidar_0");
    CHECK(a.transform().translation().x() == 3.7);
    CHECK(a.transform().translation().z() == 0.45);
    CHECK(a.transform().rotation().w() == Approx(std::cos(M_PI / 6)));
    CHECK(a.transform().rotation().z() == Approx(std::sin(M_PI / 6)));
    CHECK(a.transform().rotation().x() == Approx(0).margin(1e-12));
    // The quaternion rotates a vector as Rz(yaw) Ry(pitch) Rx(roll) does.
    const auto& q = st.transforms()[1].transform().rotation();
    const double w = q.w(), x = q.x(), y = q.y(), z = q.z();
    CHECK(w * w + x * x + y * y + z * z == Approx(1));
    const double v[3] = {0.3, -1.2, 2.0};
    const double qm[3][3] = {{1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)},
                             {2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)},
                             {2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)}};
    const double cr = std::cos(roll), sr = std::sin(roll), cp = std::cos(pitch), sp = std::sin(pitch),
                 cy = std::cos(yaw), sy = std::sin(yaw);
    const double rx[3] = {v[0], cr * v[1] - sr * v[2], sr * v[1] + cr * v[2]};
    const double ry[3] = {cp * rx[0] + sp * rx[2], rx[1], -sp * rx[0] + cp * rx[2]};
    const double rz[3] = {cy * ry[0] - sy * ry[1], sy * ry[0] + cy * ry[1], ry[2]};
    for (int i = 0; i < 3; ++i)
      CHECK(qm[i][0] * v[0] + qm[i][1] * v[1] + qm[i][2] * v[2] == Approx(rz[i]).margin(1e-12));
  }
  SECTION("costs become occupancy: free 0, lethal 100, unknown -1") {
    msgs::OccupancyGrid g;
    g.width = 5, g.height = 1;
    g.cells = {0, 126, 253, 254, 255};
    const auto o = dds::to_dds(g);
    REQUIRE(o.data().size() == 5);
    CHECK(int(o.data()[0]) == 0);
    CHECK(int(o.data()[1]) == 49);
    CHECK(int(o.data()[2]) == 99);
    CHECK(int(o.data()[3]) == 100);
    CHECK(int(o.data()[4]) == -1);
    CHECK(o.info().width() == 5);
  }
  SECTION("point clouds: 20-byte points, six fields, the sensor's frame") {
    msgs::PointCloud c;
    c.sensor_id = 2;
    c.points = {{1, 2, 3, 0.5f, 7, 0}, {-1, NAN, 0, 0, 0, 0}};
    const auto p = dds::to_dds(c);
    CHECK(p.header().frame_id() == "lidar_2");
    CHECK(p.point_step() == 20);
    CHECK(p.width() == 2);
    CHECK(p.data().size() == 40);
    REQUIRE(p.fields().size() == 6);
    CHECK(p.fields()[4].name() == "ring");
    CHECK(p.fields()[4].offset() == 16);
    CHECK_FALSE(p.is_dense());
    float y;
    std::memcpy(&y, p.data().data() + 4, 4);
    CHECK(y == 2.0f);
  }
  SECTION("diagnostics: components, then one status per watched topic, ROS levels") {
    runtime::DiagnosticSummary s;
    s.components.push_back({"planner", runtime::Level::kError, "boom", {{"k", "v"}}});
    s.topics.push_back({"localization/pose", "localization", 10, 49.5, 0.2, 0.01, runtime::Level::kStale, "late"});
    const auto a = dds::to_dds(s);
    REQUIRE(a.status().size() == 2);
    CHECK(a.status()[0].level() == 2);
    CHECK(a.status()[0].values()[0].key() == "k");
    CHECK(a.status()[1].name() == "topic localization/pose");
    CHECK(a.status()[1].level() == 3);
    CHECK(a.status()[1].values()[2].value() == "49.50");
  }
  SECTION("curvepoints carry only the valid points") {
    msgs::Curvepoints t;
    t.push_back({0, 0, 0, 0, 3, 0});
    t.push_back({0.5, 0, 0, 0, 3, 0});
    CHECK(dds::to_dds(t).points().size() == 2);
  }
}

TEST_CASE("names and domains follow the ROS 2 conventions") {
  CHECK(dds::ros_topic("localization/pose") == "rt/localization/pose");
  CHECK(dds::ros_topic("sensors/lidar/0") == "rt/sensors/lidar_0");  // a token may not start with a digit
  CHECK(dds::ros_topic("sensors/lidar/12/raw") == "rt/sensors/lidar_12/raw");
  CHECK(dds::ros_name_problem("/sensors/lidar_0") == "");
  CHECK(dds::ros_name_problem("/a/B_c9") == "");
  CHECK_THAT(dds::ros_name_problem("/sensors/lidar/0"), Catch::Contains("starts with a digit ('0')"));
  CHECK_THAT(dds::ros_name_problem(""), Catch::Contains("empty"));
  CHECK_THAT(dds::ros_name_problem("a/b"), Catch::Contains("absolute"));
  CHECK_THAT(dds::ros_name_problem("/a/"), Catch::Contains("ends with '/'"));
  CHECK_THAT(dds::ros_name_problem("/"), Catch::Contains("ends with '/'"));
  CHECK_THAT(dds::dds_name_problem("rt/"), Catch::Contains("ends with '/'"));
  CHECK_THAT(dds::ros_name_problem("/a//b"), Catch::Contains("'//'"));
  CHECK_THAT(dds::ros_name_problem("/a-b"), Catch::Contains("'-'"));
  CHECK_THAT(dds::ros_name_problem("/" + std::string(dds::kMaxRosTopicLength, 'a')), Catch::Contains("longer"));
  CHECK(dds::ros_name_problem("/" + std::string(dds::kMaxRosTopicLength - 1, 'a')) == "");
  CHECK(dds::dds_name_problem("rt/sensors/lidar_0") == "");
  CHECK_THAT(dds::dds_name_problem("sensors/lidar_0"), Catch::Contains("rt/"));
  CHECK_THAT(dds::dds_name_problem("rt/sensors/lidar/0"), Catch::Contains("digit"));
  CHECK(dds::onestack_topic("rt/mission/status") == "mission/status");
  CHECK(dds::edge_dds_name("map") == "rt/map/info");
  CHECK(dds::edge_dds_name("diagnostics/summary") == "rt/diagnostics");  // where ROS's aggregator listens
  CHECK(dds::edge_dds_name("sensors/lidar/4") == "rt/sensors/lidar_4");
  for (const char* t : {"map", "diagnostics/summary", "sensors/lidar/4", "sensors/lidar/12", "localization/pose"})
    CHECK(dds::onestack_topic(dds::edge_dds_name(t)) == t);  // the inverse
  CHECK(dds::onestack_topic("rt/sensors/lidar_x") == "sensors/lidar_x");
  CHECK(dds::onestack_topic("ros_discovery_info") == "");
  const auto* t = dds::find_type("nav_msgs/msg/Odometry");
  REQUIRE(t);
  CHECK(t->dds_name == "nav_msgs::msg::dds_::Odometry_");
  std::unique_ptr<eprosima::fastdds::dds::TopicDataType> type(t->make_type());
  CHECK(std::string(type->getName()) == "nav_msgs::msg::dds_::Odometry_");
  dds::ParticipantOptions far;
  far.domain = 300;
  CHECK_THROWS_WITH(dds::create_participant(far), Catch::Contains("0..232"));
  dds::ParticipantOptions bad;
  bad.transport.interfaces = {"eth0"};
  CHECK_THROWS_WITH(dds::create_participant(bad), Catch::Contains("not a unicast IPv4 address"));
}
