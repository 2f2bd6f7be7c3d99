#pragma once
// Controller stage (paper Sec. II-G2): projects the vehicle onto the guarded
// trajectory and computes the control command for the vehicle.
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
    if (!cmd) return;
    cmd->stamp = in.now;
    out_.publish(*cmd);
    this->ctx_->status().ok();
  }

 private:
  runtime::Reader<msgs::Curvepoints>* trajectory_ = nullptr;
  runtime::Reader<msgs::Pose>* pose_ = nullptr;
  runtime::Reader<msgs::VehicleState>* vehicle_ = nullptr;
  runtime::Writer<msgs::ControlCommand> out_;
};

}  // namespace onestack::stages
