// The trajectory controller in closed loop with the vehicle model (no runtime): signs of the
// feedback, a lateral step, a circle, an S-curve at 50 km/h, delay compensation, a plant whose
// delay and steering lag differ by 30 % from the controller's, and the steering-rate speed
// limit of the shuttle on a clothoid.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <tuple>

#include <catch2/catch.hpp>

#include "onestack/vehicles/vehicle.hpp"
#include "trajectory_controller.hpp"

using namespace onestack;

namespace {
const std::string kVehicles = std::string(ONESTACK_SOURCE_DIR) + "/vehicles/";

// A trajectory from (0, 0) heading +x with curvature kappa(s) and speed v(s), 0.5 m apart.
std::shared_ptr<msgs::Curvepoints> path(double length, const std::function<double(double)>& kappa,
                                        const std::function<double(double)>& speed) {
  auto t = std::make_shared<msgs::Curvepoints>();
  t->spacing = 0.5;
  t->generation = 1;
  double x = 0, y = 0, h = 0;
  const int n = std::min<int>(static_cast<int>(length / 0.5), msgs::Curvepoints::kCapacity - 1);
  for (int i = 0; i <= n; ++i) {
    const double s = i * 0.5;
    t->push_back({x, y, h, kappa(s), speed(s), 0});
    // exact arc to the next point (chord 0.5 m at the mean curvature)
    const double k = (kappa(s) + kappa(s + 0.5)) / 2, dh = k * 0.5;
    const double chord = std::abs(dh) > 1e-12 ? 2 * std::sin(dh / 2) / k : 0.5;
    x += chord * std::cos(h + dh / 2), y += chord * std::sin(h + dh / 2), h += dh;
  }
  return t;
}

struct Run {
  double rms = 0, max = 0, final_error = 0, max_overshoot = 0;  // lateral errors to the path (true pose)
  double max_rate_demand = 0;      // the largest |d front angle / dt| the commands asked for
  double speed_at = NAN;           // speed when reaching s_probe
  double min_accel_cmd = 0;
};

struct Setup {
  std::string vehicle = "cocar.yaml";
  double plant_delay_scale = 1, plant_lag_scale = 1;  // the simulated vehicle, against the file
  double start_offset = 0, start_speed = 0;
  double seconds = 20;
  double s_probe = -1;  // record the speed on reaching this arc length
  double skip_s = 0;    // errors counted from this arc length on
  std::vector<std::pair<std::string, runtime::ParamValue>> params;
};

// Lateral distance of (x, y) to the polyline, signed (left positive), with the arc length.
std::pair<double, double> lateral(const msgs::Curvepoints& t, double x, double y) {
  double best = INFINITY, sd = 0, s = 0;
  for (std::uint32_t i = 0; i + 1 < t.num_valid; ++i) {
    const auto &a = t.points[i], &b = t.points[i + 1];
    const double dx = b.x - a.x, dy = b.y - a.y, len2 = dx * dx + dy * dy;
    const double l = std::clamp(((x - a.x) * dx + (y - a.y) * dy) / len2, 0.0, 1.0);
    const double ex = x - (a.x + l * dx), ey = y - (a.y + l * dy), d = std::hypot(ex, ey);
    if (d < best) best = d, sd = (dx * ey - dy * ex) >= 0 ? d : -d, s = (i + l) * t.spacing;
  }
  return {sd, s};
}

Run drive(const std::shared_ptr<msgs::Curvepoints>& traj, const Setup& su) {
  auto plant = vehicles::VehicleDescription::load(kVehicles + su.vehicle);
  plant.actuator_delay *= su.plant_delay_scale;
  plant.steer_time_constant *= su.plant_lag_scale;
  vehicles::VehicleModel model(plant);
  model.reset({0, su.start_offset, 0, su.start_speed, 0, 0, 0, 0, 0});
  plugins::TrajectoryController tc;
  runtime::Params params = runtime::Params::defaults(plugins::TrajectoryController::schema());
  params.set("vehicle", kVehicles + su.vehicle);
  for (const auto& [k, v] : su.params) params.set(k, v);
  tc.apply(params, [](const std::string& f) { return f; });
  tc.start();
  stages::ControllerInputs in;
  in.trajectory = traj;
  Run r;
  double sq = 0, last_front = 0, prev_error = su.start_offset;
  int n = 0;
  bool crossed = false;
  const double s_end = (traj->num_valid - 1) * traj->spacing;
  for (int k = 0; k < static_cast<int>(su.seconds / 0.02); ++k) {
    const auto now = runtime::from_seconds(k * 0.02);
    const auto& s = model.state();
    auto pose = std::make_shared<msgs::Pose>();
    pose->pose.position = {s.x, s.y, 0};
    pose->pose.orientation = msgs::Quaternion::from_yaw(s.yaw);
    auto vs = std::make_shared<msgs::VehicleState>();
    vs->speed = s.v, vs->acceleration = s.a, vs->front_steering = s.front_steer, vs->rear_steering = s.rear_steer;
    in.pose = pose, in.vehicle = vs, in.now = now;
    auto cmd = tc.control(in);
    REQUIRE(cmd);
    if (k > 0) r.max_rate_demand = std::max(r.max_rate_demand, std::abs(cmd->front_steering - last_front) / 0.02);
    last_front = cmd->front_steering;
    r.min_accel_cmd = std::min(r.min_accel_cmd, cmd->acceleration);
    model.command(*cmd, now);
    model.step(0.02, now);
    const auto [e, sp] = lateral(*traj, model.state().x, model.state().y);
    if (su.s_probe >= 0 && std::isnan(r.speed_at) && sp >= su.s_probe) r.speed_at = model.state().v;
    if (std::getenv("TC_DEBUG") && k % 25 == 0)
      std::printf("t %.2f s %.1f v %.2f e %.3f fs %.4f cmd %.4f lim %.2f\n", k * 0.02, sp, model.state().v, e,
                  model.state().front_steer, cmd->front_steering, tc.debug().speed_limit);
    if (sp >= s_end - 5) break;  // near the end the projection clamps
    if (sp < su.skip_s) continue;
    // overshoot: the error's largest excursion to the other side after first crossing the path
    if (su.start_offset != 0) {
      if (!crossed && e * su.start_offset <= 0 && prev_error * su.start_offset > 0) crossed = true;
      if (crossed && e * su.start_offset < 0) r.max_overshoot = std::max(r.max_overshoot, std::abs(e));
    }
    prev_error = e;
    sq += e * e, ++n, r.max = std::max(r.max, std::abs(e));
    r.final_error = e;
  }
  r.rms = n ? std::sqrt(sq / n) : 0;
  return r;
}

const auto straight = [](double) { return 0.0; };
const auto constant = [](double v) { return [v](double) { return v; }; };
}  // namespace

