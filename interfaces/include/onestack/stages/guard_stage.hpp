#pragma once
// Guard stage (paper Sec. II-G1): checks the planned trajectory against a constraint
// and, while triggered, replaces its velocities by a braking profile. Guards chain:
// a guard reads port planning/trajectory and writes port guards/trajectory; to chain
// two, remap the first one's output and the second one's input to a topic between them.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <string_view>
#include <type_traits>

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
  std::shared_ptr<const msgs::DrivingArea> area;
  // Whether the pipeline has a writer of perception/costmap at all (a perception stand-in
  // may publish none): a guard can tell "not yet" from "never".
  bool costmap_written = true;
};

// The guard adapter's default trigger: on planning/trajectory, and every 0.15 s while it is
// silent (1.5 periods of a 10 Hz planner), so a guard notices a planner that stopped.
inline constexpr runtime::Duration kGuardSilenceTimeout = std::chrono::milliseconds(150);

// Where the vehicle's reference point (x, y) is on the trajectory: the index of the point
// starting the nearest segment and the distance along it (0 when there is no segment).
struct TrajectoryPosition {
  std::uint32_t index = 0;
  double along = 0;  // m past points[index]
};
inline TrajectoryPosition locate(const msgs::Curvepoints& t, double x, double y) {
  TrajectoryPosition best;
  double best_d2 = std::numeric_limits<double>::infinity();
  for (std::uint32_t i = 0; i + 1 < t.num_valid; ++i) {
    const auto &a = t.points[i], &b = t.points[i + 1];
    const double dx = b.x - a.x, dy = b.y - a.y, l2 = dx * dx + dy * dy;
    const double f = l2 > 0 ? std::clamp(((x - a.x) * dx + (y - a.y) * dy) / l2, 0.0, 1.0) : 0.0;
    const double ex = a.x + f * dx - x, ey = a.y + f * dy - y, d2 = ex * ex + ey * ey;
    if (d2 < best_d2) best_d2 = d2, best = {i, f * std::sqrt(l2)};
  }
  return best;
}
// The vehicle's position on `t`: its pose located, or the plan's car_index without a pose.
inline TrajectoryPosition vehicle_position(const GuardInputs& in, const msgs::Curvepoints& t) {
  return in.pose ? locate(t, in.pose->pose.position.x, in.pose->pose.position.y) : TrajectoryPosition{t.car_index, 0.0};
}

// The guards' common structure (paper Sec. II-G1): triggered at start and while a violation
// is detected, the trajectory's velocities are capped by a braking profile from the
// vehicle's current speed; once the violation is gone, by an acceleration profile from the
// current speed until the planner's speeds are below it everywhere, then passed through.
// Both profiles run from the vehicle's position on the trajectory and limit jerk:
// - braking lifts off a positive acceleration at once, then builds the deceleration at
//   `brake_jerk` up to `brake_decel`, and holds it to a standstill;
// - recovery starts from the vehicle's acceleration (clamped to [-brake_decel, accel]) and
//   ramps at `recover_jerk` up to `recover_accel`.
class GuardProfile {
 public:
  struct Limits {
    double brake_decel = 4.0, brake_jerk = 4.0, recover_accel = 1.0, recover_jerk = 2.0;
    // Each at most the vehicle's (a limit <= 0 there means none given).
    Limits within(double max_deceleration, double max_acceleration, double max_jerk) const {
      Limits l = *this;
      const auto cap = [](double& v, double m) {
        if (m > 0) v = std::min(v, m);
      };
      cap(l.brake_decel, max_deceleration);
      cap(l.recover_accel, max_acceleration);
      cap(l.brake_jerk, max_jerk);
      cap(l.recover_jerk, max_jerk);
      return l;
    }
  };
  enum class State { kTriggered, kRecovering, kNominal };

  // Braking for an emergency (a conflict nearer than the normal profile stops): the
  // vehicle's own deceleration and jerk.
  void set_emergency(double decel, double jerk) { emergency_decel_ = decel, emergency_jerk_ = jerk; }
  double emergency_decel() const { return emergency_decel_; }
  double emergency_jerk() const { return emergency_jerk_; }
  void set_limits(const Limits& l) {
    l_ = l;
    emergency_decel_ = std::max(emergency_decel_, l.brake_decel), emergency_jerk_ = std::max(emergency_jerk_, l.brake_jerk);
  }
  const Limits& limits() const { return l_; }
  State state() const { return state_; }
  void reset() { state_ = State::kTriggered; }

