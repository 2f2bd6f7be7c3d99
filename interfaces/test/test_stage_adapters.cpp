// The stage adapters around real stage plugins: fixed topics, generation numbers,
// the Curvepoints contract, guard chaining by remap.
#include <catch2/catch.hpp>

#include "onestack/msgs/curvepoints.hpp"
#include "onestack/stages/controller_stage.hpp"
#include "onestack/stages/guard_stage.hpp"
#include "onestack/msgs/operator.hpp"
#include "onestack/msgs/planning.hpp"
#include "onestack/runtime/plugin.hpp"
#include "onestack/runtime/scheduler.hpp"
#include "onestack/topics.hpp"

using namespace onestack;
using namespace onestack::runtime;

namespace {
struct Run {
  PluginRegistry reg;
  std::unique_ptr<Pipeline> p;
  std::vector<std::shared_ptr<const msgs::Curvepoints>> planned, guarded;
  std::vector<std::shared_ptr<const msgs::ControlCommand>> commands;
};

// Runs `yaml` (deterministic) with the project's plugins and, if given, one more component.
std::unique_ptr<Run> run(const std::string& yaml, double seconds, const ComponentFactory* extra = nullptr) {
  auto r = std::make_unique<Run>();
  r->reg.scan({ONESTACK_PLUGIN_DIR});
  if (extra) r->reg.add_builtin(extra, "test");
  r->p = std::make_unique<Pipeline>(PipelineConfig::parse(yaml, "stages.yaml"), r->reg);
  topics::apply_topic_table(*r->p);
  auto* planned_topic = r->p->topic(topics::kPlannedTrajectory);
  Reader<msgs::Curvepoints>* planned =
      planned_topic ? static_cast<Topic<msgs::Curvepoints>*>(planned_topic)->add_reader("test", ReaderOptions::queue(1000)) : nullptr;
  auto* guarded_topic = r->p->topic(topics::kGuardedTrajectory);
  Reader<msgs::Curvepoints>* guarded =
      guarded_topic ? static_cast<Topic<msgs::Curvepoints>*>(guarded_topic)->add_reader("test", ReaderOptions::queue(1000)) : nullptr;
  auto* cmd_topic = r->p->topic(topics::kControlCommand);
  Reader<msgs::ControlCommand>* cmds =
      cmd_topic ? static_cast<Topic<msgs::ControlCommand>*>(cmd_topic)->add_reader("test", ReaderOptions::queue(1000)) : nullptr;
  make_scheduler(r->p->config().scheduler)->run(*r->p, from_seconds(seconds));
  if (planned)
    while (auto m = planned->take()) r->planned.push_back(m);
  if (guarded)
    while (auto m = guarded->take()) r->guarded.push_back(m);
  if (cmds)
    while (auto m = cmds->take()) r->commands.push_back(m);
  return r;
}
}  // namespace

TEST_CASE("planner adapter stamps a strictly increasing generation and the reference point") {
  auto r = run(R"(
components:
  - {name: loc, component: example_pose_source}
  - {name: planner, component: example_line_planner, params: {points: 20, spacing: 1.0}}
  - {name: guard, component: example_speed_cap_guard, params: {max_speed: 6}}
  - {name: ctrl, component: example_echo_controller}
)", 2.0);
  REQUIRE(r->planned.size() == 21);
  for (std::size_t i = 0; i < r->planned.size(); ++i) {
    CHECK(r->planned[i]->generation == i + 1);
    CHECK(r->planned[i]->num_valid == 20);
    CHECK(r->planned[i]->car_index == 1);
    CHECK(r->planned[i]->reference.latitude == 49.0);
    CHECK(r->planned[i]->contract_violation().empty());
  }
  // The guard runs on every planned trajectory and caps the speed.
  REQUIRE(r->guarded.size() == 21);
  for (const auto& g : r->guarded)
    for (const auto& pt : *g) CHECK(pt.velocity == 6.0);
  CHECK(r->p->slot("guard")->status().snapshot().level == Level::kWarn);
  // The controller commands the guarded speed, at 50 Hz.
  REQUIRE(r->commands.size() == 101);
  CHECK(r->commands.back()->velocity == 6.0);
  CHECK_FALSE(r->commands.back()->emergency_stop);
}

