#pragma once
// Controller stage (paper Sec. II-G2): projects the vehicle onto the guarded
// trajectory and computes the control command for the vehicle.
//
// The adapter does not trust a trajectory that has gone stale (older than the pipeline's
// silence timeout for guards/trajectory, by default the topic table's 3 periods + 100 ms:
// the planner or a guard has stopped, hung or faulted): the controller keeps steering
// along it, but the speed is capped by a braking ramp at kStaleTrajectoryDecel from the
// speed when it went stale, down to a standstill; without a command from the controller
// it commands a stop.
#include <algorithm>
#include <optional>

#include "onestack/msgs/curvepoints.hpp"
#include "onestack/msgs/planning.hpp"
#include "onestack/msgs/pose.hpp"
#include "onestack/msgs/sensors.hpp"
#include "onestack/stages/stage_component.hpp"

namespace onestack::stages {

struct ControllerInputs {
  runtime::Time now{0};
  std::shared_ptr<const msgs::Curvepoints> trajectory;
  std::shared_ptr<const msgs::Pose> pose;
  std::shared_ptr<const msgs::VehicleState> vehicle;
};

// Braking on a stale trajectory: firm, within either vehicle's deceleration limit (shuttle: 3).
inline constexpr double kStaleTrajectoryDecel = 3.0;  // m/s^2

template <class Impl>
class ControllerComponent;

class ControllerStage : public Stage {
 public:
  static constexpr const char* kStageName = "controller";
  template <class Impl>
  using ComponentFor = ControllerComponent<Impl>;
  virtual std::optional<msgs::ControlCommand> control(const ControllerInputs& in) = 0;
};

template <class Impl>
class ControllerComponent final : public StageAdapterBase<Impl> {
 public:
  void configure(runtime::Context& ctx) override {
    trajectory_ = this->template input<msgs::Curvepoints>(ctx, topics::kGuardedTrajectory);
    pose_ = this->template input<msgs::Pose>(ctx, topics::kPose);
    vehicle_ = this->template input<msgs::VehicleState>(ctx, topics::kVehicleState, true);
    out_ = ctx.writer<msgs::ControlCommand>(topics::kControlCommand);
    this->configure_impl(ctx, runtime::Trigger::periodic(50));
  }
  void start() override {
    stale_after_ = this->ctx_->silence_timeout(topics::kGuardedTrajectory);
    if (stale_after_.count() == 0) stale_after_ = topics::silence_timeout(topics::kGuardedTrajectory);
    stale_ = false;
    StageAdapterBase<Impl>::start();
  }
  void step() override {
    ControllerInputs in{this->ctx_->now(), trajectory_->latest(), pose_->latest(), vehicle_->latest()};
    if (!this->require(in.pose, topics::kPose) || !this->require(in.trajectory, topics::kGuardedTrajectory)) {
      // Without a trajectory or pose the only safe command is to stop.
      msgs::ControlCommand stop;
      stop.stamp = in.now;
      stop.acceleration = -3.0;
      stop.emergency_stop = true;
      out_.publish(stop);
      return;
    }
    auto cmd = this->impl_.control(in);
    const runtime::Duration age = in.now - runtime::Time(in.trajectory->stamp);
    const bool stale = stale_after_.count() > 0 && age > stale_after_;
    if (!cmd && stale) {
      cmd.emplace();
      cmd->acceleration = -kStaleTrajectoryDecel;
      cmd->emergency_stop = true;
    }
    if (!cmd) return;
    cmd->stamp = in.now;
    if (stale) {
      if (!stale_) {
        stale_ = true;
        stale_since_ = in.now;
        stale_v0_ = in.vehicle ? std::max(0.0, in.vehicle->speed) : std::max(0.0, cmd->velocity);
        this->ctx_->log().warn("{} is {:.0f} ms old: braking along it", this->ctx_->topic_for(topics::kGuardedTrajectory),
                               runtime::to_seconds(age) * 1e3);
      }
      const double cap = std::max(0.0, stale_v0_ - kStaleTrajectoryDecel * runtime::to_seconds(in.now - stale_since_));
      cmd->velocity = std::min(cmd->velocity, cap);
      cmd->acceleration = std::min(cmd->acceleration, -kStaleTrajectoryDecel);
      out_.publish(*cmd);
      this->ctx_->status().warn(this->ctx_->topic_for(topics::kGuardedTrajectory) + " is stale: braking",
                                {{"age_ms", std::to_string(static_cast<long>(runtime::to_seconds(age) * 1e3))}});
      return;
    }
    stale_ = false;
    out_.publish(*cmd);
    this->ctx_->status().ok();
  }

 private:
  runtime::Reader<msgs::Curvepoints>* trajectory_ = nullptr;
  runtime::Reader<msgs::Pose>* pose_ = nullptr;
  runtime::Reader<msgs::VehicleState>* vehicle_ = nullptr;
  runtime::Writer<msgs::ControlCommand> out_;
  runtime::Duration stale_after_{0};
  bool stale_ = false;
  runtime::Time stale_since_{0};
  double stale_v0_ = 0;
};

}  // namespace onestack::stages