  // Where the braking profile from (v0, a0) comes to a standstill (m).
  double stopping_distance(double v0, double a0) const {
    constexpr double kDt = 0.01;
    double s = 0, v = std::clamp(v0, 0.0, kMaxSpeed), a = std::clamp(a0, -20.0, 0.0);
    for (int k = 0; v > 0 && k < 100000; ++k) {  // at most 1000 s of profile
      const double a1 = std::max(-l_.brake_decel, a - l_.brake_jerk * kDt);
      const double v1 = std::max(0.0, v + 0.5 * (a + a1) * kDt);
      s += 0.5 * (v + v1) * kDt, v = v1, a = a1;
    }
    return s;
  }

  // The vehicle's speed and acceleration as the profiles start from: a missing, non-finite
  // or absurd speed (above kMaxSpeed) counts as 0, so a braking profile asks for a stop at
  // once (the input guard names the broken state).
  static constexpr double kMaxSpeed = 100.0;  // m/s
  static std::pair<double, double> start_state(const GuardInputs& in) {
    double v0 = in.vehicle ? in.vehicle->speed : 0.0, a0 = in.vehicle ? in.vehicle->acceleration : 0.0;
    if (!(std::abs(v0) <= kMaxSpeed)) v0 = 0.0;
    if (!std::isfinite(a0)) a0 = 0.0;
    return {std::max(0.0, v0), std::clamp(a0, -20.0, 20.0)};
  }

  // One guard cycle on `out` (a copy of the input trajectory): true while triggered. An
  // emergency brakes at the emergency deceleration and jerk instead.
  bool apply(bool violation, const GuardInputs& in, msgs::Curvepoints& out, bool emergency = false) {
    const TrajectoryPosition at = vehicle_position(in, out);
    const auto [v0, a0] = start_state(in);
    if (violation) state_ = State::kTriggered;
    else if (state_ == State::kTriggered) state_ = State::kRecovering;
    if (state_ == State::kTriggered) {
      if (violation && emergency) cap(out, at, v0, std::min(a0, 0.0), -emergency_jerk_, -emergency_decel_);
      else cap(out, at, v0, std::min(a0, 0.0), -l_.brake_jerk, -l_.brake_decel);
      return true;
    }
    if (state_ == State::kRecovering &&
        !cap(out, at, v0, std::clamp(a0, -l_.brake_decel, l_.recover_accel), l_.recover_jerk, l_.recover_accel))
      state_ = State::kNominal;
    return false;
  }

  // Caps the velocities from `at` on by the speed of a motion from (v0, a0) whose
  // acceleration moves at `jerk` towards `a_end` and then holds it (stopping at zero
  // speed); points behind `at` get v0 at most. Recomputes the accelerations. True if any
  // point was lowered.
  static bool cap(msgs::Curvepoints& t, TrajectoryPosition at, double v0, double a0, double jerk, double a_end) {
    constexpr double kDt = 0.01;  // s, integration step of the profile
    bool lowered = false;
    const auto lower = [&](msgs::CurvePoint& p, double v) {
      if (v < p.velocity - 1e-6) p.velocity = v, lowered = true;
    };
    for (std::uint32_t i = 0; i <= at.index && i < t.num_valid; ++i) lower(t.points[i], v0);
    double s = at.along, v = std::clamp(v0, 0.0, kMaxSpeed), a = std::clamp(a0, -20.0, 20.0);  // s: relative to points[at.index]
    long steps = 0;  // at most 1000 s of profile over the whole trajectory
    for (std::uint32_t i = at.index + 1; i < t.num_valid; ++i) {
      const double target = (i - at.index) * t.spacing;
      // Braking ends at a standstill; an acceleration profile always gets going again.
      double s_prev = s, v_prev = v;
      while (s < target && (v > 0 || a_end > 0) && ++steps < 100000) {
        s_prev = s, v_prev = v;
        const double a1 = jerk < 0 ? std::max(a_end, a + jerk * kDt) : std::min(a_end, a + jerk * kDt);
        const double v1 = std::max(0.0, v + 0.5 * (a + a1) * kDt);
        a = a1;
        s += 0.5 * (v + v1) * kDt;
        v = v1;
      }
      // The speed at the point itself, between the two integration steps around it.
      const double f = s > s_prev && s > target ? (target - s_prev) / (s - s_prev) : 1.0;
      lower(t.points[i], s >= target ? v_prev + f * (v - v_prev) : v);
    }
    for (std::uint32_t i = 0; i + 1 < t.num_valid; ++i) {
      const double va = t.points[i].velocity, vb = t.points[i + 1].velocity;
      t.points[i].acceleration = (vb * vb - va * va) / (2 * t.spacing);
    }
    if (t.num_valid > 0 && lowered) t.points[t.num_valid - 1].acceleration = 0;
    return lowered;
  }

