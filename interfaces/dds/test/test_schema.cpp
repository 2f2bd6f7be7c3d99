// ros2msg schemas, the CDR codec, and the conversions back from recorded samples (replay).
#include <catch2/catch.hpp>

#include <cstring>

#include <fastdds/rtps/common/SerializedPayload.h>

#include "onestack/dds/convert.hpp"
#include "onestack/dds/edge.hpp"
#include "onestack/dds/schema.hpp"

namespace {

std::size_t count(const std::string& s, const std::string& what) {
  std::size_t n = 0;
  for (auto p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
  return n;
}

}  // namespace

TEST_CASE("a ros2msg schema holds the type and every type it uses, once each, in order of first use") {
  const std::string s = onestack::dds::ros2msg_schema("geometry_msgs/msg/PoseStamped");
  CHECK(s.rfind("std_msgs/Header header\nPose pose\n", 0) == 0);
  const std::string sep = std::string(80, '=') + "\nMSG: ";
  // Header, its Time, then Pose, its Point and Quaternion.
  const auto header = s.find(sep + "std_msgs/Header\n"), time = s.find(sep + "builtin_interfaces/Time\n"),
             pose = s.find(sep + "geometry_msgs/Pose\n"), point = s.find(sep + "geometry_msgs/Point\n"),
             quat = s.find(sep + "geometry_msgs/Quaternion\n");
  REQUIRE(header != std::string::npos);
  REQUIRE(time != std::string::npos);
  REQUIRE(pose != std::string::npos);
  REQUIRE(point != std::string::npos);
  REQUIRE(quat != std::string::npos);
  CHECK(header < time);
  CHECK(time < pose);
  CHECK(pose < point);
  CHECK(point < quat);
  CHECK(count(s, sep) == 5);
  // A type used twice (Vector3 in Twist's linear and angular) appears once.
  const std::string odom = onestack::dds::ros2msg_schema("nav_msgs/msg/Odometry");
  CHECK(count(odom, sep + "geometry_msgs/Vector3\n") == 1);
  CHECK(count(odom, sep + "std_msgs/Header\n") == 1);
  // Every registered type has one.
  for (const auto& t : onestack::dds::type_registry()) CHECK_NOTHROW(onestack::dds::ros2msg_schema(t.ros_name));
  CHECK_THROWS_WITH(onestack::dds::ros2msg_schema("nope_msgs/msg/Nothing"), Catch::Contains("nope_msgs/msg/Nothing"));
}

TEST_CASE("the CDR codec gives a DataWriter's bytes and reads them back") {
  const auto* type = onestack::dds::find_type("onestack_msgs/msg/VehicleState");
  REQUIRE(type);
  onestack::dds::CdrCodec codec(*type);
  onestack::msgs::VehicleState v;
  v.stamp = onestack::runtime::Time(12'345'678'901);
  v.speed = 3.5, v.acceleration = -0.25, v.yaw_rate = 0.125, v.front_steering = 0.0625, v.rear_steering = -0.03125;
  v.odometer = 1234.5, v.autonomous = true;
  auto sample = onestack::dds::to_dds(v);
  std::vector<std::uint8_t> bytes;
  REQUIRE(codec.encode(&sample, bytes));
  // What Fast DDS itself serializes for a writer.
  onestack_msgs::msg::dds_::VehicleState_PubSubType pubsub;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(pubsub.getSerializedSizeProvider(&sample)());
  REQUIRE(pubsub.serialize(&sample, &payload));
  REQUIRE(bytes.size() == payload.length);
  CHECK(std::memcmp(bytes.data(), payload.data, payload.length) == 0);
  CHECK(bytes[0] == 0x00);  // CDR little-endian encapsulation
  CHECK(bytes[1] == 0x01);

  void* back = codec.new_sample();
  REQUIRE(codec.decode(bytes.data(), bytes.size(), back));
  onestack::msgs::VehicleState out;
  CHECK(onestack::dds::from_dds(*static_cast<onestack::dds::ros::VehicleState*>(back), out).empty());
  CHECK(std::memcmp(&out, &v, sizeof v) == 0);  // every field, padding explicit
  codec.delete_sample(back);

  void* bad = codec.new_sample();
  CHECK_FALSE(codec.decode(bytes.data(), 6, bad));
  CHECK_THAT(codec.reason(), Catch::Contains("onestack_msgs/msg/VehicleState"));
  codec.delete_sample(bad);
}

TEST_CASE("the codec's reused buffer gives Fast DDS's bytes for samples of changing size") {
  const auto* type = onestack::dds::find_type("sensor_msgs/msg/PointCloud2");
  REQUIRE(type);
  onestack::dds::CdrCodec codec(*type);
  sensor_msgs::msg::dds_::PointCloud2_PubSubType pubsub;
  for (const std::size_t n : {5000u, 3u, 0u, 700u}) {  // large, then smaller: the buffer is reused
    onestack::msgs::PointCloud c;
    c.sensor_id = static_cast<std::uint32_t>(n % 7);
    for (std::size_t i = 0; i < n; ++i) c.points.push_back({static_cast<float>(i), 1.0f, 2.0f, 0.5f, 3, 0});
    auto sample = onestack::dds::to_dds(c);
    std::vector<std::uint8_t> bytes;
    REQUIRE(codec.encode(&sample, bytes));
    eprosima::fastrtps::rtps::SerializedPayload_t payload(pubsub.getSerializedSizeProvider(&sample)());
    REQUIRE(pubsub.serialize(&sample, &payload));
    INFO(n << " points");
    REQUIRE(bytes.size() == payload.length);
    CHECK(std::memcmp(bytes.data(), payload.data, payload.length) == 0);
  }
}

TEST_CASE("operator commands from DDS: the recorder's kinds pass, unknown kinds are refused") {
  onestack::msgs::OperatorCommand c;
  c.source = "op";
  for (const auto k : {onestack::msgs::OperatorCommand::Kind::kRecordStart, onestack::msgs::OperatorCommand::Kind::kRecordStop}) {
    c.command = k;
    onestack::msgs::OperatorCommand back;
    CHECK(onestack::dds::from_dds(onestack::dds::to_dds(c), back).empty());
    CHECK(back.command == k);
  }
  auto bad = onestack::dds::to_dds(c);
  bad.command(5);
  onestack::msgs::OperatorCommand back;
  CHECK_THAT(onestack::dds::from_dds(bad, back), Catch::Contains("RECORD_STOP (4)"));
}

TEST_CASE("recorded clouds and poses come back as the messages that were recorded") {
  onestack::msgs::PointCloud c;
  c.stamp = onestack::runtime::Time(5'000'000'123);
  c.sensor_id = 3;
  for (int i = 0; i < 50; ++i)
    c.points.push_back({0.5f * static_cast<float>(i), -0.25f * static_cast<float>(i), 1.5f, 0.1f * static_cast<float>(i),
                        static_cast<std::uint16_t>(i % 4), static_cast<std::uint16_t>(i % 3)});
  onestack::msgs::PointCloud back;
  REQUIRE(onestack::dds::from_dds(onestack::dds::to_dds(c), back).empty());
  CHECK(back.stamp == c.stamp);
  CHECK(back.sensor_id == 3);
  REQUIRE(back.points.size() == c.points.size());
  CHECK(std::memcmp(back.points.data(), c.points.data(), c.points.size() * sizeof(c.points[0])) == 0);

  auto wrong = onestack::dds::to_dds(c);
  wrong.header().frame_id("base_link");
  CHECK_THAT(onestack::dds::from_dds(wrong, back), Catch::Contains("frame_id"));
  wrong = onestack::dds::to_dds(c);
  wrong.fields()[4].datatype(7);
  CHECK_THAT(onestack::dds::from_dds(wrong, back), Catch::Contains("fields[4]"));
  wrong = onestack::dds::to_dds(c);
  wrong.data().pop_back();
  CHECK_THAT(onestack::dds::from_dds(wrong, back), Catch::Contains("layout"));

  onestack::msgs::Pose p;
  p.stamp = onestack::runtime::Time(7'250'000'000);
  p.pose.position = {10.5, -3.25, 0.125};
  p.pose.orientation = onestack::msgs::Quaternion::from_yaw(0.7);
  p.linear_velocity = {4.0, 0.1, 0.0};
  p.angular_velocity = {0.0, 0.0, 0.2};
  for (std::size_t i = 0; i < 36; ++i) p.covariance[i] = 0.01 * static_cast<double>(i + 1);
  p.reference = {49.0, 8.4, 115.0};
  p.valid = true;
  onestack::msgs::Pose q;
  q.reference = p.reference;  // not carried: the replay source sets it from the channel
  REQUIRE(onestack::dds::from_dds(onestack::dds::to_odometry(p), q).empty());
  CHECK(std::memcmp(&q, &p, sizeof p) == 0);
  auto odom = onestack::dds::to_odometry(p);
  odom.child_frame_id("lidar_0");
  CHECK_THAT(onestack::dds::from_dds(odom, q), Catch::Contains("base_link"));
}

TEST_CASE("the edge table names a DDS form for every bridged topic type, a pose three") {
  std::vector<std::string> names;
  CHECK(onestack::dds::with_edge_message(onestack::msgs::Pose::kTypeName, [&]<class Msg>() {
    onestack::dds::for_each_edge_form<Msg>("rt/localization/pose",
                                           [&]<class PubSub>(const std::string& n, auto) { names.push_back(n); });
  }));
  CHECK(names == std::vector<std::string>{"rt/localization/pose", "rt/localization/odometry", "rt/tf"});
  CHECK_FALSE(onestack::dds::with_edge_message("onestack.msgs.Imu", [&]<class Msg>() {}));
}
