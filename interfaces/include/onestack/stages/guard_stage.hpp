#pragma once
// Guard stage (paper Sec. II-G1): checks the planned trajectory against a constraint
// and, while triggered, replaces its velocities by a braking profile. Guards chain:
// a guard reads port planning/trajectory and writes port guards/trajectory; to chain
// two, remap the first one's output and the second one's input to a topic between them.
#include <algorithm>
#include <cmath>
#include <string>
#include <string_view>

#include "onestack/msgs/curvepoints.hpp"
#include "onestack/msgs/environment.hpp"
#include "onestack/msgs/operator.hpp"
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
  // Whether the pipeline has a writer of perception/costmap at all (a perception stand-in
  // may publish none): a guard can tell "not yet" from "never".
  bool costmap_written = true;
};

// Caps velocities from the car index on by sqrt(v0^2 + 2 a s) (a < 0 brakes to a stop)
// and recomputes the accelerations; true if any point was lowered.
inline bool cap_velocity_profile(msgs::Curvepoints& t, double v0, double a) {
  bool lowered = false;
  for (std::uint32_t i = t.car_index; i < t.num_valid; ++i) {
    const double s = (i - t.car_index) * t.spacing;
    const double cap = std::sqrt(std::max(0.0, v0 * v0 + 2 * a * s));
    if (cap < t.points[i].velocity - 1e-6) {
      t.points[i].velocity = cap;
      lowered = true;
    }
  }
  for (std::uint32_t i = 0; i + 1 < t.num_valid; ++i) {
    const double v1 = t.points[i].velocity, v2 = t.points[i + 1].velocity;
    t.points[i].acceleration = (v2 * v2 - v1 * v1) / (2 * t.spacing);
  }
  return lowered;
}

// Operator commands (topic operator/command) hold every guard's output, whatever the
// guard: pause brakes at kPauseDecel to a standstill and holds, stop at kStopDecel,
// resume releases. A stop is latched: a pause does not soften it, only a resume lifts it.
// Who may send them is the DDS bridge's business (its command_sources allow-list).
struct OperatorHold {
  static constexpr double kPauseDecel = 1.5;  // m/s^2, comfortable
  static constexpr double kStopDecel = 5.0;   // m/s^2, firm but not an emergency stop
  bool held = false;
  msgs::OperatorCommand last;
  // False when the command changes nothing (a pause under a latched stop, a recorder command).
  bool apply(const msgs::OperatorCommand& c) {
    using K = msgs::OperatorCommand::Kind;
    if (c.command == K::kRecordStart || c.command == K::kRecordStop) return false;
    if (held && last.command == K::kStop && c.command == K::kPause) return false;
    last = c;
    held = c.command != K::kResume;
    return true;
  }
  double decel() const { return last.command == msgs::OperatorCommand::Kind::kStop ? kStopDecel : kPauseDecel; }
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
  // Why the last guard() was triggered, for the status ("" when it gives no reason).
  virtual std::string_view violation() const { return {}; }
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
    operator_ = this->template input<msgs::OperatorCommand>(ctx, topics::kOperatorCommand, true);
    out_ = ctx.writer<msgs::Curvepoints>(topics::kGuardedTrajectory, {.pool_slots = 4});
    status_text_.reserve(runtime::StatusReporter::kMessageReserve);  // no allocation when a reason first shows
    this->configure_impl(ctx, runtime::Trigger::on_message(topics::kPlannedTrajectory));
  }
  void step() override {
    GuardInputs in{this->ctx_->now(), in_->latest(), pose_->latest(), vehicle_->latest(), objects_->latest(),
                   costmap_->latest(), costmap_->topic().has_writer()};
    while (auto c = operator_->take()) {
      using K = msgs::OperatorCommand::Kind;
      if (c->command == K::kRecordStart || c->command == K::kRecordStop) continue;  // the recorder's
      const bool changed = hold_.apply(*c);
      this->ctx_->log().warn("operator {}{}{}{}", msgs::to_string(c->command),
                             c->source.empty() ? "" : " from " + c->source, c->reason.empty() ? "" : ": " + c->reason,
                             changed ? "" : " (ignored: the stop stays latched until a resume)");
    }
    if (!this->require(in.trajectory, topics::kPlannedTrajectory)) return;
    auto out = out_.loan();
    if (!out) return;
    *out = *in.trajectory;
    const bool triggered = this->impl_.guard(in, *out);
    if (hold_.held) cap_velocity_profile(*out, in.vehicle ? std::max(0.0, in.vehicle->speed) : 0.0, -hold_.decel());
    if (!finish_curvepoints(*this->ctx_, *out, generation_, in.trajectory->reference)) return;
    out_.publish(std::move(out));
    if (hold_.held)
      this->ctx_->status().warn(std::string("operator ") + msgs::to_string(hold_.last.command) + ": holding the vehicle",
                                {{"source", hold_.last.source}, {"reason", hold_.last.reason}});
    else if (triggered) {
      // Into kept storage: a triggered guard reports every cycle without allocating.
      const std::string_view why = this->impl_.violation();
      status_text_.assign("triggered: ").append(why.empty() ? std::string_view("braking profile applied") : why);
      this->ctx_->status().warn(status_text_);
    }
    else this->ctx_->status().ok();
  }

 private:
  runtime::Reader<msgs::Curvepoints>* in_ = nullptr;
  runtime::Reader<msgs::Pose>* pose_ = nullptr;
  runtime::Reader<msgs::VehicleState>* vehicle_ = nullptr;
  runtime::Reader<msgs::ObjectList>* objects_ = nullptr;
  runtime::Reader<msgs::OccupancyGrid>* costmap_ = nullptr;
  runtime::Reader<msgs::OperatorCommand>* operator_ = nullptr;
  OperatorHold hold_;
  std::string status_text_;
  runtime::Writer<msgs::Curvepoints> out_;
  std::uint64_t generation_ = 0;
};

}  // namespace onestack::stages
