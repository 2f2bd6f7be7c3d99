#include "onestack/vehicles/vehicle.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "onestack/runtime/pipeline_config.hpp"

namespace onestack::vehicles {

namespace rt = onestack::runtime;
constexpr double kDeg = M_PI / 180.0;

std::size_t SensorMount::rays_per_scan() const {
  if (type != "lidar" || resolution <= 0) return 0;
  return static_cast<std::size_t>(layers) * static_cast<std::size_t>(std::llround(hfov / resolution));
}

namespace {

struct Reader {
  std::string file;
  [[noreturn]] void fail(const YAML::Node& n, const std::string& msg) const { throw rt::ConfigError(rt::location_of(n, file), msg); }
  YAML::Node need(const YAML::Node& map, const char* key, const std::string& where) const {
    const YAML::Node n = map[key];
    if (!n) fail(map, where + " has no '" + key + "'");
    return n;
  }
  double number(const YAML::Node& n, const std::string& what, double lo, double hi) const {
    return rt::yaml_number(n, file, what, lo, hi);
  }
  std::string text(const YAML::Node& n, const std::string& what) const { return rt::yaml_string(n, file, what); }
};

}  // namespace

VehicleDescription VehicleDescription::load(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw rt::ConfigError({file.string(), 0, 0}, "cannot open vehicle file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse(ss.str(), file.string());
}

VehicleDescription VehicleDescription::parse(const std::string& text, const std::string& file) {
  const Reader r{file};
  const YAML::Node root = rt::load_yaml_string(text, file);
  rt::require_map(root, file, "a vehicle file");
  rt::check_keys(root, {"name", "description", "dimensions", "reference_point", "steering", "limits", "actuator_delay_s", "sensors"},
                 file, "the vehicle file");
  VehicleDescription d;
  d.file = file;
  d.name = r.text(r.need(root, "name", "the vehicle file"), "name");
  if (root["description"]) d.description = r.text(root["description"], "description");
  const YAML::Node dim = r.need(root, "dimensions", "the vehicle file");
  rt::require_map(dim, file, "dimensions");
  rt::check_keys(dim, {"length", "width", "height", "wheelbase", "front_overhang", "rear_overhang"}, file, "dimensions");
  d.length = r.number(r.need(dim, "length", "dimensions"), "length", 0.5, 30);
  d.width = r.number(r.need(dim, "width", "dimensions"), "width", 0.3, 5);
  d.height = r.number(r.need(dim, "height", "dimensions"), "height", 0.3, 6);
  d.wheelbase = r.number(r.need(dim, "wheelbase", "dimensions"), "wheelbase", 0.3, 20);
  d.front_overhang = r.number(r.need(dim, "front_overhang", "dimensions"), "front_overhang", 0, 10);
  d.rear_overhang = r.number(r.need(dim, "rear_overhang", "dimensions"), "rear_overhang", 0, 10);
  if (std::abs(d.front_overhang + d.wheelbase + d.rear_overhang - d.length) > 0.05)
    r.fail(dim, "front_overhang + wheelbase + rear_overhang must equal length (within 5 cm)");
  const std::string ref = r.text(r.need(root, "reference_point", "the vehicle file"), "reference_point");
  if (ref == "rear_axle_center") d.reference = ReferencePoint::kRearAxleCenter;
  else if (ref == "axles_center") d.reference = ReferencePoint::kAxlesCenter;
  else r.fail(root["reference_point"], "reference_point: '" + ref + "' is not one of rear_axle_center, axles_center");
  const YAML::Node st = r.need(root, "steering", "the vehicle file");
  rt::require_map(st, file, "steering");
  rt::check_keys(st, {"kind", "max_angle_deg", "max_rate_deg_s", "time_constant_s"}, file, "steering");
  const std::string kind = r.text(r.need(st, "kind", "steering"), "steering.kind");
  if (kind == "front_ackermann") d.steering = SteeringKind::kFrontAckermann;
  else if (kind == "dual_axle") d.steering = SteeringKind::kDualAxle;
  else r.fail(st["kind"], "steering.kind: '" + kind + "' is not one of front_ackermann, dual_axle");
  d.max_steer = r.number(r.need(st, "max_angle_deg", "steering"), "max_angle_deg", 1, 80) * kDeg;
  d.max_steer_rate = r.number(r.need(st, "max_rate_deg_s", "steering"), "max_rate_deg_s", 0.5, 1000) * kDeg;
  d.steer_time_constant = r.number(r.need(st, "time_constant_s", "steering"), "time_constant_s", 0, 5);
  const YAML::Node lim = r.need(root, "limits", "the vehicle file");
  rt::require_map(lim, file, "limits");
  rt::check_keys(lim, {"max_speed", "max_reverse_speed", "max_acceleration", "max_deceleration", "max_jerk"}, file, "limits");
  d.max_speed = r.number(r.need(lim, "max_speed", "limits"), "max_speed", 0.1, 100);
  d.max_reverse_speed = r.number(r.need(lim, "max_reverse_speed", "limits"), "max_reverse_speed", 0, 30);
  d.max_acceleration = r.number(r.need(lim, "max_acceleration", "limits"), "max_acceleration", 0.1, 20);
  d.max_deceleration = r.number(r.need(lim, "max_deceleration", "limits"), "max_deceleration", 0.1, 20);
  d.max_jerk = r.number(r.need(lim, "max_jerk", "limits"), "max_jerk", 0.1, 100);
  d.actuator_delay = r.number(r.need(root, "actuator_delay_s", "the vehicle file"), "actuator_delay_s", 0, 2);
  if (const YAML::Node sensors = root["sensors"]) {
    if (!sensors.IsSequence()) r.fail(sensors, "sensors must be a list");
    for (const auto& s : sensors) {
      rt::require_map(s, file, "a sensor");
      rt::check_keys(s, {"name", "type", "pose", "rate_hz", "noise_m", "noise", "layers", "vertical_fov_deg",
                         "horizontal_fov_deg", "resolution_deg", "range_m"},
                     file, "a sensor");
      SensorMount m;
      m.name = r.text(r.need(s, "name", "a sensor"), "sensor name");
      m.type = r.text(r.need(s, "type", "sensor '" + m.name + "'"), "sensor type");
      if (m.type != "gnss_ins" && m.type != "imu" && m.type != "lidar")
        r.fail(s["type"], "sensor type: '" + m.type + "' is not one of gnss_ins, imu, lidar");
      const YAML::Node pose = r.need(s, "pose", "sensor '" + m.name + "'");
      rt::require_map(pose, file, "pose");
      rt::check_keys(pose, {"x", "y", "z", "roll_deg", "pitch_deg", "yaw_deg"}, file, "pose");
      m.x = r.number(r.need(pose, "x", "pose"), "x", -20, 20);
      m.y = r.number(r.need(pose, "y", "pose"), "y", -10, 10);
      m.z = r.number(r.need(pose, "z", "pose"), "z", -2, 10);
      if (pose["roll_deg"]) m.roll = r.number(pose["roll_deg"], "roll_deg", -180, 180) * kDeg;
      if (pose["pitch_deg"]) m.pitch = r.number(pose["pitch_deg"], "pitch_deg", -90, 90) * kDeg;
      if (pose["yaw_deg"]) m.yaw = r.number(pose["yaw_deg"], "yaw_deg", -180, 180) * kDeg;
      m.rate_hz = r.number(r.need(s, "rate_hz", "sensor '" + m.name + "'"), "rate_hz", 0.1, 1000);
      if (s["noise_m"]) m.noise = r.number(s["noise_m"], "noise_m", 0, 10);
      if (s["noise"]) m.noise = r.number(s["noise"], "noise", 0, 10);
      if (m.type == "lidar") {
        m.layers = static_cast<int>(r.number(r.need(s, "layers", "lidar '" + m.name + "'"), "layers", 1, 256));
        const YAML::Node v = r.need(s, "vertical_fov_deg", "lidar '" + m.name + "'");
        if (!v.IsSequence() || v.size() != 2) r.fail(v, "vertical_fov_deg must be [min, max]");
        m.vfov_min = r.number(v[0], "vertical_fov_deg[0]", -90, 90) * kDeg;
        m.vfov_max = r.number(v[1], "vertical_fov_deg[1]", -90, 90) * kDeg;
        if (m.vfov_max < m.vfov_min) r.fail(v, "vertical_fov_deg: max below min");
        m.hfov = r.number(r.need(s, "horizontal_fov_deg", "lidar"), "horizontal_fov_deg", 1, 360) * kDeg;
        m.resolution = r.number(r.need(s, "resolution_deg", "lidar"), "resolution_deg", 0.01, 10) * kDeg;
        m.range = r.number(r.need(s, "range_m", "lidar"), "range_m", 1, 1000);
      }
      d.sensors.push_back(m);
    }
  }
  return d;
}

double VehicleDescription::reference_to_center() const {
  if (reference == ReferencePoint::kAxlesCenter) return (front_overhang - rear_overhang) / 2;
  return length / 2 - rear_overhang;
}

std::array<msgs::Point2, 4> VehicleDescription::footprint(double x, double y, double yaw) const {
  const double c = std::cos(yaw), s = std::sin(yaw), off = reference_to_center();
  const double cx = x + off * c, cy = y + off * s, hl = length / 2, hw = width / 2;
  auto at = [&](double lx, double ly) { return msgs::Point2{cx + lx * c - ly * s, cy + lx * s + ly * c}; };
  return {at(hl, hw), at(hl, -hw), at(-hl, -hw), at(-hl, hw)};
}

double VehicleDescription::max_curvature() const {
  return steering == SteeringKind::kDualAxle ? 2 * std::tan(max_steer) / wheelbase : std::tan(max_steer) / wheelbase;
}

std::pair<double, double> VehicleDescription::steering_for_curvature(double k) const {
  if (steering == SteeringKind::kDualAxle) {
    const double d = std::atan(wheelbase * k / 2);  // opposite phase: front +d, rear -d
    return {d, -d};
  }
  return {std::atan(wheelbase * k), 0.0};
}

double VehicleDescription::curvature_for_steering(double front, double rear) const {
  return (std::tan(front) - std::tan(rear)) / wheelbase;
}

std::vector<const SensorMount*> VehicleDescription::lidars() const {
  std::vector<const SensorMount*> out;
  for (const auto& s : sensors)
    if (s.type == "lidar") out.push_back(&s);
  return out;
}

VehicleModel::VehicleModel(VehicleDescription d) : d_(std::move(d)) {}

void VehicleModel::reset(const VehicleState& s) {
  s_ = s;
  queue_.clear();
  queue_head_ = 0;
  has_command_ = false;
}

void VehicleModel::command(const msgs::ControlCommand& c, runtime::Time now) {
  if (queue_head_ > 0 && queue_head_ * 2 >= queue_.size()) {  // drop the taken ones in place
    queue_.erase(queue_.begin(), queue_.begin() + static_cast<std::ptrdiff_t>(queue_head_));
    queue_head_ = 0;
  }
  queue_.emplace_back(now + rt::from_seconds(d_.actuator_delay), c);
}

void VehicleModel::step(double dt, runtime::Time now) {
  const runtime::Time t_end = now + rt::from_seconds(dt);
  while (queue_head_ < queue_.size() && queue_[queue_head_].first <= t_end) {
    active_ = queue_[queue_head_].second;
    has_command_ = true;
    ++queue_head_;
  }
  // Targets from the active command (none yet: hold still).
  double front_target = 0, rear_target = 0, accel_target = has_command_ ? active_.acceleration : -d_.max_deceleration;
  if (has_command_) {
    if (active_.mode == msgs::ControlCommand::Mode::kCurvature)
      std::tie(front_target, rear_target) = d_.steering_for_curvature(active_.curvature);
    else
      front_target = active_.front_steering, rear_target = d_.steering == SteeringKind::kDualAxle ? active_.rear_steering : 0;
    if (active_.emergency_stop) accel_target = -d_.max_deceleration;
  }
  front_target = std::clamp(front_target, -d_.max_steer, d_.max_steer);
  rear_target = std::clamp(rear_target, -d_.max_steer, d_.max_steer);
  // Steering: first-order lag, then the rate limit.
  auto steer = [&](double actual, double target) {
    const double tau = d_.steer_time_constant;
    double rate = tau > 0 ? (target - actual) / tau : (target - actual) / dt;
    rate = std::clamp(rate, -d_.max_steer_rate, d_.max_steer_rate);
    double next = actual + rate * dt;
    if ((target - actual) * (target - next) < 0) next = target;  // no overshoot
    return next;
  };
  s_.front_steer = steer(s_.front_steer, front_target);
  s_.rear_steer = steer(s_.rear_steer, rear_target);
  // Longitudinal: jerk-limited acceleration within the limits, no reversing by braking.
  accel_target = std::clamp(accel_target, -d_.max_deceleration, d_.max_acceleration);
  const double da = std::clamp(accel_target - s_.a, -d_.max_jerk * dt, d_.max_jerk * dt);
  s_.a += da;
  double v = s_.v + s_.a * dt;
  if (s_.v >= 0 && v < 0 && accel_target <= 0) v = 0, s_.a = std::max(s_.a, 0.0);
  v = std::clamp(v, -d_.max_reverse_speed, d_.max_speed);
  // Kinematics (midpoint speed): front-steer bicycle about the rear axle, or
  // symmetric dual-axle steering about the centre between the axles.
  const double vm = 0.5 * (s_.v + v);
  const double k = d_.curvature_for_steering(s_.front_steer, s_.rear_steer);
  double beta = 0;  // side slip of the reference point
  if (d_.steering == SteeringKind::kDualAxle) beta = std::atan((std::tan(s_.front_steer) + std::tan(s_.rear_steer)) / 2);
  s_.yaw_rate = vm * k * std::cos(beta);
  const double yaw_mid = s_.yaw + 0.5 * s_.yaw_rate * dt;
  s_.x += vm * std::cos(yaw_mid + beta) * dt;
  s_.y += vm * std::sin(yaw_mid + beta) * dt;
  s_.yaw = std::remainder(s_.yaw + s_.yaw_rate * dt, 2 * M_PI);
  s_.odometer += std::abs(vm) * dt;
  s_.v = v;
}

}  // namespace onestack::vehicles
