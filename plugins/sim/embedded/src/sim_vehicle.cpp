// Vehicle dynamics: integrates the vehicle model under control/command and publishes the
// vehicle state (odometry) and the exact ground-truth pose.
#include "sim_components.hpp"

namespace onestack::sim {

rt::ParamSchema SimVehicle::schema() {
  rt::ParamSchema s;
  add_scenario_params(s, true);
  s.add_double("rate_hz", 100, "Hz", "integration and publication rate", 10, 1000);
  return s;
}

void SimVehicle::configure(rt::Context& ctx) {
  ctx_ = &ctx;
  scenario_ = load_scenario(ctx);
  model_ = std::make_unique<vehicles::VehicleModel>(load_vehicle(ctx));
  dt_ = 1.0 / ctx.params().get_double("rate_hz");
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
  s.v = scenario_.ego_speed;
  model_->reset(s);
  first_ = true;
}

void SimVehicle::step() {
  const rt::Time now = ctx_->now();
  if (auto c = command_->latest_if_new()) model_->command(*c, now);
  if (!first_) model_->step(dt_, now - rt::from_seconds(dt_));
  first_ = false;
  const auto& s = model_->state();
  msgs::VehicleState vs;
  vs.stamp = now;
  vs.speed = s.v;
  vs.acceleration = s.a;
  vs.yaw_rate = s.yaw_rate;
  vs.front_steering = s.front_steer;
  vs.rear_steering = s.rear_steer;
  vs.odometer = s.odometer;
  vs.autonomous = true;
  state_out_.publish(vs);
  msgs::Pose p;
  p.stamp = now;
  p.pose.position = {s.x, s.y, 0};
  p.pose.orientation = msgs::Quaternion::from_yaw(s.yaw);
  p.linear_velocity = {s.v, 0, 0};
  p.angular_velocity = {0, 0, s.yaw_rate};
  p.valid = true;
  truth_out_.publish(p);
}

}  // namespace onestack::sim
