#pragma once
// Prediction stage (paper Sec. II-C4): tracked objects in, the same objects with
// predicted trajectories and their probabilities out.
#include "onestack/msgs/environment.hpp"
#include "onestack/msgs/pose.hpp"
#include "onestack/msgs/reuse.hpp"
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
  // Writes the predicted object list into `out` (a loaned message, its objects empty).
  // Objects added with append() reuse the storage of earlier lists' objects, their
  // predictions included: no allocation in the steady state.
  virtual void predict(const PredictionInputs& in, msgs::ObjectList& out) = 0;

  // The adapter empties each loaned list through this before predict().
  void recycle(msgs::ObjectList& out) {
    recycler_.recycle(out.objects);
    if (out.objects.capacity() < reserve_) out.objects.reserve(reserve_);
  }

 protected:
  // An object appended to `out` with kept storage: its old contents are still there, so
  // set every field (msgs::assign_state for the tracked state; then the predictions).
  msgs::Object& append(msgs::ObjectList& out) { return recycler_.append(out.objects); }
  // Keeps `objects` objects ready (over all the lists readers hold), each with one
  // trajectory of room for `points` points: scenes within that allocate nothing, even the
  // first time they are this busy. Call from configure().
  void reserve(std::size_t objects, std::size_t points) {
    reserve_ = objects;
    recycler_.prepare(objects, [points](msgs::Object& o) {
      o.predictions.resize(1);
      o.predictions.front().points.reserve(points);
    });
  }

 private:
  msgs::Recycler<msgs::Object> recycler_;
  std::size_t reserve_ = 0;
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
    this->impl_.recycle(*out);
    this->impl_.predict(in, *out);
    out->stamp = in.objects->stamp;
    out_.publish(std::move(out));
    this->report_ok();
  }

 private:
  runtime::Reader<msgs::ObjectList>* objects_ = nullptr;
  runtime::Reader<msgs::Pose>* pose_ = nullptr;
  runtime::Writer<msgs::ObjectList> out_;
};

}  // namespace onestack::stages