 private:
  Limits l_;
  double emergency_decel_ = 0, emergency_jerk_ = 0;
  State state_ = State::kTriggered;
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

// A guard on the common structure: it only says whether the trajectory keeps its
// constraint. The stale-trajectory check, the profiles and the reporting are shared.
class ConstraintGuard : public GuardStage {
 public:
  struct Violation {
    std::string_view why;      // "" = none; must outlive the next check (static text or kept storage)
    bool input_fault = false;  // missing / stale / broken inputs: a fault of the stack (logged at warn)
    bool emergency = false;    // brake at the vehicle's deceleration and jerk (see needs_emergency)
    explicit operator bool() const { return !why.empty(); }
  };
  static constexpr std::string_view kStaleTrajectory = "the planned trajectory is stale";

  // "" when `trajectory` keeps the constraint (it is not stale: checked before).
  virtual Violation check(const GuardInputs& in, const msgs::Curvepoints& trajectory) = 0;

  // The parameters every guard on this structure takes (add them to its schema).
  static void add_common_params(runtime::ParamSchema& s) {
    s.add_double("brake_decel", 4.0, "m/s^2", "braking profile deceleration (at most the vehicle's max_deceleration)", 0.5, 10)
        .add_double("brake_jerk", 4.0, "m/s^3", "how fast the braking profile builds up (at most the vehicle's max_jerk)", 0.5, 50)
        .add_double("recover_accel", 1.0, "m/s^2",
                    "acceleration profile after a release (at most the vehicle's max_acceleration)", 0.1, 10)
        .add_double("recover_jerk", 2.0, "m/s^3", "how fast the acceleration profile builds up (at most the vehicle's max_jerk)",
                    0.1, 50)
        .add_double("max_trajectory_age", 0.25, "s",
                    "a trajectory older than this (by its stamp) is a violation; below the controller's 0.4 s stale brake, "
                    "since a braking guard republishes",
                    0.05, 0.35);
  }
  // Reads them; the profiles stay within the vehicle's limits (<= 0: none given).
  void configure_common(runtime::Context& ctx, double max_deceleration, double max_acceleration, double max_jerk) {
    ctx_ = &ctx;
    const auto& p = ctx.params();
    const GuardProfile::Limits asked{p.get_double("brake_decel"), p.get_double("brake_jerk"), p.get_double("recover_accel"),
                                     p.get_double("recover_jerk")};
    profile_.set_emergency(max_deceleration, max_jerk);
    profile_.set_limits(asked.within(max_deceleration, max_acceleration, max_jerk));
    max_age_ = runtime::from_seconds(p.get_double("max_trajectory_age"));
    logged_.reserve(runtime::StatusReporter::kMessageReserve);  // a change of reason allocates nothing
    const auto& l = profile_.limits();
    if (l.brake_decel < asked.brake_decel || l.brake_jerk < asked.brake_jerk || l.recover_accel < asked.recover_accel ||
        l.recover_jerk < asked.recover_jerk)
      ctx.log().info("profiles limited by the vehicle: brake {} m/s^2 at {} m/s^3, recover {} m/s^2 at {} m/s^3", l.brake_decel,
                     l.brake_jerk, l.recover_accel, l.recover_jerk);
  }
  void set_profile_limits(const GuardProfile::Limits& l, runtime::Duration max_trajectory_age, double emergency_decel = 0,
                          double emergency_jerk = 0) {
    profile_.set_emergency(emergency_decel, emergency_jerk);
    profile_.set_limits(l);
    max_age_ = max_trajectory_age;
  }

  void start() override {
    profile_.reset();
    why_ = {};
    logged_.clear();
  }
  std::string_view violation() const override { return why_; }
  GuardProfile::State state() const { return profile_.state(); }

  bool guard(const GuardInputs& in, msgs::Curvepoints& out) final {
    Violation v;
    if (max_age_.count() > 0 && in.now - runtime::Time(in.trajectory->stamp) > max_age_) v = {kStaleTrajectory, true};
    else v = check(in, *in.trajectory);
    why_ = v.why;
    if (ctx_ && why_ != logged_) {  // each change of reason once
      ctx_->log().log(v.input_fault ? spdlog::level::warn : spdlog::level::info, "{}{}", v ? "triggered: " : "released",
                      why_);
      logged_.assign(why_);
    }
    return profile_.apply(static_cast<bool>(v), in, out, v.emergency);
  }

