// Sensors: GNSS-RTK fix and IMU from the ground truth, LiDAR by ray casting.
#include <algorithm>

#include "raycast.hpp"
#include "sim_components.hpp"

namespace onestack::sim {

// Obstacles a scan considers (objects and map features in range) without growing its lists.
constexpr std::size_t kObstacleReserve = 1024;

template <class T>
std::vector<T> reserved(std::size_t n) {
  std::vector<T> v;
  v.reserve(n);
  return v;
}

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
  // The scenario's own outages add to the parameter's.
  outages_.insert(outages_.end(), scenario_.sensors.gnss_outages_s.begin(), scenario_.sensors.gnss_outages_s.end());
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
  // RTK float windows: the receiver reports float and its noise grows.
  bool rtk_float = false;
  const auto& fw = scenario_.sensors.gnss_float_s;
  for (std::size_t k = 0; k + 1 < fw.size(); k += 2) rtk_float = rtk_float || (t >= fw[k] && t < fw[k + 1]);
  const double sigma = rtk_float ? std::max(gnss_->noise, scenario_.sensors.gnss_float_noise_m) : gnss_->noise;
  const auto geo = projector_->reverse(ax + noise_->normal(sigma), ay + noise_->normal(sigma));
  msgs::GnssFix fix;
  fix.stamp = now;
  fix.status = rtk_float ? msgs::GnssFix::Status::kRtkFloat : msgs::GnssFix::Status::kRtkFixed;
  fix.position = {geo.latitude, geo.longitude, gnss_->z};
  const double var = std::max(1e-6, sigma * sigma);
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
    // Room for a return on every ray: a scan never grows its cloud.
    const auto rays = static_cast<std::size_t>(std::max(0LL, std::llround(m.hfov / m.resolution))) * static_cast<std::size_t>(std::max(0, m.layers));
    outs_.back().prepare([rays](msgs::PointCloud& c) { c.points.reserve(rays); });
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
  map_in_ = ctx.reader<map::LaneletMap>(topics::kMap, rt::ReaderOptions::latest().as_optional());
  ctx.set_default_trigger(rt::Trigger::periodic(rate));
}

void SimLidar::start() { noise_ = std::make_unique<Noise>(seed_for(scenario_, 23)); }

