// Vehicle dynamics: integrates the vehicle model under control/command and publishes the
// vehicle state (odometry) and the exact ground-truth pose.
#include "sim_components.hpp"

namespace onestack::sim {

// The ego's odometry as the vehicle measures it (the scenario's speed scale and gyro bias)
// and its exact ground truth.
void publish_ego(rt::Time now, const vehicles::VehicleState& s, bool autonomous, const scenario::SensorFaults& faults,
                 rt::Writer<msgs::VehicleState>& state_out, rt::Writer<msgs::Pose>& truth_out) {
  msgs::VehicleState vs;
  vs.stamp = now;
  vs.speed = s.v * faults.odometry_speed_scale;
  vs.acceleration = s.a;
  vs.yaw_rate = s.yaw_rate + faults.odometry_yaw_rate_bias;
  vs.front_steering = s.front_steer;
  vs.rear_steering = s.rear_steer;
  vs.odometer = s.odometer;
  vs.autonomous = autonomous;
  state_out.publish(vs);
  msgs::Pose p;
  p.stamp = now;
  p.pose.position = {s.x, s.y, 0};
  p.pose.orientation = msgs::Quaternion::from_yaw(s.yaw);
  p.linear_velocity = {s.v, 0, 0};
  p.angular_velocity = {0, 0, s.yaw_rate};
  p.valid = true;
  truth_out.publish(p);
}

rt::ParamSchema SimVehicle::schema() {
  rt::ParamSchema s;
  add_scenario_params(s, true);
  s.add_double("rate_hz", 100, "Hz", "integration and publication rate", 10, 1000);
  s.add_double("command_timeout_ms", 200, "ms",
               "a controller silent this long after its last command makes the vehicle brake at its maximum "
               "deceleration, as a drive-by-wire watchdog does (0: off)",
               0, 10000);
  return s;
}

void SimVehicle::configure(rt::Context& ctx) {
  ctx_ = &ctx;
  scenario_ = load_scenario(ctx);
  model_ = std::make_unique<vehicles::VehicleModel>(load_vehicle(ctx));
  dt_ = 1.0 / ctx.params().get_double("rate_hz");
  command_timeout_ = rt::from_seconds(ctx.params().get_double("command_timeout_ms") * 1e-3);
  command_ = ctx.reader<msgs::ControlCommand>(topics::kControlCommand);
  state_out_ = ctx.writer<msgs::VehicleState>(topics::kVehicleState);
  truth_out_ = ctx.writer<msgs::Pose>(kGroundTruth);
  ctx.set_default_trigger(rt::Trigger::periodic(1.0 / dt_));
}

void SimVehicle::start() {
  vehicles::VehicleState s;
  s.x = scenario_.ego_start.x;
  s.y = scenario_.ego_start.y;
  s.yaw = scenario_.ego_start.yaw;
  if (scenario_.ego_start_at_center) {  // the file gives the body centre: back to the reference point
    const double off = model_->description().reference_to_center();
    s.x -= off * std::cos(s.yaw);
    s.y -= off * std::sin(s.yaw);
  }
  s.v = scenario_.ego_speed;
  model_->reset(s);
  first_ = true;
  commanded_ = timed_out_ = false;
}

void SimVehicle::step() {
  const rt::Time now = ctx_->now();
  if (auto c = command_->latest_if_new()) {
    model_->command(*c, now);
    commanded_ = true;
    timed_out_ = false;
    last_command_ = now;
    last_ = *c;
  } else if (commanded_ && !timed_out_ && command_timeout_.count() > 0 && now - last_command_ > command_timeout_) {
    timed_out_ = true;
    msgs::ControlCommand stop = last_;
    stop.stamp = now;
    stop.emergency_stop = true;
    model_->command(stop, now);
    ctx_->log().warn("no control command for {:.0f} ms: braking at the vehicle's maximum deceleration",
                     rt::to_seconds(now - last_command_) * 1e3);
    ctx_->status().warn("control commands timed out: braking");
  }
  if (!first_) model_->step(dt_, now - rt::from_seconds(dt_));
  first_ = false;
  const auto& s = model_->state();
  publish_ego(now, s, true, scenario_.sensors, state_out_, truth_out_);
}


rt::ParamSchema SimScriptedEgo::schema() {
  rt::ParamSchema s;
  add_scenario_params(s, false);
  s.add_double("rate_hz", 100, "Hz", "integration and publication rate", 10, 1000);
  return s;
}

void SimScriptedEgo::configure(rt::Context& ctx) {
  ctx_ = &ctx;
  scenario_ = load_scenario(ctx);
  dt_ = 1.0 / ctx.params().get_double("rate_hz");
  state_out_ = ctx.writer<msgs::VehicleState>(topics::kVehicleState);
  truth_out_ = ctx.writer<msgs::Pose>(kGroundTruth);
  ctx.set_default_trigger(rt::Trigger::periodic(1.0 / dt_));
}

void SimScriptedEgo::start() {
  x_ = scenario_.ego_start.x, y_ = scenario_.ego_start.y, yaw_ = scenario_.ego_start.yaw;
  v_ = scenario_.ego_speed, a_ = 0, yaw_rate_ = 0, odometer_ = 0;
  segment_ = 0, segment_t_ = 0;
  first_ = true;
  if (!scenario_.ego_script.empty()) {
    a_ = scenario_.ego_script.front().accel;
    yaw_rate_ = scenario_.ego_script.front().yaw_rate;
  }
}

void SimScriptedEgo::step() {
  const auto& script = scenario_.ego_script;
  if (!first_) {
    // The active segment's jerk and yaw rate over one step; a new segment may set the
    // acceleration. After the script: constant speed, straight on.
    double jerk = 0, yaw_accel = 0;
    if (segment_ < script.size()) jerk = script[segment_].jerk, yaw_accel = script[segment_].yaw_accel;
    else a_ = 0, yaw_rate_ = 0;
    const double v0 = v_, w0 = yaw_rate_;
    a_ += jerk * dt_;
    yaw_rate_ += yaw_accel * dt_;
    v_ = std::max(0.0, v_ + a_ * dt_);
    if (v_ == 0 && a_ < 0) a_ = 0;
    const double ds = 0.5 * (v0 + v_) * dt_, dyaw = 0.5 * (w0 + yaw_rate_) * dt_, yaw_mid = yaw_ + 0.5 * dyaw;
    x_ += ds * std::cos(yaw_mid);
    y_ += ds * std::sin(yaw_mid);
    yaw_ += dyaw;
    odometer_ += ds;
    if (segment_ < script.size() && (segment_t_ += dt_) >= script[segment_].duration_s - 1e-9) {
      segment_t_ = 0;
      if (++segment_ < script.size()) {
        if (script[segment_].has_accel) a_ = script[segment_].accel;
        if (script[segment_].has_yaw_rate) yaw_rate_ = script[segment_].yaw_rate;
      }
    }
  }
  first_ = false;
  vehicles::VehicleState st;
  st.x = x_, st.y = y_, st.yaw = yaw_, st.v = v_, st.a = a_, st.yaw_rate = yaw_rate_, st.odometer = odometer_;
  publish_ego(ctx_->now(), st, false, scenario_.sensors, state_out_, truth_out_);
}

}  // namespace onestack::sim
