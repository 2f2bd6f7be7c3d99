#pragma once
// Prediction stage (paper Sec. II-C4): tracked objects in, the same objects with
// predicted trajectories and their probabilities out.
#include "onestack/msgs/environment.hpp"
#include "onestack/msgs/pose.hpp"
#include "onestack/stages/stage_component.hpp"

namespace onestack::stages {

struct PredictionInputs {
  runtime::Time now{0};
  std::shared_ptr<const msgs::ObjectList> objects;
  std::shared_ptr<const msgs::Pose> pose;
};

template <class Impl>
class PredictionComponent;

class PredictionStage : public Stage {
 public:
  static constexpr const char* kStageName = "prediction";
  template <class Impl>
  using ComponentFor = PredictionComponent<Impl>;
  // Writes the predicted object list into `out` (a loaned message, cleared).
  virtual void predict(const PredictionInputs& in, msgs::ObjectList& out) = 0;
};

template <class Impl>
class PredictionComponent final : public StageAdapterBase<Impl> {
 public:
  void configure(runtime::Context& ctx) override {
    objects_ = this->template input<msgs::ObjectList>(ctx, topics::kObjects);
    pose_ = this->template input<msgs::Pose>(ctx, topics::kPose);
    out_ = ctx.writer<msgs::ObjectList>(topics::kPredictedObjects, {.pool_slots = 4});
    this->configure_impl(ctx, runtime::Trigger::on_message(topics::kObjects));
  }
  void step() override {
    PredictionInputs in{this->ctx_->now(), objects_->latest(), pose_->latest()};
    if (!this->require(in.objects, topics::kObjects)) return;
    auto out = out_.loan();
    if (!out) return;
    out->objects.clear();
    this->impl_.predict(in, *out);
    out->stamp = in.objects->stamp;
    out_.publish(std::move(out));
    this->ctx_->status().ok();
  }

 private:
  runtime::Reader<msgs::ObjectList>* objects_ = nullptr;
  runtime::Reader<msgs::Pose>* pose_ = nullptr;
  runtime::Writer<msgs::ObjectList> out_;
};

}  // namespace onestack::stages
