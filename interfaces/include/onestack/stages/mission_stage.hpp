#pragma once
// Mission stage (paper Sec. II-D): accepts only compliant mission requests, keeps local
// routing continuous, supports appending goals, and publishes route and status.
#include <optional>
#include <vector>

#include "onestack/msgs/planning.hpp"
#include "onestack/msgs/pose.hpp"
#include "onestack/stages/stage_component.hpp"

namespace onestack::stages {

struct MissionInputs {
  runtime::Time now{0};
  std::vector<std::shared_ptr<const msgs::MissionRequest>> requests;  // new since last step
  std::shared_ptr<const msgs::Pose> pose;
};

struct MissionOutputs {
  std::optional<msgs::Route> route;    // set when the route changes
  std::optional<msgs::MissionStatus> status;  // set when the status changes
};

template <class Impl>
class MissionComponent;

class MissionStage : public Stage {
 public:
  static constexpr const char* kStageName = "mission";
  template <class Impl>
  using ComponentFor = MissionComponent<Impl>;
  virtual MissionOutputs update(const MissionInputs& in) = 0;
};

template <class Impl>
class MissionComponent final : public StageAdapterBase<Impl> {
 public:
  void configure(runtime::Context& ctx) override {
    requests_ = this->template input<msgs::MissionRequest>(ctx, topics::kMissionRequest);
    pose_ = this->template input<msgs::Pose>(ctx, topics::kPose);
    route_ = ctx.writer<msgs::Route>(topics::kRoute, {.latched = true});
    status_ = ctx.writer<msgs::MissionStatus>(topics::kMissionStatus, {.latched = true});
    this->configure_impl(ctx, runtime::Trigger::periodic(5));
  }
  void step() override {
    in_.now = this->ctx_->now();
    in_.requests.clear();
    while (auto r = requests_->take()) in_.requests.push_back(std::move(r));
    in_.pose = pose_->latest();
    MissionOutputs out = this->impl_.update(in_);
    if (out.route) {
      out.route->stamp = in_.now;
      route_.publish(std::move(*out.route));
    }
    if (out.status) {
      out.status->stamp = in_.now;
      status_.publish(std::move(*out.status));
    }
  }

 private:
  runtime::Reader<msgs::MissionRequest>* requests_ = nullptr;
  runtime::Reader<msgs::Pose>* pose_ = nullptr;
  runtime::Writer<msgs::Route> route_;
  runtime::Writer<msgs::MissionStatus> status_;
  MissionInputs in_;
};

}  // namespace onestack::stages