void SimLidar::step() {
  const auto truth = truth_in_->latest();
  if (!truth) return;
  if (!static_built_) {
    if (auto m = map_in_->latest()) static_ = static_obstacles(*m), static_built_ = true;
  }
  const auto objects = objects_in_->latest();
  const double vx = truth->pose.position.x, vy = truth->pose.position.y, vyaw = truth->pose.orientation.yaw();
  for (std::size_t k = 0; k < mounts_.size(); ++k) {
    const auto& m = *mounts_[k];
    const double syaw = vyaw + m.yaw;
    const double sx = vx + m.x * std::cos(vyaw) - m.y * std::sin(vyaw);
    const double sy = vy + m.x * std::sin(vyaw) + m.y * std::cos(vyaw);
    const double sz = m.z;
    // Obstacles within range, once per scan.
    thread_local std::vector<Obstacle> obs = reserved<Obstacle>(kObstacleReserve);
    obs.clear();
    if (objects)
      for (const auto& o : objects->objects) {
        const Obstacle ob = actor_obstacle(o);
        if (std::hypot(ob.cx - sx, ob.cy - sy) - ob.reach <= m.range) obs.push_back(ob);
      }
    for (const auto& ob : static_)  // the map's buildings, walls, kerbs and poles
      if (std::hypot(ob.cx - sx, ob.cy - sy) - ob.reach <= m.range) obs.push_back(ob);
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
      // Obstacles this azimuth can reach (a cheap 2-D test, once for every layer).
      thread_local std::vector<const Obstacle*> near = reserved<const Obstacle*>(kObstacleReserve);
      near.clear();
      for (const auto& ob : obs) {
        const double rx = ob.cx - sx, ry = ob.cy - sy;
        if (rx * wc + ry * ws < -ob.reach) continue;          // behind the sensor
        if (std::abs(-rx * ws + ry * wc) > ob.reach) continue;  // off this ray's line
        near.push_back(&ob);
      }
      for (int l = 0; l < m.layers; ++l) {
        const double ce = cos_el_[k][l], se = sin_el_[k][l];
        const double dx = wc * ce, dy = ws * ce, dz = se;
        double best = m.range;
        if (dz < -1e-6) best = std::min(best, -sz / dz);  // ground plane z = 0
        for (const Obstacle* ob : near) {
          const double along = (ob->cx - sx) * wc + (ob->cy - sy) * ws;
          if (along - ob->reach > best) continue;  // beyond the nearest hit so far
          best = std::min(best, hit(*ob, sx, sy, sz, dx, dy, dz));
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
  s.add_double("range", 80, "m", "objects farther from the ego are not reported", 1, 1000)
      .add_string("vehicle", "", "vehicle file: the roof sensor sits 0.1 m above its height, over the body centre")
      .add_bool("occlusion", true, "report only what the roof sensor sees (buildings, walls, other actors block the view)");
  return s;
}
void GroundTruthPerception::configure(rt::Context& ctx) {
  ctx_ = &ctx;
  range_ = ctx.params().get_double("range");
  occlusion_ = ctx.params().get_bool("occlusion");
  if (!ctx.params().get_string("vehicle").empty()) {
    const auto v = load_vehicle(ctx);
    sensor_height_ = v.height + 0.1;
    sensor_ahead_ = v.reference_to_center();
  }
  truth_in_ = ctx.reader<msgs::ObjectList>(kSimObjects);
  ego_in_ = ctx.reader<msgs::Pose>(kGroundTruth);
  map_in_ = ctx.reader<map::LaneletMap>(topics::kMap, rt::ReaderOptions::latest().as_optional());
  out_ = ctx.writer<msgs::ObjectList>(topics::kObjects, {.pool_slots = 4});
  ctx.set_default_trigger(rt::Trigger::on_message(kSimObjects));
}
void GroundTruthPerception::step() {
  const auto truth = truth_in_->latest();
  const auto ego = ego_in_->latest();
  if (!truth || !ego) return;
  if (occlusion_ && !static_built_) {
    if (auto m = map_in_->latest()) static_ = static_obstacles(*m), static_built_ = true;
  }
  auto out = out_.loan();
  if (!out) return;
  const double yaw = ego->pose.orientation.yaw();
  const double sx = ego->pose.position.x + sensor_ahead_ * std::cos(yaw), sy = ego->pose.position.y + sensor_ahead_ * std::sin(yaw);
  // Obstacles near the sensor: the map's static geometry and every actor.
  thread_local std::vector<Obstacle> actors;
  thread_local std::vector<const Obstacle*> blockers;
  actors.clear();
  blockers.clear();
  if (occlusion_) {
    for (const auto& o : truth->objects) actors.push_back(actor_obstacle(o));
    for (const auto& ob : actors) blockers.push_back(&ob);
    for (const auto& ob : static_)
      if (std::hypot(ob.cx - sx, ob.cy - sy) - ob.reach <= range_) blockers.push_back(&ob);
  }
  out->stamp = truth->stamp;
  out->objects.clear();
  std::size_t hidden = 0;
  for (const auto& o : truth->objects) {
    if (std::hypot(o.position.x - sx, o.position.y - sy) > range_) continue;
    bool seen = !occlusion_;
    // Visible if the roof sensor sees the box's centre or a corner at 60 % of its height.
    if (!seen) seen = box_visible(blockers, sx, sy, sensor_height_, o, 0.6 * o.extent.z);
    if (seen) out->objects.push_back(o);
    else ++hidden;
  }
  const std::size_t reported = out->objects.size();
  out_.publish(std::move(out));
  ctx_->status().report(rt::Level::kOk, "ground truth (simulation only)",
                        {{"reported", std::to_string(reported)}, {"occluded", std::to_string(hidden)}});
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
  ctx.set_default_trigger(rt::Trigger::periodic(10));  // ego.missions to 0.1 s
}

void SimMissionRequest::step() {
  if (!sent_) {
    msgs::MissionRequest r;
    r.stamp = ctx_->now();
    r.mission_id = scenario_.name;
    r.kind = msgs::MissionRequest::Kind::kNew;
    for (const auto& g : scenario_.goals) r.goals.push_back({g.x, g.y, 0, false, 0});
    out_.publish(std::move(r));
    sent_ = true;
  }
  // ego.missions: each request once its time has come.
  const double t = rt::to_seconds(ctx_->now());
  while (next_event_ < scenario_.missions.size() && scenario_.missions[next_event_].at_s <= t) {
    const auto& e = scenario_.missions[next_event_++];
    msgs::MissionRequest r;
    r.stamp = ctx_->now();
    r.mission_id = e.id;
    r.kind = e.kind == "append"   ? msgs::MissionRequest::Kind::kAppend
             : e.kind == "cancel" ? msgs::MissionRequest::Kind::kCancel
                                  : msgs::MissionRequest::Kind::kNew;
    for (const auto& g : e.goals) r.goals.push_back({g.x, g.y, 0, false, 0});
    out_.publish(std::move(r));
  }
}

}  // namespace onestack::sim
