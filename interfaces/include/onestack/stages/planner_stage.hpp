#pragma once
// Planner stage (paper Sec. II-F): a collision-free, comfortable trajectory inside the
// driving area, as Curvepoints. The adapter enforces the Curvepoints contract: it sets
// the stamp and a strictly increasing generation, and refuses a malformed trajectory.
#include "onestack/msgs/curvepoints.hpp"
#include "onestack/msgs/environment.hpp"
#include "onestack/msgs/planning.hpp"
#include "onestack/msgs/pose.hpp"
#include "onestack/msgs/sensors.hpp"
#include "onestack/stages/stage_component.hpp"

namespace onestack::stages {

struct PlannerInputs {
  runtime::Time now{0};
  std::shared_ptr<const msgs::Pose> pose;
  std::shared_ptr<const msgs::VehicleState> vehicle;
  std::shared_ptr<const msgs::DrivingArea> area;
  std::shared_ptr<const msgs::ManeuverLimits> limits;
  std::shared_ptr<const msgs::ObjectList> objects;      // predicted
  std::shared_ptr<const msgs::OccupancyGrid> costmap;
  std::shared_ptr<const msgs::Curvepoints> previous;    // this planner's last output
};

template <class Impl>
class PlannerComponent;

class PlannerStage : public Stage {
 public:
  static constexpr const char* kStageName = "planner";
  template <class Impl>
  using ComponentFor = PlannerComponent<Impl>;
  // Writes the trajectory into `out` (num_valid = 0 on entry); false = no trajectory.
  virtual bool plan(const PlannerInputs& in, msgs::Curvepoints& out) = 0;
};

// Shared by the planner and guard adapters: stamp, generation, contract check.
inline bool finish_curvepoints(runtime::Context& ctx, msgs::Curvepoints& out, std::uint64_t& generation,
                               const msgs::GeoPoint& reference) {
  out.stamp = ctx.now();
  out.generation = ++generation;
  out.reference = reference;
  if (std::string why = out.contract_violation(); !why.empty()) {
    ctx.status().error("trajectory violates the Curvepoints contract: " + why);
    return false;
  }
  return true;
}

template <class Impl>
class PlannerComponent final : public StageAdapterBase<Impl> {
 public:
  void configure(runtime::Context& ctx) override {
    pose_ = this->template input<msgs::Pose>(ctx, topics::kPose);
    vehicle_ = this->template input<msgs::VehicleState>(ctx, topics::kVehicleState, true);
    area_ = this->template input<msgs::DrivingArea>(ctx, topics::kDrivingArea, true);
    limits_ = this->template input<msgs::ManeuverLimits>(ctx, topics::kManeuverLimits, true);
    objects_ = this->template input<msgs::ObjectList>(ctx, topics::kPredictedObjects, true);
    costmap_ = this->template input<msgs::OccupancyGrid>(ctx, topics::kCostmap, true);
    out_ = ctx.writer<msgs::Curvepoints>(topics::kPlannedTrajectory, {.pool_slots = 4});
    this->configure_impl(ctx, runtime::Trigger::periodic(10));
  }
  void step() override {
    PlannerInputs in{this->ctx_->now(), pose_->latest(),    vehicle_->latest(), area_->latest(),
                     limits_->latest(),  objects_->latest(), costmap_->latest(), previous_};
    if (!this->require(in.pose, topics::kPose)) return;
    auto out = out_.loan();
    if (!out) return;
    out->num_valid = 0;
    out->car_index = 0;
    if (!this->impl_.plan(in, *out)) return;
    if (!finish_curvepoints(*this->ctx_, *out, generation_, in.pose->reference)) return;
    previous_ = std::move(out).freeze();
    out_.publish(previous_);
    this->report_ok();
  }

 private:
  runtime::Reader<msgs::Pose>* pose_ = nullptr;
  runtime::Reader<msgs::VehicleState>* vehicle_ = nullptr;
  runtime::Reader<msgs::DrivingArea>* area_ = nullptr;
  runtime::Reader<msgs::ManeuverLimits>* limits_ = nullptr;
  runtime::Reader<msgs::ObjectList>* objects_ = nullptr;
  runtime::Reader<msgs::OccupancyGrid>* costmap_ = nullptr;
  runtime::Writer<msgs::Curvepoints> out_;
  std::shared_ptr<const msgs::Curvepoints> previous_;
  std::uint64_t generation_ = 0;
};

}  // namespace onestack::stages
