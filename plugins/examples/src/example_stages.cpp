// Minimal stage implementations exercising the stage adapters and the topic table:
// a pose source, a straight-line planner, a speed-cap guard and a pass-through controller.
#include <cmath>

#include "onestack/msgs/pose.hpp"
#include "onestack/stages/controller_stage.hpp"
#include "onestack/stages/guard_stage.hpp"
#include "onestack/stages/planner_stage.hpp"

namespace onestack::examples {
namespace rt = onestack::runtime;

// Generic component standing in for localization: a vehicle moving along +x.
class PoseSource final : public rt::Component {
 public:
  static rt::ParamSchema schema() {
    rt::ParamSchema s;
    s.add_double("speed", 5.0, "m/s", "speed along +x", 0, 100);
    return s;
  }
  void configure(rt::Context& ctx) override {
    ctx_ = &ctx;
    speed_ = ctx.params().get_double("speed");
    out_ = ctx.writer<msgs::Pose>(topics::kPose);
    ctx.set_default_trigger(rt::Trigger::periodic(50));
  }
  void step() override {
    msgs::Pose p;
    p.stamp = ctx_->now();
    p.pose.position.x = speed_ * rt::to_seconds(ctx_->now());
    p.linear_velocity.x = speed_;
    p.valid = true;
    p.reference = {49.0, 8.4, 0};
    out_.publish(p);
  }

 private:
  rt::Context* ctx_ = nullptr;
  rt::Writer<msgs::Pose> out_;
  double speed_ = 0;
};

class LinePlanner final : public stages::PlannerStage {
 public:
  static rt::ParamSchema schema() {
    rt::ParamSchema s;
    s.add_int("points", 40, "", "trajectory points", 2, 512)
        .add_double("spacing", 0.5, "m", "point spacing", 0.05, 10)
        .add_double("speed", 8.0, "m/s", "planned speed", 0, 60)
        .add_bool("break_contract", false, "emit unequal spacing (tests the adapter's contract check)")
        .add_double("plan_until_s", 0, "s", "stop planning after this pipeline time (0 = never; tests stale trajectories)",
                    0, 1e6);
    return s;
  }
  void configure(rt::Context& ctx) override {
    n_ = static_cast<std::uint32_t>(ctx.params().get_int("points"));
    spacing_ = ctx.params().get_double("spacing");
    speed_ = ctx.params().get_double("speed");
    broken_ = ctx.params().get_bool("break_contract");
    until_ = ctx.params().get_double("plan_until_s");
  }
  bool plan(const stages::PlannerInputs& in, msgs::Curvepoints& out) override {
    if (until_ > 0 && rt::to_seconds(in.now) > until_) return false;
    out.spacing = spacing_;
    const double x0 = in.pose->pose.position.x;
    for (std::uint32_t i = 0; i < n_; ++i) {
      const double gap = broken_ && i == n_ / 2 ? 2.0 : 1.0;
      const double x = (out.num_valid ? out.points[out.num_valid - 1].x + spacing_ * gap : x0 - spacing_);
      out.push_back({x, 0.0, 0.0, 0.0, speed_, 0.0});
    }
    out.car_index = 1;  // one point of history behind the vehicle
    return true;
  }

 private:
  std::uint32_t n_ = 0;
  double spacing_ = 0.5, speed_ = 0, until_ = 0;
  bool broken_ = false;
};

class SpeedCapGuard final : public stages::GuardStage {
 public:
  static rt::ParamSchema schema() {
    rt::ParamSchema s;
    s.add_double("max_speed", 6.0, "m/s", "speeds above this are capped", 0, 100);
    return s;
  }
  void configure(rt::Context& ctx) override { cap_ = ctx.params().get_double("max_speed"); }
  bool guard(const stages::GuardInputs&, msgs::Curvepoints& out) override {
    bool triggered = false;
    for (std::uint32_t i = 0; i < out.num_valid; ++i)
      if (out.points[i].velocity > cap_) {
        out.points[i].velocity = cap_;
        triggered = true;
      }
    return triggered;
  }

 private:
  double cap_ = 0;
};

class EchoController final : public stages::ControllerStage {
 public:
  std::optional<msgs::ControlCommand> control(const stages::ControllerInputs& in) override {
    msgs::ControlCommand c;
    const auto& t = *in.trajectory;
    const auto& p = t.points[std::min(t.car_index, t.num_valid ? t.num_valid - 1 : 0)];
    c.curvature = p.curvature;
    c.velocity = p.velocity;
    return c;
  }
};

}  // namespace onestack::examples

using namespace onestack::examples;
ONESTACK_PLUGIN("example_stages",
                ONESTACK_COMPONENT(PoseSource, "example_pose_source", "generic", "pose moving along +x"),
                ONESTACK_STAGE(LinePlanner, "example_line_planner", "straight-line planner"),
                ONESTACK_STAGE(SpeedCapGuard, "example_speed_cap_guard", "caps planned speed"),
                ONESTACK_STAGE(EchoController, "example_echo_controller", "commands the trajectory's values"))
