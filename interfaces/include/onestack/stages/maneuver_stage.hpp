#pragma once
// Maneuver stage (paper Sec. II-E): from the route and the situation (objects, V2X
// signal phases), the driving area the planner may use and the maneuver limits.
#include "onestack/msgs/environment.hpp"
#include "onestack/msgs/planning.hpp"
#include "onestack/msgs/pose.hpp"
#include "onestack/msgs/v2x.hpp"
#include "onestack/stages/stage_component.hpp"

namespace onestack::stages {

struct ManeuverInputs {
  runtime::Time now{0};
  std::shared_ptr<const msgs::Route> route;
  std::shared_ptr<const msgs::Pose> pose;
  std::shared_ptr<const msgs::ObjectList> objects;  // predicted
  std::shared_ptr<const msgs::V2xSpat> spat;
};

template <class Impl>
class ManeuverComponent;

class ManeuverStage : public Stage {
 public:
  static constexpr const char* kStageName = "maneuver";
  template <class Impl>
  using ComponentFor = ManeuverComponent<Impl>;
  // Fills the driving area and limits; returns false when there is nothing to drive.
  virtual bool decide(const ManeuverInputs& in, msgs::DrivingArea& area, msgs::ManeuverLimits& limits) = 0;
};

template <class Impl>
class ManeuverComponent final : public StageAdapterBase<Impl> {
 public:
  void configure(runtime::Context& ctx) override {
    route_ = this->template input<msgs::Route>(ctx, topics::kRoute);
    pose_ = this->template input<msgs::Pose>(ctx, topics::kPose);
    objects_ = this->template input<msgs::ObjectList>(ctx, topics::kPredictedObjects, true);
    spat_ = this->template input<msgs::V2xSpat>(ctx, topics::kV2xSpat, true);
    area_ = ctx.writer<msgs::DrivingArea>(topics::kDrivingArea, {.pool_slots = 4});
    limits_ = ctx.writer<msgs::ManeuverLimits>(topics::kManeuverLimits);
    this->configure_impl(ctx, runtime::Trigger::periodic(10));
  }
  void step() override {
    ManeuverInputs in{this->ctx_->now(), route_->latest(), pose_->latest(), objects_->latest(), spat_->latest()};
    if (!this->require(in.route, topics::kRoute) || !this->require(in.pose, topics::kPose)) return;
    auto area = area_.loan();
    if (!area) return;
    area->left.clear();
    area->right.clear();
    area->speed_limit.clear();
    msgs::ManeuverLimits limits;
    if (!this->impl_.decide(in, *area, limits)) return;
    area->stamp = in.now;
    area->route_revision = in.route->revision;
    limits.stamp = in.now;
    area_.publish(std::move(area));
    limits_.publish(limits);
    this->ctx_->status().ok();
  }

 private:
  runtime::Reader<msgs::Route>* route_ = nullptr;
  runtime::Reader<msgs::Pose>* pose_ = nullptr;
  runtime::Reader<msgs::ObjectList>* objects_ = nullptr;
  runtime::Reader<msgs::V2xSpat>* spat_ = nullptr;
  runtime::Writer<msgs::DrivingArea> area_;
  runtime::Writer<msgs::ManeuverLimits> limits_;
};

}  // namespace onestack::stages