TEST_CASE("a trajectory that breaks the contract is not published and raises ERROR") {
  auto r = run(R"(
components:
  - {name: loc, component: example_pose_source}
  - {name: planner, component: example_line_planner, params: {break_contract: true}}
)", 1.0);
  CHECK(r->planned.empty());
  const auto st = r->p->slot("planner")->status().snapshot();
  CHECK(st.level == Level::kError);
  CHECK(st.message.find("violates the Curvepoints contract") != std::string::npos);
}

TEST_CASE("two guards chain through a remapped topic") {
  auto r = run(R"(
components:
  - {name: loc, component: example_pose_source}
  - {name: planner, component: example_line_planner, params: {speed: 10}}
  - name: guard_a
    component: example_speed_cap_guard
    params: {max_speed: 8}
    remap: {guards/trajectory: guards/stage_a}
  - name: guard_b
    component: example_speed_cap_guard
    params: {max_speed: 4}
    remap: {planning/trajectory: guards/stage_a}
  - {name: ctrl, component: example_echo_controller}
)", 1.0);
  REQUIRE_FALSE(r->guarded.empty());
  for (const auto& g : r->guarded) CHECK(g->points[0].velocity == 4.0);
  CHECK(r->p->topic("guards/stage_a")->writer() == "guard_a");
}

TEST_CASE("the controller adapter commands a stop while it has no trajectory") {
  auto r = run(R"(
components:
  - {name: loc, component: example_pose_source}
  - {name: ctrl, component: example_echo_controller}
)", 0.2);
  REQUIRE_FALSE(r->commands.empty());
  for (const auto& c : r->commands) {
    CHECK(c->emergency_stop);
    CHECK(c->acceleration < 0);
  }
  CHECK(r->p->slot("ctrl")->status().snapshot().message == "waiting for guards/trajectory");
}

TEST_CASE("the controller adapter brakes along a trajectory that has gone stale") {
  // The planner stops at 1.0 s (as if hung): its last trajectory, guarded at 1.0 s, is
  // stale 0.4 s later (3 periods + 100 ms at 10 Hz); from then on the speed ramps down.
  auto r = run(R"(
components:
  - {name: loc, component: example_pose_source}
  - {name: planner, component: example_line_planner, params: {points: 20, spacing: 1.0, plan_until_s: 1.0}}
  - {name: guard, component: example_speed_cap_guard, params: {max_speed: 6}}
  - {name: ctrl, component: example_echo_controller}
)", 3.5);
  const double decel = stages::kStaleTrajectoryDecel;
  REQUIRE(r->commands.size() > 150);
  int braking = 0;
  for (const auto& c : r->commands) {
    const double t = to_seconds(c->stamp);
    if (t <= 1.4 + 1e-9) {
      if (t > 0.05) CHECK(c->velocity == Approx(6.0));  // fresh (after the first plan)
      continue;
    }
    CAPTURE(t);
    ++braking;
    const double cap = std::max(0.0, 6.0 - decel * (t - 1.42));
    CHECK(c->velocity <= cap + 1e-9);
    CHECK(c->acceleration <= -decel);
  }
  CHECK(braking > 100);
  CHECK(r->commands.back()->velocity == 0.0);
  CHECK(r->p->slot("ctrl")->status().snapshot().message.find("stale") != std::string::npos);
}