TEST_CASE("trajectory controller: the feedback steers back towards the path, for each sign") {
  plugins::TrajectoryController tc;
  auto params = runtime::Params::defaults(plugins::TrajectoryController::schema());
  params.set("vehicle", kVehicles + "cocar.yaml");
  params.set("delay", 0.0);  // no prediction: the errors are those of the pose given
  tc.apply(params, [](const std::string& f) { return f; });
  const auto traj = path(100, straight, constant(5));
  const auto steer = [&](double y, double yaw) {
    tc.start();
    stages::ControllerInputs in;
    in.trajectory = traj;
    auto pose = std::make_shared<msgs::Pose>();
    pose->pose.position = {10, y, 0};
    pose->pose.orientation = msgs::Quaternion::from_yaw(yaw);
    auto vs = std::make_shared<msgs::VehicleState>();
    vs->speed = 5;
    in.pose = pose, in.vehicle = vs, in.now = runtime::from_seconds(1);
    const auto c = tc.control(in);
    REQUIRE(c);
    return std::pair{c->front_steering, tc.debug()};
  };
  // left of the path: steer right; right of it: steer left
  auto [left_angle, left_dbg] = steer(0.5, 0);
  CHECK(left_dbg.lateral_error == Approx(0.5));
  CHECK(left_angle < 0);
  CHECK(steer(-0.5, 0).first > 0);
  // heading left of the path's: steer right; heading right: steer left
  auto [yaw_angle, yaw_dbg] = steer(0, 0.1);
  CHECK(yaw_dbg.heading_error == Approx(0.1));
  CHECK(yaw_angle < 0);
  CHECK(steer(0, -0.1).first > 0);
  // on the path: straight ahead
  CHECK(steer(0, 0).first == Approx(0).margin(1e-12));
}

TEST_CASE("trajectory controller: curvature feed-forward through the inverse kinematics, both steering kinds") {
  for (const char* file : {"cocar.yaml", "ez10_shuttle.yaml"}) {
    INFO(file);
    const auto d = vehicles::VehicleDescription::load(kVehicles + file);
    plugins::TrajectoryController tc;
    auto params = runtime::Params::defaults(plugins::TrajectoryController::schema());
    params.set("vehicle", kVehicles + file);
    params.set("delay", 0.0);
    params.set("steer_lag", 0.0);
    tc.apply(params, [](const std::string& f) { return f; });
    const double k = 0.5 * d.max_curvature();
    const auto traj = path(200, [k](double) { return k; }, constant(2));
    tc.start();
    stages::ControllerInputs in;
    in.trajectory = traj;
    auto pose = std::make_shared<msgs::Pose>();
    pose->pose.position = {traj->points[10].x, traj->points[10].y, 0};
    pose->pose.orientation = msgs::Quaternion::from_yaw(traj->points[10].heading);
    auto vs = std::make_shared<msgs::VehicleState>();
    vs->speed = 2;
    std::tie(vs->front_steering, vs->rear_steering) = d.steering_for_curvature(k);  // on the circle already
    in.pose = pose, in.vehicle = vs, in.now = runtime::from_seconds(1);
    const auto c = tc.control(in);
    REQUIRE(c);
    CHECK(c->mode == msgs::ControlCommand::Mode::kAxleSteering);
    // on the path, the angles are the inverse kinematics of the path's curvature
    CHECK(d.curvature_for_steering(c->front_steering, c->rear_steering) == Approx(k).epsilon(1e-6));
    if (d.steering == vehicles::SteeringKind::kDualAxle) CHECK(c->rear_steering == Approx(-c->front_steering));
    else CHECK(c->rear_steering == 0);
  }
}