  // `t` as the vehicle can drive it at best: from its position on, no point slower than an
  // emergency stop from the vehicle's speed and acceleration reaches it (a plan that brakes
  // harder than the vehicle can is driven faster than planned). Into `out`.
  void executable_speeds(const GuardInputs& in, const msgs::Curvepoints& t, TrajectoryPosition at, msgs::Curvepoints& out) const {
    braking_speeds(in, t, at, true, out);
    for (std::uint32_t i = 0; i < out.num_valid; ++i) out.points[i].velocity = std::max(out.points[i].velocity, t.points[i].velocity);
  }
  // `t`'s geometry with the speeds of a braking profile alone from the vehicle's state: the
  // normal one, or the emergency one. Into `out`.
  void braking_speeds(const GuardInputs& in, const msgs::Curvepoints& t, TrajectoryPosition at, bool emergency,
                      msgs::Curvepoints& out) const {
    out = t;
    const auto [v0, a0] = GuardProfile::start_state(in);
    for (std::uint32_t i = 0; i < out.num_valid; ++i) out.points[i].velocity = GuardProfile::kMaxSpeed;
    if (emergency) GuardProfile::cap(out, at, v0, std::min(a0, 0.0), -profile_.emergency_jerk(), -profile_.emergency_decel());
    else GuardProfile::cap(out, at, v0, std::min(a0, 0.0), -profile_.limits().brake_jerk, -profile_.limits().brake_decel);
  }

  // Whether a conflict `distance` metres ahead of the vehicle is nearer than the normal
  // braking profile stops (plus `margin`): then a violation should be an emergency.
  bool needs_emergency(const GuardInputs& in, double distance, double margin) const {
    const auto [v0, a0] = GuardProfile::start_state(in);
    return profile_.stopping_distance(v0, a0) + margin > distance;
  }

 private:
  GuardProfile profile_;
  runtime::Duration max_age_{std::chrono::milliseconds(250)};
  std::string_view why_;
  std::string logged_;
  runtime::Context* ctx_ = nullptr;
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
    area_ = this->template input<msgs::DrivingArea>(ctx, topics::kDrivingArea, true);
    operator_ = this->template input<msgs::OperatorCommand>(ctx, topics::kOperatorCommand, true);
    out_ = ctx.writer<msgs::Curvepoints>(topics::kGuardedTrajectory, {.pool_slots = 4});
    status_text_.reserve(runtime::StatusReporter::kMessageReserve);  // no allocation when a reason first shows
    this->configure_impl(ctx, runtime::Trigger::on_message(topics::kPlannedTrajectory, kGuardSilenceTimeout));
  }
  void step() override {
    GuardInputs in{this->ctx_->now(),   in_->latest(),      pose_->latest(), vehicle_->latest(),
                   objects_->latest(),  costmap_->latest(), area_->latest(), costmap_->topic().has_writer()};
    while (auto c = operator_->take()) {
      using K = msgs::OperatorCommand::Kind;
      if (c->command == K::kRecordStart || c->command == K::kRecordStop) continue;  // the recorder's
      const bool changed = hold_.apply(*c);
      this->ctx_->log().warn("operator {}{}{}{}", msgs::to_string(c->command),
                             c->source.empty() ? "" : " from " + c->source, c->reason.empty() ? "" : ": " + c->reason,
                             changed ? "" : " (ignored: the stop stays latched until a resume)");
    }
    if (!this->require(in.trajectory, topics::kPlannedTrajectory)) return;
    // A step without a new trajectory (the trigger's timeout): only a guard on the common
    // structure knows to brake along a stale plan; any other guard publishes nothing, so
    // the plan's staleness reaches the controller (its stale-trajectory brake).
    const bool fresh_input = in.trajectory->generation != last_input_generation_ || !seen_input_;
    seen_input_ = true;
    last_input_generation_ = in.trajectory->generation;
    if constexpr (!std::is_base_of_v<ConstraintGuard, Impl>)
      if (!fresh_input && !hold_.held) return;
    auto out = out_.loan();
    if (!out) return;
    *out = *in.trajectory;
    const bool triggered = this->impl_.guard(in, *out);
    if (hold_.held) {  // a constant deceleration from where the vehicle is on the trajectory
      const TrajectoryPosition at = vehicle_position(in, *out);
      const double v0 = GuardProfile::start_state(in).first;
      GuardProfile::cap(*out, at, v0, -hold_.decel(), -1.0, -hold_.decel());
    }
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
  runtime::Reader<msgs::DrivingArea>* area_ = nullptr;
  runtime::Reader<msgs::OperatorCommand>* operator_ = nullptr;
  OperatorHold hold_;
  bool seen_input_ = false;
  std::uint64_t last_input_generation_ = 0;
  std::string status_text_;
  runtime::Writer<msgs::Curvepoints> out_;
  std::uint64_t generation_ = 0;
};

}  // namespace onestack::stages