namespace {
// Sends pause at 1.0 s, resume at 2.0 s (deterministic scheduler, simulated clock).
class OperatorScript final : public Component {
 public:
  void configure(Context& ctx) override {
    ctx_ = &ctx;
    out_ = ctx.writer<msgs::OperatorCommand>(topics::kOperatorCommand);
    ctx.set_default_trigger(Trigger::periodic(10));
  }
  void step() override {
    if (t0_ < 0) t0_ = to_seconds(ctx_->now());
    const double t = to_seconds(ctx_->now()) - t0_;
    auto send = [&](msgs::OperatorCommand::Kind k) {
      msgs::OperatorCommand c;
      c.stamp = ctx_->now();
      c.command = k;
      c.source = "test";
      out_.publish(c);
    };
    if (!paused_ && t >= 0.95) send(msgs::OperatorCommand::Kind::kPause), paused_ = true;
    if (!resumed_ && t >= 1.95) send(msgs::OperatorCommand::Kind::kResume), resumed_ = true;
  }

 private:
  Context* ctx_ = nullptr;
  Writer<msgs::OperatorCommand> out_;
  double t0_ = -1;
  bool paused_ = false, resumed_ = false;
};
const ComponentFactory kOperatorScript{"test_operator_script", "generic", "", [] { return ParamSchema{}; },
                                       []() -> Component* { return new OperatorScript(); }};
}  // namespace

TEST_CASE("an operator's pause holds every guard's output at a standstill until resume") {
  auto r = run(R"(
components:
  - {name: loc, component: example_pose_source}
  - {name: planner, component: example_line_planner, params: {points: 20, spacing: 1.0}}
  - {name: guard, component: example_speed_cap_guard, params: {max_speed: 6}}
  - {name: operator, component: test_operator_script}
)", 3.0, &kOperatorScript);
  const auto& out = r->guarded;
  REQUIRE(out.size() >= 25);
  const double start = to_seconds(out.front()->stamp);
  int held = 0, free = 0;
  for (const auto& t : out) {
    const double at = to_seconds(t->stamp) - start;
    double vmax = 0;
    for (std::uint32_t i = t->car_index; i < t->num_valid; ++i) vmax = std::max(vmax, t->points[i].velocity);
    INFO("at " << at << " s");
    if (at > 1.05 && at < 1.9) {  // paused: no vehicle state, so the profile starts at 0 m/s
      CHECK(vmax == 0.0);
      ++held;
    } else if (at < 0.9 || at > 2.05) {
      CHECK(vmax == Approx(6.0));
      ++free;
    }
  }
  CHECK(held >= 7);
  CHECK(free >= 15);
}

TEST_CASE("an operator's stop is latched: a pause does not soften it, only a resume lifts it") {
  using K = msgs::OperatorCommand::Kind;
  stages::OperatorHold hold;
  auto cmd = [](K k, const char* who) {
    msgs::OperatorCommand c;
    c.command = k;
    c.source = who;
    return c;
  };
  CHECK(hold.apply(cmd(K::kPause, "a")));
  CHECK(hold.held);
  CHECK(hold.decel() == stages::OperatorHold::kPauseDecel);
  CHECK(hold.apply(cmd(K::kStop, "b")));  // a pause can be hardened to a stop
  CHECK(hold.decel() == stages::OperatorHold::kStopDecel);
  CHECK_FALSE(hold.apply(cmd(K::kPause, "a")));
  CHECK(hold.held);
  CHECK(hold.decel() == stages::OperatorHold::kStopDecel);
  CHECK(hold.last.source == "b");
  CHECK(hold.apply(cmd(K::kResume, "a")));
  CHECK_FALSE(hold.held);
  CHECK(hold.apply(cmd(K::kPause, "a")));  // after the resume a pause is a pause again
  CHECK(hold.decel() == stages::OperatorHold::kPauseDecel);
  // Recorder commands neither hold nor release the vehicle.
  CHECK_FALSE(hold.apply(cmd(K::kRecordStop, "a")));
  CHECK(hold.held);
  CHECK(hold.apply(cmd(K::kResume, "a")));
  CHECK_FALSE(hold.apply(cmd(K::kRecordStart, "a")));
  CHECK_FALSE(hold.held);
}