TEST_CASE("trajectory controller: a 1 m lateral step settles without overshoot beyond 10 %") {
  // the car at 10 m/s; the shuttle, whose steering turns 8 deg/s, at 4, 2 and 1.5 m/s
  for (const auto& [file, speed] : {std::pair{"cocar.yaml", 10.0}, std::pair{"ez10_shuttle.yaml", 4.0},
                                    std::pair{"ez10_shuttle.yaml", 2.0}, std::pair{"ez10_shuttle.yaml", 1.5}}) {
    INFO(file << " at " << speed << " m/s");
    Setup su;
    su.vehicle = file, su.start_offset = 1.0, su.start_speed = speed, su.seconds = 60;
    const auto r = drive(path(250, straight, constant(speed)), su);
    CHECK(r.max_overshoot < 0.1);
    CHECK(std::abs(r.final_error) < 0.03);
  }
}

TEST_CASE("trajectory controller: from standstill 1 m beside the path, the shuttle pulls in without a slalom") {
  Setup su;
  su.vehicle = "ez10_shuttle.yaml", su.start_offset = 1.0, su.start_speed = 0, su.seconds = 60;
  const auto r = drive(path(250, straight, [](double s) { return std::min(2.5, 0.5 + s); }), su);
  CHECK(r.max_overshoot < 0.1);
  CHECK(std::abs(r.final_error) < 0.03);
  CHECK(r.max <= 1.0 + 1e-9);  // never farther out than it started
}

TEST_CASE("trajectory controller: unusable inputs get a braking command and leave no trace") {
  plugins::TrajectoryController tc;
  auto params = runtime::Params::defaults(plugins::TrajectoryController::schema());
  params.set("vehicle", kVehicles + "cocar.yaml");
  tc.apply(params, [](const std::string& f) { return f; });
  tc.start();
  const auto good = path(100, straight, constant(5));
  auto cycle = [&](std::shared_ptr<msgs::Curvepoints> traj, double x, double speed, double seconds) {
    stages::ControllerInputs in;
    in.trajectory = traj;
    auto pose = std::make_shared<msgs::Pose>();
    pose->pose.position = {x, 0.2, 0};
    pose->pose.orientation = msgs::Quaternion::from_yaw(0);
    auto vs = std::make_shared<msgs::VehicleState>();
    vs->speed = speed;
    in.pose = pose, in.vehicle = vs, in.now = runtime::from_seconds(seconds);
    return tc.control(in);
  };
  const auto before = cycle(good, 10, 5, 1.00);
  REQUIRE(before);
  CHECK_FALSE(tc.debug().refused);
  auto nan_traj = std::make_shared<msgs::Curvepoints>(*good);
  nan_traj->points[3].curvature = NAN;
  auto one_point = std::make_shared<msgs::Curvepoints>(*good);
  one_point->num_valid = 1;
  for (const auto& [name, c] : {std::pair{"NaN pose", cycle(good, NAN, 5, 1.02)}, std::pair{"NaN speed", cycle(good, 10, NAN, 1.04)},
                                std::pair{"huge speed", cycle(good, 10, 1e9, 1.06)}, std::pair{"NaN in the trajectory", cycle(nan_traj, 10, 5, 1.08)},
                                std::pair{"one point", cycle(one_point, 10, 5, 1.10)}}) {
    INFO(name);
    REQUIRE(c);
    CHECK(tc.debug().refused);
    CHECK(c->acceleration < 0);
    CHECK(std::isfinite(c->front_steering));
  }
  // good inputs again: a finite command, as if nothing had happened
  const auto after = cycle(good, 10.1, 5, 1.12);
  REQUIRE(after);
  CHECK_FALSE(tc.debug().refused);
  CHECK(std::isfinite(after->front_steering));
  CHECK(std::isfinite(after->acceleration));
  CHECK(std::abs(after->front_steering - before->front_steering) < 0.05);
}

