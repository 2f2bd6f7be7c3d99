#include <cstring>
#include <new>

#include <catch2/catch.hpp>

#include "onestack/msgs/curvepoints.hpp"
#include "onestack/msgs/environment.hpp"
#include "onestack/msgs/planning.hpp"
#include "onestack/msgs/pose.hpp"
#include "onestack/msgs/sensors.hpp"
#include "onestack/msgs/v2x.hpp"
#include "onestack/topics.hpp"

using namespace onestack;

namespace {
// Constructs T over 0x00 and over 0xFF garbage: equal bytes mean no uninitialised
// padding, so recorded messages compare byte for byte.
template <class T>
bool default_bytes_are_deterministic() {
  alignas(T) unsigned char a[sizeof(T)];
  alignas(T) unsigned char b[sizeof(T)];
  std::memset(a, 0x00, sizeof a);
  std::memset(b, 0xFF, sizeof b);
  T* x = new (a) T();
  T* y = new (b) T{};
  *x = T{};
  *y = T{};
  const bool same = std::memcmp(a, b, sizeof(T)) == 0;
  x->~T();
  y->~T();
  return same;
}

template <class T>
void check_in_table() {
  INFO(T::kTypeName);
  bool found = false;
  for (const auto& s : topics::kTopicTable) found = found || s.type == T::kTypeName;
  CHECK(found);
}
}  // namespace

TEST_CASE("trivially copyable messages have no uninitialised padding") {
  STATIC_REQUIRE(std::is_trivially_copyable_v<msgs::Pose>);
  STATIC_REQUIRE(std::is_trivially_copyable_v<msgs::Curvepoints>);
  STATIC_REQUIRE(std::is_trivially_copyable_v<msgs::ControlCommand>);
  CHECK(default_bytes_are_deterministic<msgs::Pose>());
  CHECK(default_bytes_are_deterministic<msgs::GnssFix>());
  CHECK(default_bytes_are_deterministic<msgs::Imu>());
  CHECK(default_bytes_are_deterministic<msgs::VehicleState>());
  CHECK(default_bytes_are_deterministic<msgs::Curvepoints>());
  CHECK(default_bytes_are_deterministic<msgs::ControlCommand>());
  CHECK(default_bytes_are_deterministic<msgs::ManeuverLimits>());
}

TEST_CASE("every message type of the contract is in the topic table") {
  check_in_table<msgs::Pose>();
  check_in_table<msgs::GnssFix>();
  check_in_table<msgs::Imu>();
  check_in_table<msgs::VehicleState>();
  check_in_table<msgs::PointCloud>();
  check_in_table<msgs::ObjectList>();
  check_in_table<msgs::OccupancyGrid>();
  check_in_table<msgs::MissionRequest>();
  check_in_table<msgs::MissionStatus>();
  check_in_table<msgs::Route>();
  check_in_table<msgs::DrivingArea>();
  check_in_table<msgs::ManeuverLimits>();
  check_in_table<msgs::Curvepoints>();
  check_in_table<msgs::ControlCommand>();
  check_in_table<msgs::V2xMap>();
  check_in_table<msgs::V2xSpat>();
  check_in_table<msgs::V2xCpm>();
  check_in_table<runtime::DiagnosticSummary>();
}

TEST_CASE("topic table lookups, including per-sensor wildcards") {
  REQUIRE(topics::find_topic("sensors/lidar/3"));
  CHECK(topics::find_topic("sensors/lidar/3")->type == "onestack.msgs.PointCloud");
  CHECK(topics::find_topic("sensors/lidar/") == nullptr);
  CHECK(topics::find_topic("nope") == nullptr);
  CHECK(topics::reader_options(topics::kMissionRequest).kind == runtime::ReaderKind::kQueue);
  CHECK(topics::reader_options(topics::kMissionRequest).depth == 32);  // room for a provider's 16 per step at twice the mission stage's rate
  CHECK(topics::reader_options(topics::kPose).kind == runtime::ReaderKind::kLatest);
  // names are unique
  for (std::size_t i = 0; i < topics::kTopicTable.size(); ++i)
    for (std::size_t j = i + 1; j < topics::kTopicTable.size(); ++j)
      CHECK(topics::kTopicTable[i].name != topics::kTopicTable[j].name);
}

TEST_CASE("Curvepoints contract check") {
  msgs::Curvepoints c;
  c.spacing = 1.0;
  for (int i = 0; i < 5; ++i) REQUIRE(c.push_back({double(i), 0, 0, 0, 1, 0}));
  c.car_index = 2;
  CHECK(c.contract_violation().empty());
  c.car_index = 6;
  CHECK(c.contract_violation() == "car_index beyond num_valid");
  c.car_index = 0;
  c.points[3].x = 3.5;
  CHECK(c.contract_violation().find("points 2..3 are") == 0);
  c.points[3].x = 3.0;
  c.points[4].velocity = std::nan("");
  CHECK(c.contract_violation() == "point 4 is not finite");
  msgs::Curvepoints full;
  for (std::size_t i = 0; i < msgs::Curvepoints::kCapacity; ++i) REQUIRE(full.push_back({}));
  CHECK_FALSE(full.push_back({}));
}

TEST_CASE("quaternion yaw round trip") {
  for (double yaw : {-3.0, -1.0, 0.0, 0.5, 2.9}) CHECK(msgs::Quaternion::from_yaw(yaw).yaw() == Approx(yaw));
}

#include "onestack/msgs/reuse.hpp"

TEST_CASE("recycler: elements come back with their buffers, the spares are bounded") {
  using onestack::msgs::Object;
  onestack::msgs::Recycler<Object> r;
  std::vector<Object> list;
  Object& a = r.append(list);  // nothing kept yet: a new one
  a.predictions.resize(1);
  a.predictions[0].points.reserve(40);
  const auto* buffer = a.predictions[0].points.data();
  r.recycle(list);
  CHECK(list.empty());
  CHECK(r.spare() == 1);
  Object& b = r.append(list);
  REQUIRE(b.predictions.size() == 1);
  CHECK(b.predictions[0].points.data() == buffer);  // the same storage
  CHECK(b.predictions[0].points.capacity() >= 40);
  // assign_state copies the tracked state and keeps the predictions' storage
  Object src;
  src.id = 7;
  src.position.x = 3;
  src.covariance[24] = 0.5;
  onestack::msgs::assign_state(b, src);
  CHECK(b.id == 7);
  CHECK(b.position.x == 3);
  CHECK(b.covariance[24] == 0.5);
  REQUIRE(b.predictions.size() == 1);
  CHECK(b.predictions[0].points.data() == buffer);
  // a caller that never takes spares back cannot make them grow without bound
  r.set_limit(5);
  for (int i = 0; i < 20; ++i) {
    list.resize(3);
    r.recycle(list);
  }
  CHECK(r.spare() == 5);
  // prepare() keeps what it made ready
  onestack::msgs::Recycler<Object> p;
  p.prepare(300, [](Object& o) { o.predictions.resize(1); });
  CHECK(p.spare() == 300);
  CHECK(p.limit() >= 300);
}
