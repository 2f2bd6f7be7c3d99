#pragma once
// What every stage adapter shares. A partner implements one stage interface (one
// method); the adapter is the runtime component that reads the stage's fixed topics,
// calls the method on the trigger, checks the result and publishes it.
//
//   class MyPlanner : public onestack::stages::PlannerStage { ... };
//   ONESTACK_PLUGIN("my_plugins", ONESTACK_STAGE(MyPlanner, "my_planner", "what it does"))
#include <string>

#include "onestack/runtime/component.hpp"
#include "onestack/runtime/plugin.hpp"
#include "onestack/topics.hpp"

namespace onestack::stages {

// Base of every stage interface: optional configuration hook with the component's
// context (parameters, logger, status, clock). Ports belong to the adapter.
class Stage {
 public:
  virtual ~Stage() = default;
  virtual void configure(runtime::Context& ctx) {}
  virtual void start() {}
  virtual void stop() {}
};

// The runtime component behind a stage implementation `Impl`.
template <class Impl>
using stage_component_t = typename Impl::template ComponentFor<Impl>;

// Shared adapter plumbing: owns the implementation and forwards the lifecycle.
template <class Impl>
class StageAdapterBase : public runtime::Component {
 public:
  static runtime::ParamSchema schema() { return runtime::schema_of<Impl>(); }
  void start() override { impl_.start(); }
  void stop() override { impl_.stop(); }

 protected:
  // Reads a fixed topic with the reader kind the topic table gives it. Inputs the
  // stage can do without are optional: no wiring warning when nothing writes them.
  template <runtime::Message T>
  runtime::Reader<T>* input(runtime::Context& ctx, const char* topic, bool optional = false) {
    auto opts = topics::reader_options(ctx.topic_for(topic));
    return ctx.reader<T>(topic, optional ? opts.as_optional() : opts);
  }
  void configure_impl(runtime::Context& ctx, runtime::Trigger default_trigger) {
    ctx_ = &ctx;
    ctx.set_default_trigger(std::move(default_trigger));
    impl_.configure(ctx);
  }
  // OK after a step, unless the implementation reports its own status every step
  // (`static constexpr bool kReportsOwnStatus`): then its report stands.
  void report_ok() {
    if constexpr (!requires { Impl::kReportsOwnStatus; }) ctx_->status().ok();
  }
  // Reports WARN naming the missing input; returns false if `p` is null.
  template <class P>
  bool require(const P& p, const char* what) {
    if (p) return true;
    ctx_->status().warn(std::string("waiting for ") + ctx_->topic_for(what));
    return false;
  }

  Impl impl_;
  runtime::Context* ctx_ = nullptr;
};

}  // namespace onestack::stages

// Registers a stage implementation as a component in ONESTACK_PLUGIN(...).
#define ONESTACK_STAGE(Impl, name, description) \
  ONESTACK_COMPONENT(::onestack::stages::stage_component_t<Impl>, name, Impl::kStageName, description)