TEST_CASE("trajectory controller: a circle of 30 m radius in steady state") {
  for (const char* file : {"cocar.yaml", "ez10_shuttle.yaml"}) {
    INFO(file);
    Setup su;
    su.vehicle = file, su.start_speed = file[0] == 'c' ? 8 : 4, su.seconds = 30, su.skip_s = 20;
    const auto r = drive(path(250, [](double s) { return s < 5 ? 0.0 : 1.0 / 30; }, constant(su.start_speed)), su);
    CHECK(r.max < 0.05);
  }
}

namespace {
// An S-curve for 50 km/h: straight, a 120 m-radius left bend, a right bend, straight again,
// joined by 30 m clothoids (lateral acceleration 1.9 m/s^2 at 13.9 m/s).
double s_curve(double s) {
  const double r = 120, ramp = 30;
  auto ramp_to = [&](double s0, double k0, double k1) { return k0 + (k1 - k0) * std::clamp((s - s0) / ramp, 0.0, 1.0); };
  if (s < 40) return 0;
  if (s < 110) return ramp_to(40, 0, 1 / r);
  if (s < 170) return ramp_to(110, 1 / r, -1 / r);
  return ramp_to(170, -1 / r, 0);
}
}  // namespace

TEST_CASE("trajectory controller: 50 km/h through an S-curve, and a plant 30 % off the model") {
  const auto traj = path(255, s_curve, constant(13.9));
  Setup su;
  su.start_speed = 13.9, su.seconds = 19, su.skip_s = 10;
  const auto nominal = drive(traj, su);
  CHECK(nominal.rms <= 0.05);
  CHECK(nominal.max <= 0.20);
  for (double scale : {0.7, 1.3}) {
    INFO("plant delay and steering lag x" << scale);
    su.plant_delay_scale = su.plant_lag_scale = scale;
    const auto r = drive(traj, su);
    CHECK(r.rms <= 0.05);
    CHECK(r.max <= 0.20);
  }
}

TEST_CASE("trajectory controller: predicting over the delay tracks better than ignoring it") {
  // the car with 0.2 s of delay (twice its file's), the controller told the truth or nothing
  const auto traj = path(255, s_curve, constant(13.9));
  Setup su;
  su.start_speed = 13.9, su.seconds = 19, su.skip_s = 10, su.plant_delay_scale = 2.0;
  su.params = {{"delay", 0.2}};
  const auto with = drive(traj, su);
  su.params = {{"delay", 0.0}};
  const auto without = drive(traj, su);
  CHECK(with.rms < without.rms);
  CHECK(with.max < without.max);
}

TEST_CASE("trajectory controller: the shuttle slows ahead of a clothoid its steering rate cannot follow") {
  // a clothoid from straight to a 6.7 m radius over 7.5 m (dkappa/ds = 0.02 per m), planned
  // at the shuttle's top speed (5.6 m/s) or 2 m/s^2 of lateral acceleration, whichever is
  // lower. At its start the wheels must turn at v * (L / 2) * 0.02 rad/s: 9 deg/s at 5.6 m/s,
  // more than the shuttle's 8 deg/s. With 75 % of the rate planned for, the speed there may
  // be at most 0.75 * rate / ((L / 2) * 0.02).
  const auto d = vehicles::VehicleDescription::load(kVehicles + "ez10_shuttle.yaml");
  const auto kappa = [](double s) { return std::clamp((s - 60) * 0.02, 0.0, 0.15); };
  const auto speed = [&](double s) { return std::min(5.6, std::sqrt(2.0 / std::max(1e-9, kappa(s)))); };
  const auto traj = path(85, kappa, speed);  // 0.4 of a turn on the circle: no overlap
  const double v_limit = 0.75 * d.max_steer_rate / (d.wheelbase / 2 * 0.02);
  Setup su;
  su.vehicle = "ez10_shuttle.yaml", su.start_speed = 5.6, su.seconds = 40, su.s_probe = 60;
  const auto limited = drive(traj, su);
  INFO("limit at the clothoid's start " << v_limit << " m/s, speed there " << limited.speed_at);
  CHECK(limited.speed_at <= v_limit + 0.1);
  CHECK(limited.speed_at >= v_limit - 0.4);  // slowed to the bound, not far below it
  CHECK(limited.min_accel_cmd >= -1.5 - 1e-9);  // slowed within the comfort deceleration
  su.params = {{"steer_rate_speed_limit", false}};
  const auto unlimited = drive(traj, su);
  INFO("without the limit: " << unlimited.speed_at << " m/s; max error " << unlimited.max << " m against " << limited.max);
  CHECK(unlimited.speed_at > v_limit + 0.5);
  CHECK(limited.max < unlimited.max);  // the steering keeps up only when slowed
}
