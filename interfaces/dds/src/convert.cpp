#include "onestack/dds/convert.hpp"

#include "onestack/runtime/numbers.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace onestack::dds {

namespace {

ros::Header header(runtime::Time stamp, const char* frame) {
  ros::Header h;
  h.stamp(to_ros_time(stamp));
  h.frame_id(frame);
  return h;
}

geometry_msgs::msg::dds_::Point_ point(double x, double y, double z = 0) {
  geometry_msgs::msg::dds_::Point_ p;
  p.x(x), p.y(y), p.z(z);
  return p;
}

geometry_msgs::msg::dds_::Pose_ pose3(const msgs::Pose3& in) {
  geometry_msgs::msg::dds_::Pose_ p;
  p.position(point(in.position.x, in.position.y, in.position.z));
  p.orientation().x(in.orientation.x);
  p.orientation().y(in.orientation.y);
  p.orientation().z(in.orientation.z);
  p.orientation().w(in.orientation.w);
  return p;
}

geometry_msgs::msg::dds_::Vector3_ vector3(const msgs::Vector3& in) {
  geometry_msgs::msg::dds_::Vector3_ v;
  v.x(in.x), v.y(in.y), v.z(in.z);
  return v;
}

bool finite(double v) { return std::isfinite(v); }

std::string compact(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

}  // namespace

ros::Time to_ros_time(runtime::Time t) {
  const auto ns = t.count();
  auto sec = ns / 1'000'000'000;
  auto rem = ns % 1'000'000'000;
  if (rem < 0) rem += 1'000'000'000, sec -= 1;
  ros::Time out;
  out.sec(static_cast<std::int32_t>(sec));
  out.nanosec(static_cast<std::uint32_t>(rem));
  return out;
}

runtime::Time from_ros_time(const ros::Time& t) {
  return runtime::Time(static_cast<std::int64_t>(t.sec()) * 1'000'000'000 + t.nanosec());
}

ros::PoseStamped to_pose_stamped(const msgs::Pose& in) {
  ros::PoseStamped out;
  out.header(header(in.stamp, kWorldFrame));
  out.pose(pose3(in.pose));
  return out;
}

ros::TFMessage to_tf(const msgs::Pose& in) {
  if (!in.valid) return {};  // no transform rather than a wrong one
  ros::TransformStamped t;
  t.header(header(in.stamp, kWorldFrame));
  t.child_frame_id(kVehicleFrame);
  t.transform().translation().x(in.pose.position.x);
  t.transform().translation().y(in.pose.position.y);
  t.transform().translation().z(in.pose.position.z);
  t.transform().rotation().x(in.pose.orientation.x);
  t.transform().rotation().y(in.pose.orientation.y);
  t.transform().rotation().z(in.pose.orientation.z);
  t.transform().rotation().w(in.pose.orientation.w);
  ros::TFMessage out;
  out.transforms().push_back(std::move(t));
  return out;
}

ros::TFMessage to_tf_static(const std::vector<FrameMount>& mounts, runtime::Time stamp) {
  ros::TFMessage out;
  for (const auto& m : mounts) {
    ros::TransformStamped t;
    t.header(header(stamp, kVehicleFrame));
    t.child_frame_id(m.frame);
    t.transform().translation().x(m.x);
    t.transform().translation().y(m.y);
    t.transform().translation().z(m.z);
    // q = qz(yaw) * qy(pitch) * qx(roll)
    const double cr = std::cos(m.roll / 2), sr = std::sin(m.roll / 2);
    const double cp = std::cos(m.pitch / 2), sp = std::sin(m.pitch / 2);
    const double cy = std::cos(m.yaw / 2), sy = std::sin(m.yaw / 2);
    t.transform().rotation().w(cy * cp * cr + sy * sp * sr);
    t.transform().rotation().x(cy * cp * sr - sy * sp * cr);
    t.transform().rotation().y(cy * sp * cr + sy * cp * sr);
    t.transform().rotation().z(sy * cp * cr - cy * sp * sr);
    out.transforms().push_back(std::move(t));
  }
  return out;
}

ros::Odometry to_odometry(const msgs::Pose& in) {
  ros::Odometry out;
  out.header(header(in.stamp, kWorldFrame));
  out.child_frame_id(kVehicleFrame);
  out.pose().pose(pose3(in.pose));
  out.pose().covariance(in.covariance);
  out.twist().twist().linear(vector3(in.linear_velocity));
  out.twist().twist().angular(vector3(in.angular_velocity));
  return out;
}

ros::DiagnosticArray to_dds(const runtime::DiagnosticSummary& in) {
  ros::DiagnosticArray out;
  out.header(header(in.stamp, ""));
  auto kv = [](std::string k, std::string v) {
    ros::KeyValue e;
    e.key(std::move(k));
    e.value(std::move(v));
    return e;
  };
  for (const auto& c : in.components) {
    ros::DiagnosticStatus s;
    s.level(static_cast<std::uint8_t>(c.level));
    s.name(c.name);
    s.message(c.message);
    s.hardware_id("onestack");
    for (const auto& v : c.values) s.values().push_back(kv(v.key, v.value));
    out.status().push_back(std::move(s));
  }
  for (const auto& t : in.topics) {
    ros::DiagnosticStatus s;
    s.level(static_cast<std::uint8_t>(t.level));
    s.name("topic " + t.topic);
    s.message(t.message);
    s.hardware_id("onestack");
    char buf[64];
    s.values().push_back(kv("writer", t.writer));
    s.values().push_back(kv("published", std::to_string(t.published)));
    std::snprintf(buf, sizeof buf, "%.2f", t.rate_hz);
    s.values().push_back(kv("rate_hz", buf));
    std::snprintf(buf, sizeof buf, "%.3f", t.delay_ms);
    s.values().push_back(kv("delay_ms", buf));
    std::snprintf(buf, sizeof buf, "%.3f", t.silent_s);
    s.values().push_back(kv("silent_s", buf));
    out.status().push_back(std::move(s));
  }
  return out;
}

ros::PointCloud2 to_dds(const msgs::PointCloud& in) {
  static_assert(sizeof(msgs::PointXYZI) == 20, "PointXYZI is copied as 20-byte points");
  ros::PointCloud2 out;
  out.header(header(in.stamp, ("lidar_" + std::to_string(in.sensor_id)).c_str()));
  const struct {
    const char* name;
    std::uint32_t offset;
    std::uint8_t datatype;
  } fields[] = {{"x", 0, 7}, {"y", 4, 7}, {"z", 8, 7}, {"intensity", 12, 7}, {"ring", 16, 4}, {"flags", 18, 4}};
  for (const auto& f : fields) {
    ros::PointField pf;
    pf.name(f.name);
    pf.offset(f.offset);
    pf.datatype(f.datatype);
    pf.count(1);
    out.fields().push_back(std::move(pf));
  }
  out.height(1);
  out.width(static_cast<std::uint32_t>(in.points.size()));
  out.is_bigendian(false);  // x86-64 and aarch64 hosts: little-endian in memory
  out.point_step(20);
  out.row_step(static_cast<std::uint32_t>(20 * in.points.size()));
  out.data().resize(20 * in.points.size());
  if (!in.points.empty()) std::memcpy(out.data().data(), in.points.data(), out.data().size());
  out.is_dense(std::all_of(in.points.begin(), in.points.end(), [](const msgs::PointXYZI& p) {
    return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
  }));
  return out;
}

ros::OccupancyGrid to_dds(const msgs::OccupancyGrid& in) {
  ros::OccupancyGrid out;
  out.header(header(in.stamp, kWorldFrame));
  out.info().map_load_time(to_ros_time(in.stamp));
  out.info().resolution(static_cast<float>(in.resolution));
  out.info().width(in.width);
  out.info().height(in.height);
  out.info().origin(pose3(in.origin));
  out.data().resize(in.cells.size());
  for (std::size_t i = 0; i < in.cells.size(); ++i) {
    const std::uint8_t c = in.cells[i];
    int v;
    if (c == msgs::OccupancyGrid::kUnknown) v = -1;
    else if (c >= msgs::OccupancyGrid::kLethal) v = 100;
    else if (c == msgs::OccupancyGrid::kInscribed) v = 99;
    else v = (c * 98 + 126) / 252;  // 0..252 -> 0..98
    out.data()[i] = static_cast<char>(v);
  }
  return out;
}

ros::Curvepoints to_dds(const msgs::Curvepoints& in) {
  ros::Curvepoints out;
  out.header(header(in.stamp, kWorldFrame));
  out.generation(in.generation);
  out.car_index(in.car_index);
  out.spacing(in.spacing);
  out.reference().latitude(in.reference.latitude);
  out.reference().longitude(in.reference.longitude);
  out.reference().altitude(in.reference.altitude);
  const std::uint32_t n = std::min<std::uint32_t>(in.num_valid, msgs::Curvepoints::kCapacity);
  out.points().resize(n);
  for (std::uint32_t i = 0; i < n; ++i) {
    const auto& p = in.points[i];
    auto& q = out.points()[i];
    q.x(p.x), q.y(p.y), q.heading(p.heading), q.curvature(p.curvature), q.velocity(p.velocity);
    q.acceleration(p.acceleration);
  }
  return out;
}

ros::ObjectList to_dds(const msgs::ObjectList& in) {
  ros::ObjectList out;
  out.header(header(in.stamp, kWorldFrame));
  out.objects().reserve(in.objects.size());
  for (const auto& o : in.objects) {
    onestack_msgs::msg::dds_::Object_ d;
    d.id(o.id);
    d.classification(static_cast<std::uint8_t>(o.classification));
    d.class_confidence(o.class_confidence);
    d.position(point(o.position.x, o.position.y, o.position.z));
    d.extent(vector3(o.extent));
    d.heading(o.heading), d.velocity(o.velocity), d.acceleration(o.acceleration), d.yaw_rate(o.yaw_rate);
    d.covariance(o.covariance);
    for (const auto& p : o.predictions) {
      onestack_msgs::msg::dds_::PredictedTrajectory_ t;
      t.probability(p.probability);
      for (const auto& q : p.points) {
        onestack_msgs::msg::dds_::PredictedPoint_ r;
        r.t(q.t), r.x(q.x), r.y(q.y), r.heading(q.heading), r.velocity(q.velocity);
        t.points().push_back(r);
      }
      d.predictions().push_back(std::move(t));
    }
    out.objects().push_back(std::move(d));
  }
  return out;
}

ros::DrivingArea to_dds(const msgs::DrivingArea& in) {
  ros::DrivingArea out;
  out.header(header(in.stamp, kWorldFrame));
  out.route_revision(in.route_revision);
  for (const auto& p : in.left) out.left().push_back(point(p.x, p.y));
  for (const auto& p : in.right) out.right().push_back(point(p.x, p.y));
  out.speed_limit(in.speed_limit);
  return out;
}

ros::MissionStatus to_dds(const msgs::MissionStatus& in) {
  ros::MissionStatus out;
  out.header(header(in.stamp, kWorldFrame));
  out.mission_id(in.mission_id);
  out.state(static_cast<std::uint8_t>(in.state));
  out.reason(in.reason);
  out.goals_reached(in.goals_reached);
  out.goals_total(in.goals_total);
  out.remaining_m(in.remaining_m);
  return out;
}

ros::Route to_dds(const msgs::Route& in) {
  ros::Route out;
  out.header(header(in.stamp, kWorldFrame));
  out.mission_id(in.mission_id);
  out.revision(in.revision);
  for (const auto& s : in.segments) {
    onestack_msgs::msg::dds_::RouteSegment_ d;
    d.lanelet_id(s.lanelet_id);
    d.change_after(static_cast<std::uint8_t>(s.change_after));
    d.length(s.length);
    out.segments().push_back(d);
  }
  out.length(in.length);
  out.has_goal(in.has_goal);
  out.goal(point(in.goal.x, in.goal.y));
  return out;
}

ros::VehicleState to_dds(const msgs::VehicleState& in) {
  ros::VehicleState out;
  out.header(header(in.stamp, kVehicleFrame));
  out.speed(in.speed), out.acceleration(in.acceleration), out.yaw_rate(in.yaw_rate);
  out.front_steering(in.front_steering), out.rear_steering(in.rear_steering), out.odometer(in.odometer);
  out.autonomous(in.autonomous);
  return out;
}

ros::ControlCommand to_dds(const msgs::ControlCommand& in) {
  ros::ControlCommand out;
  out.header(header(in.stamp, kVehicleFrame));
  out.mode(static_cast<std::uint8_t>(in.mode));
  out.curvature(in.curvature), out.front_steering(in.front_steering), out.rear_steering(in.rear_steering);
  out.acceleration(in.acceleration), out.velocity(in.velocity), out.emergency_stop(in.emergency_stop);
  return out;
}

ros::MapInfo to_dds(const map::LaneletMap& in) {
  ros::MapInfo out;
  out.header(header(in.stamp, kWorldFrame));
  const auto slash = in.source.find_last_of('/');
  out.source(slash == std::string::npos ? in.source : in.source.substr(slash + 1));
  out.projection(in.projection);
  out.origin().latitude(in.origin.latitude);
  out.origin().longitude(in.origin.longitude);
  out.origin().altitude(in.origin.altitude);
  out.lanelets(static_cast<std::uint32_t>(in.lanelets.size()));
  out.areas(static_cast<std::uint32_t>(in.areas.size()));
  out.regulatory_elements(static_cast<std::uint32_t>(in.regulatory.size()));
  out.warnings(static_cast<std::uint32_t>(in.warnings()));
  out.errors(static_cast<std::uint32_t>(in.errors()));
  if (!in.points.empty()) {
    double x0 = in.points[0].x, y0 = in.points[0].y, z0 = in.points[0].z, x1 = x0, y1 = y0, z1 = z0;
    for (const auto& p : in.points) {
      x0 = std::min(x0, p.x), y0 = std::min(y0, p.y), z0 = std::min(z0, p.z);
      x1 = std::max(x1, p.x), y1 = std::max(y1, p.y), z1 = std::max(z1, p.z);
    }
    out.min(point(x0, y0, z0));
    out.max(point(x1, y1, z1));
  }
  return out;
}

ros::MissionRequest to_dds(const msgs::MissionRequest& in) {
  ros::MissionRequest out;
  out.header(header(in.stamp, kWorldFrame));
  out.mission_id(in.mission_id);
  out.kind(static_cast<std::uint8_t>(in.kind));
  for (const auto& g : in.goals) {
    onestack_msgs::msg::dds_::Waypoint_ w;
    w.x(g.x), w.y(g.y), w.heading(g.heading), w.has_heading(g.has_heading), w.lanelet_id(g.lanelet_id);
    out.goals().push_back(w);
  }
  return out;
}

ros::OperatorCommand to_dds(const msgs::OperatorCommand& in) {
  ros::OperatorCommand out;
  out.header(header(in.stamp, ""));
  out.command(static_cast<std::uint8_t>(in.command));
  out.source(in.source);
  out.reason(in.reason);
  return out;
}

namespace {
// "" or why a source name is unusable (it is matched against the bridge's allow-list).
std::string source_problem(const std::string& source, const InboundLimits& limits) {
  if (source.size() > limits.max_string) return "source is longer than " + std::to_string(limits.max_string) + " bytes";
  for (unsigned char c : source)
    if (c < 0x20 || c == 0x7f) return "source contains a control character";
  return "";
}
}  // namespace

std::string from_dds(const ros::MissionRequest& in, msgs::MissionRequest& out, const InboundLimits& limits) {
  if (in.header().stamp().nanosec() >= 1'000'000'000u) return "header.stamp.nanosec must be < 1e9";
  if (auto why = source_problem(in.source(), limits); !why.empty()) return why;
  if (in.mission_id().empty()) return "mission_id is empty";
  if (in.mission_id().size() > limits.max_string)
    return "mission_id is longer than " + std::to_string(limits.max_string) + " bytes";
  for (unsigned char c : in.mission_id())
    if (c < 0x20 || c == 0x7f) return "mission_id contains a control character";
  if (in.kind() > 2) return "kind " + std::to_string(in.kind()) + " is not NEW (0), APPEND (1) or CANCEL (2)";
  const auto kind = static_cast<msgs::MissionRequest::Kind>(in.kind());
  if (kind != msgs::MissionRequest::Kind::kCancel && in.goals().empty()) return "goals is empty";
  if (in.goals().size() > limits.max_goals)
    return "goals has " + std::to_string(in.goals().size()) + " entries, at most " +
           std::to_string(limits.max_goals) + " are accepted";
  out = {};
  out.stamp = from_ros_time(in.header().stamp());
  out.mission_id = in.mission_id();
  out.kind = kind;
  for (std::size_t i = 0; i < in.goals().size(); ++i) {
    const auto& g = in.goals()[i];
    const std::string where = "goals[" + std::to_string(i) + "]";
    if (!finite(g.x()) || !finite(g.y())) return where + ": x/y is not finite";
    if (std::abs(g.x()) > limits.max_coordinate || std::abs(g.y()) > limits.max_coordinate)
      return where + ": x/y is farther than " + compact(limits.max_coordinate) + " m from the origin";
    if (g.has_heading() && !finite(g.heading())) return where + ": heading is not finite";
    if (g.lanelet_id() < 0) return where + ": lanelet_id is negative";
    out.goals.push_back({g.x(), g.y(), g.has_heading() ? g.heading() : 0.0, g.has_heading(), g.lanelet_id()});
  }
  return "";
}

std::string from_dds(const ros::OperatorCommand& in, msgs::OperatorCommand& out, const InboundLimits& limits) {
  if (in.header().stamp().nanosec() >= 1'000'000'000u) return "header.stamp.nanosec must be < 1e9";
  if (in.command() > 4)
    return "command " + std::to_string(in.command()) +
           " is not PAUSE (0), RESUME (1), STOP (2), RECORD_START (3) or RECORD_STOP (4)";
  if (auto why = source_problem(in.source(), limits); !why.empty()) return why;
  if (in.reason().size() > limits.max_string)
    return "reason is longer than " + std::to_string(limits.max_string) + " bytes";
  out = {};
  out.stamp = from_ros_time(in.header().stamp());
  out.command = static_cast<msgs::OperatorCommand::Kind>(in.command());
  out.source = in.source();
  out.reason = in.reason();
  return "";
}

}  // namespace onestack::dds

// ---- recorded samples back into onestack messages (replay) ----

namespace onestack::dds {

namespace {
msgs::Pose3 from_pose(const geometry_msgs::msg::dds_::Pose_& p) {
  msgs::Pose3 out;
  out.position = {p.position().x(), p.position().y(), p.position().z()};
  out.orientation.x = p.orientation().x();
  out.orientation.y = p.orientation().y();
  out.orientation.z = p.orientation().z();
  out.orientation.w = p.orientation().w();
  return out;
}
msgs::Vector3 from_vector(const geometry_msgs::msg::dds_::Vector3_& v) { return {v.x(), v.y(), v.z()}; }
}  // namespace

std::string from_dds(const ros::PointCloud2& in, msgs::PointCloud& out) {
  const std::string& frame = in.header().frame_id();
  const auto sensor = frame.rfind("lidar_", 0) == 0 ? runtime::parse_int(std::string_view(frame).substr(6))
                                                    : std::optional<std::int64_t>{};
  if (!sensor || *sensor < 0 || *sensor > 0xFFFFFFFF) return "header.frame_id '" + frame + "' is not lidar_<index>";
  const char* names[] = {"x", "y", "z", "intensity", "ring", "flags"};
  const std::uint32_t offsets[] = {0, 4, 8, 12, 16, 18};
  const std::uint8_t types[] = {7, 7, 7, 7, 4, 4};
  if (in.fields().size() != 6) return "fields: " + std::to_string(in.fields().size()) + " fields, not onestack's 6";
  for (std::size_t i = 0; i < 6; ++i) {
    const auto& f = in.fields()[i];
    if (f.name() != names[i] || f.offset() != offsets[i] || f.datatype() != types[i] || f.count() != 1)
      return "fields[" + std::to_string(i) + "] is not onestack's " + names[i];
  }
  if (in.is_bigendian() || in.point_step() != 20 || in.height() != 1 ||
      in.data().size() != std::size_t{20} * in.width() || in.row_step() != 20 * in.width())
    return "layout: not onestack's little-endian 20-byte points in one row";
  out.stamp = from_ros_time(in.header().stamp());
  out.sensor_id = static_cast<std::uint32_t>(*sensor);
  out.points.resize(in.width());
  if (!out.points.empty()) std::memcpy(out.points.data(), in.data().data(), in.data().size());
  return "";
}

std::string from_dds(const ros::Odometry& in, msgs::Pose& out) {
  if (in.header().frame_id() != kWorldFrame || in.child_frame_id() != kVehicleFrame)
    return "frames '" + in.header().frame_id() + "' -> '" + in.child_frame_id() + "' are not " + kWorldFrame +
           " -> " + kVehicleFrame;
  out.stamp = from_ros_time(in.header().stamp());
  out.pose = from_pose(in.pose().pose());
  out.covariance = in.pose().covariance();
  out.linear_velocity = from_vector(in.twist().twist().linear());
  out.angular_velocity = from_vector(in.twist().twist().angular());
  out.valid = true;
  return "";
}

std::string from_dds(const ros::VehicleState& in, msgs::VehicleState& out) {
  out.stamp = from_ros_time(in.header().stamp());
  out.speed = in.speed(), out.acceleration = in.acceleration(), out.yaw_rate = in.yaw_rate();
  out.front_steering = in.front_steering(), out.rear_steering = in.rear_steering(), out.odometer = in.odometer();
  out.autonomous = in.autonomous();
  return "";
}

}  // namespace onestack::dds
