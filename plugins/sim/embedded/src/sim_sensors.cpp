// Sensors: GNSS-RTK fix and IMU from the ground truth, LiDAR by ray casting.
#include <algorithm>

#include "sim_components.hpp"

namespace onestack::sim {

// ------------------------------------------------------------------ GNSS + IMU
rt::ParamSchema SimGnssImu::schema() {
  rt::ParamSchema s;
  add_scenario_params(s, true);
  s.add_double_list("gnss_outages_s", {}, "s", "outage windows as start, end, start, end, ...")
      .add_double("imu_rate_hz", 100, "Hz", "IMU rate", 1, 1000);
  return s;
}

void SimGnssImu::configure(rt::Context& ctx) {
  ctx_ = &ctx;
  scenario_ = load_scenario(ctx);
  vehicle_ = load_vehicle(ctx);
  for (const auto& m : vehicle_.sensors) {
    if (m.type == "gnss_ins" && !gnss_) gnss_ = &m;
    if (m.type == "imu") imu_noise_ = m.noise;
  }
  if (!gnss_) throw std::runtime_error("vehicle '" + vehicle_.name + "' has no gnss_ins sensor");
  outages_ = ctx.params().get<std::vector<double>>("gnss_outages_s");
  if (outages_.size() % 2) throw std::runtime_error("gnss_outages_s needs pairs of start, end");
  truth_in_ = ctx.reader<msgs::Pose>(kGroundTruth);
  state_in_ = ctx.reader<msgs::VehicleState>(topics::kVehicleState);
  map_in_ = ctx.reader<map::LaneletMap>(topics::kMap);
  gnss_out_ = ctx.writer<msgs::GnssFix>(topics::kGnss);
  imu_out_ = ctx.writer<msgs::Imu>(topics::kImu);
  ctx.set_default_trigger(rt::Trigger::periodic(ctx.params().get_double("imu_rate_hz")));
}

void SimGnssImu::start() {
  noise_ = std::make_unique<Noise>(seed_for(scenario_, 11));
  next_gnss_ = rt::Time{0};
}

void SimGnssImu::step() {
  const auto truth = truth_in_->latest();
  if (!truth) return;
  if (!projector_) {
    if (auto m = map_in_->latest()) projector_.emplace(m->origin);
    else return;
  }
  const rt::Time now = ctx_->now();
  const double yaw = truth->pose.orientation.yaw();
  const auto state = state_in_->latest();
  msgs::Imu imu;
  imu.stamp = now;
  imu.orientation = msgs::Quaternion::from_yaw(yaw + noise_->normal(imu_noise_ * 0.1));
  imu.angular_velocity = {0, 0, truth->angular_velocity.z + noise_->normal(imu_noise_)};
  const double v = truth->linear_velocity.x;
  imu.linear_acceleration = {(state ? state->acceleration : 0) + noise_->normal(imu_noise_ * 5),
                             v * truth->angular_velocity.z + noise_->normal(imu_noise_ * 5), 9.81};
  imu_out_.publish(imu);
  if (now < next_gnss_) return;
  next_gnss_ = now + rt::period_from_hz(gnss_->rate_hz);
  const double t = rt::to_seconds(now);
  for (std::size_t k = 0; k + 1 < outages_.size(); k += 2)
    if (t >= outages_[k] && t < outages_[k + 1]) return;  // no fix during an outage
  // The antenna sits at the mount, not at the reference point.
  const double ax = truth->pose.position.x + gnss_->x * std::cos(yaw) - gnss_->y * std::sin(yaw);
  const double ay = truth->pose.position.y + gnss_->x * std::sin(yaw) + gnss_->y * std::cos(yaw);
  const auto geo = projector_->reverse(ax + noise_->normal(gnss_->noise), ay + noise_->normal(gnss_->noise));
  msgs::GnssFix fix;
  fix.stamp = now;
  fix.status = msgs::GnssFix::Status::kRtkFixed;
  fix.position = {geo.latitude, geo.longitude, gnss_->z};
  const double var = std::max(1e-6, gnss_->noise * gnss_->noise);
  fix.position_covariance = {var, 0, 0, 0, var, 0, 0, 0, 4 * var};
  fix.heading = yaw + noise_->normal(0.002);  // dual-antenna / INS heading
  fix.heading_std = 0.002;
  gnss_out_.publish(fix);
}

// ------------------------------------------------------------------ LiDAR
rt::ParamSchema SimLidar::schema() {
  rt::ParamSchema s;
  add_scenario_params(s, true);
  return s;
}

void SimLidar::configure(rt::Context& ctx) {
  ctx_ = &ctx;
  scenario_ = load_scenario(ctx);
  vehicle_ = load_vehicle(ctx);
  double rate = 1;
  for (const auto& m : vehicle_.sensors) {
    if (m.type != "lidar") continue;
    const std::size_t k = mounts_.size();
    mounts_.push_back(&m);
    outs_.push_back(ctx.writer<msgs::PointCloud>(topics::kLidarPrefix + std::to_string(k), {.pool_slots = 3, .pool_max = 8}));
    std::vector<double> se, ce;
    for (int l = 0; l < m.layers; ++l) {
      const double el = m.layers == 1 ? 0 : m.vfov_min + (m.vfov_max - m.vfov_min) * l / (m.layers - 1);
      se.push_back(std::sin(el));
      ce.push_back(std::cos(el));
    }
    sin_el_.push_back(se);
    cos_el_.push_back(ce);
    rate = std::max(rate, m.rate_hz);
  }
  truth_in_ = ctx.reader<msgs::Pose>(kGroundTruth);
  objects_in_ = ctx.reader<msgs::ObjectList>(kSimObjects, rt::ReaderOptions::latest().as_optional());
  ctx.set_default_trigger(rt::Trigger::periodic(rate));
}

void SimLidar::start() { noise_ = std::make_unique<Noise>(seed_for(scenario_, 23)); }

namespace {
struct Obstacle {
  double cx, cy, c, s, hl, hw, h;  // box: centre, heading, half extents, height
  bool cylinder;                   // pedestrians: radius hw
  double reach;                    // bounding radius
};

// Ray (origin o, unit direction d) against an obstacle: distance or INFINITY.
double hit(const Obstacle& ob, double ox, double oy, double oz, double dx, double dy, double dz) {
  const double rx = ox - ob.cx, ry = oy - ob.cy;
  double t0 = 0, t1 = INFINITY;
  auto slab = [&](double o, double d, double lo, double hi) {
    if (std::abs(d) < 1e-12) return o >= lo && o <= hi;
    double a = (lo - o) / d, b = (hi - o) / d;
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
    return t0 <= t1;
  };
  if (ob.cylinder) {
    const double a = dx * dx + dy * dy, b = 2 * (rx * dx + ry * dy), c = rx * rx + ry * ry - ob.hw * ob.hw;
    const double disc = b * b - 4 * a * c;
    if (a < 1e-12 || disc < 0) return INFINITY;
    const double sq = std::sqrt(disc);
    t0 = std::max(0.0, (-b - sq) / (2 * a));
    t1 = (-b + sq) / (2 * a);
    if (t1 < t0) return INFINITY;
  } else {
    // into the box frame
    const double lx = rx * ob.c + ry * ob.s, ly = -rx * ob.s + ry * ob.c;
    const double ldx = dx * ob.c + dy * ob.s, ldy = -dx * ob.s + dy * ob.c;
    if (!slab(lx, ldx, -ob.hl, ob.hl) || !slab(ly, ldy, -ob.hw, ob.hw)) return INFINITY;
  }
  if (!slab(oz, dz, 0, ob.h)) return INFINITY;
  return t0 > 1e-6 ? t0 : INFINITY;
}
}  // namespace

void SimLidar::step() {
  const auto truth = truth_in_->latest();
  if (!truth) return;
  const auto objects = objects_in_->latest();
  const double vx = truth->pose.position.x, vy = truth->pose.position.y, vyaw = truth->pose.orientation.yaw();
  for (std::size_t k = 0; k < mounts_.size(); ++k) {
    const auto& m = *mounts_[k];
    const double syaw = vyaw + m.yaw;
    const double sx = vx + m.x * std::cos(vyaw) - m.y * std::sin(vyaw);
    const double sy = vy + m.x * std::sin(vyaw) + m.y * std::cos(vyaw);
    const double sz = m.z;
    // Obstacles within range, once per scan.
    thread_local std::vector<Obstacle> obs;
    obs.clear();
    if (objects)
      for (const auto& o : objects->objects) {
        Obstacle ob{o.position.x, o.position.y, std::cos(o.heading), std::sin(o.heading), o.extent.x / 2, o.extent.y / 2,
                    o.extent.z, o.classification == msgs::ObjectClass::kPedestrian, 0};
        ob.reach = std::hypot(ob.hl, ob.hw);
        if (std::hypot(ob.cx - sx, ob.cy - sy) - ob.reach <= m.range) obs.push_back(ob);
      }
    auto cloud = outs_[k].loan();
    if (!cloud) continue;  // every slot still held by readers
    cloud->stamp = ctx_->now();
    cloud->sensor_id = static_cast<std::uint32_t>(k);
    cloud->sensor_pose.position = {m.x, m.y, m.z};
    cloud->sensor_pose.orientation = msgs::Quaternion::from_yaw(m.yaw);
    cloud->points.clear();
    const int steps = static_cast<int>(std::llround(m.hfov / m.resolution));
    const double az0 = -m.hfov / 2 + m.resolution / 2;
    for (int i = 0; i < steps; ++i) {
      const double az = az0 + i * m.resolution;
      const double ca = std::cos(az), sa = std::sin(az);
      const double wc = std::cos(syaw + az), ws = std::sin(syaw + az);
      // Obstacles this azimuth can reach: a cheap angular test per obstacle.
      for (int l = 0; l < m.layers; ++l) {
        const double ce = cos_el_[k][l], se = sin_el_[k][l];
        const double dx = wc * ce, dy = ws * ce, dz = se;
        double best = m.range;
        if (dz < -1e-6) best = std::min(best, -sz / dz);  // ground plane z = 0
        for (const auto& ob : obs) {
          // skip obstacles far off this ray's line
          const double rx = ob.cx - sx, ry = ob.cy - sy;
          const double along = rx * wc + ry * ws;
          if (along < -ob.reach || along - ob.reach > best) continue;
          if (std::abs(-rx * ws + ry * wc) > ob.reach) continue;
          best = std::min(best, hit(ob, sx, sy, sz, dx, dy, dz));
        }
        if (best >= m.range) continue;  // no return
        const double r = best + noise_->normal(m.noise);
        cloud->points.push_back({static_cast<float>(r * ca * ce), static_cast<float>(r * sa * ce), static_cast<float>(r * se),
                                 1.0f, static_cast<std::uint16_t>(l), 0});
      }
    }
    outs_[k].publish(std::move(cloud));
  }
}

// ------------------------------------------------------------------ perception stand-in
rt::ParamSchema GroundTruthPerception::schema() {
  rt::ParamSchema s;
  s.add_double("range", 80, "m", "objects farther from the ego are not reported", 1, 1000);
  return s;
}

void GroundTruthPerception::configure(rt::Context& ctx) {
  ctx_ = &ctx;
  range_ = ctx.params().get_double("range");
  truth_in_ = ctx.reader<msgs::ObjectList>(kSimObjects);
  ego_in_ = ctx.reader<msgs::Pose>(kGroundTruth);
  out_ = ctx.writer<msgs::ObjectList>(topics::kObjects, {.pool_slots = 4});
  ctx.set_default_trigger(rt::Trigger::on_message(kSimObjects));
}

void GroundTruthPerception::step() {
  const auto truth = truth_in_->latest();
  const auto ego = ego_in_->latest();
  if (!truth || !ego) return;
  auto out = out_.loan();
  if (!out) return;
  out->stamp = truth->stamp;
  out->objects.clear();
  for (const auto& o : truth->objects)
    if (std::hypot(o.position.x - ego->pose.position.x, o.position.y - ego->pose.position.y) <= range_) out->objects.push_back(o);
  out_.publish(std::move(out));
  ctx_->status().ok("ground truth (simulation only)");
}

// ------------------------------------------------------------------ mission request
rt::ParamSchema SimMissionRequest::schema() {
  rt::ParamSchema s;
  add_scenario_params(s, false);
  return s;
}

void SimMissionRequest::configure(rt::Context& ctx) {
  ctx_ = &ctx;
  scenario_ = load_scenario(ctx);
  out_ = ctx.writer<msgs::MissionRequest>(topics::kMissionRequest);
  ctx.set_default_trigger(rt::Trigger::periodic(1));
}

void SimMissionRequest::step() {
  if (sent_) return;
  msgs::MissionRequest r;
  r.stamp = ctx_->now();
  r.mission_id = scenario_.name;
  r.kind = msgs::MissionRequest::Kind::kNew;
  for (const auto& g : scenario_.goals) r.goals.push_back({g.x, g.y, 0, false, 0});
  out_.publish(std::move(r));
  sent_ = true;
}

}  // namespace onestack::sim
