#pragma once
// Guard stage (paper Sec. II-G1): checks the planned trajectory against a constraint
// and, while triggered, replaces its velocities by a braking profile. Guards chain:
// a guard reads port planning/trajectory and writes port guards/trajectory; to chain
// two, remap the first one's output and the second one's input to a topic between them.
#include "onestack/msgs/curvepoints.hpp"
#include "onestack/msgs/environment.hpp"
#include "onestack/msgs/pose.hpp"
#include "onestack/msgs/sensors.hpp"
#include "onestack/stages/planner_stage.hpp"
#include "onestack/stages/stage_component.hpp"

namespace onestack::stages {

struct GuardInputs {
  runtime::Time now{0};
  std::shared_ptr<const msgs::Curvepoints> trajectory;
  std::shared_ptr<const msgs::Pose> pose;
  std::shared_ptr<const msgs::VehicleState> vehicle;
  std::shared_ptr<const msgs::ObjectList> objects;
  std::shared_ptr<const msgs::OccupancyGrid> costmap;
};

template <class Impl>
class GuardComponent;

class GuardStage : public Stage {
 public:
  static constexpr const char* kStageName = "guard";
  template <class Impl>
  using ComponentFor = GuardComponent<Impl>;
  // `out` starts as a copy of the input trajectory; modify it. Return true while triggered.
  virtual bool guard(const GuardInputs& in, msgs::Curvepoints& out) = 0;
};

template <class Impl>
class GuardComponent final : public StageAdapterBase<Impl> {
 public:
  void configure(runtime::Context& ctx) override {
    in_ = this->template input<msgs::Curvepoints>(ctx, topics::kPlannedTrajectory);
    pose_ = this->template input<msgs::Pose>(ctx, topics::kPose);
    vehicle_ = this->template input<msgs::VehicleState>(ctx, topics::kVehicleState, true);
    objects_ = this->template input<msgs::ObjectList>(ctx, topics::kPredictedObjects, true);
    costmap_ = this->template input<msgs::OccupancyGrid>(ctx, topics::kCostmap, true);
    out_ = ctx.writer<msgs::Curvepoints>(topics::kGuardedTrajectory, {.pool_slots = 4});
    this->configure_impl(ctx, runtime::Trigger::on_message(topics::kPlannedTrajectory));
  }
  void step() override {
    GuardInputs in{this->ctx_->now(), in_->latest(), pose_->latest(), vehicle_->latest(), objects_->latest(),
                   costmap_->latest()};
    if (!this->require(in.trajectory, topics::kPlannedTrajectory)) return;
    auto out = out_.loan();
    if (!out) return;
    *out = *in.trajectory;
    const bool triggered = this->impl_.guard(in, *out);
    if (!finish_curvepoints(*this->ctx_, *out, generation_, in.trajectory->reference)) return;
    out_.publish(std::move(out));
    if (triggered) this->ctx_->status().warn("triggered: braking profile applied");
    else this->ctx_->status().ok();
  }

 private:
  runtime::Reader<msgs::Curvepoints>* in_ = nullptr;
  runtime::Reader<msgs::Pose>* pose_ = nullptr;
  runtime::Reader<msgs::VehicleState>* vehicle_ = nullptr;
  runtime::Reader<msgs::ObjectList>* objects_ = nullptr;
  runtime::Reader<msgs::OccupancyGrid>* costmap_ = nullptr;
  runtime::Writer<msgs::Curvepoints> out_;
  std::uint64_t generation_ = 0;
};

}  // namespace onestack::stages
