#include <catch2/catch.hpp>

#include "../src/topic_spec.hpp"

using onestack::plugins::dds_bridge::parse_bridged_topic;

TEST_CASE("bridged topics take their QoS defaults from the topic table") {
  auto latched = parse_bridged_topic("mission/status", "outbound", 0);
  CHECK(latched.dds_name == "rt/mission/status");
  CHECK(latched.reliable);
  CHECK(latched.transient_local);
  CHECK(latched.depth == 1);
  auto stream = parse_bridged_topic("localization/pose", "outbound", 0);
  CHECK_FALSE(stream.transient_local);
  CHECK(stream.depth == 2);
  auto event = parse_bridged_topic("mission/request", "inbound", 0);
  CHECK(event.depth == 8);
  auto map = parse_bridged_topic("map", "outbound", 0);  // metadata, not ROS's OccupancyGrid /map
  CHECK(map.dds_name == "rt/map/info");
  CHECK(map.transient_local);
  CHECK(parse_bridged_topic("map as=rt/map", "outbound", 0).dds_name == "rt/map");
  auto lidar = parse_bridged_topic("sensors/lidar/3", "outbound", 0);  // wildcard entry
  CHECK(lidar.dds_name == "rt/sensors/lidar_3");  // a valid ROS 2 name
}

TEST_CASE("options override the defaults") {
  auto t = parse_bridged_topic("sensors/lidar/0 best_effort depth=1 as=rt/velodyne_points", "outbound", 2);
  CHECK_FALSE(t.reliable);
  CHECK(t.depth == 1);
  CHECK(t.dds_name == "rt/velodyne_points");
  CHECK(parse_bridged_topic("localization/pose as=/ego/odom", "outbound", 0).dds_name == "rt/ego/odom");  // ROS form
  auto v = parse_bridged_topic("mission/route volatile depth=5", "outbound", 0);
  CHECK_FALSE(v.transient_local);
  CHECK(v.depth == 5);
}

TEST_CASE("bad entries name the parameter, the index and the option") {
  CHECK_THROWS_WITH(parse_bridged_topic("", "outbound", 3), Catch::Contains("outbound[3]") && Catch::Contains("empty"));
  CHECK_THROWS_WITH(parse_bridged_topic("a/b fast", "inbound", 1),
                    Catch::Contains("inbound[1] 'a/b fast'") && Catch::Contains("unknown option 'fast'"));
  CHECK_THROWS_WITH(parse_bridged_topic("a/b depth=x", "outbound", 0), Catch::Contains("depth must be"));
  CHECK_THROWS_WITH(parse_bridged_topic("a/b as=rt/points/3d", "outbound", 4),
                    Catch::Contains("outbound[4]") && Catch::Contains("starts with a digit"));
  CHECK_THROWS_WITH(parse_bridged_topic("a/b as=velodyne", "outbound", 0), Catch::Contains("'rt/'"));
  CHECK_THROWS_WITH(parse_bridged_topic("a/b as=/x//y", "outbound", 0), Catch::Contains("'//'"));
  CHECK_THROWS_WITH(parse_bridged_topic("a/b depth=2000", "outbound", 0), Catch::Contains("1..1000"));
  CHECK_THROWS_WITH(parse_bridged_topic("a/b as=", "outbound", 0), Catch::Contains("as= needs"));
  CHECK_THROWS_WITH(parse_bridged_topic("mission/status best_effort", "outbound", 0),
                    Catch::Contains("transient_local needs reliable"));
}
