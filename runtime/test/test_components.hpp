#pragma once
#include <pthread.h>
#include <sched.h>

// In-process components for the runtime's unit tests (no shared library needed).
#include <atomic>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "onestack/runtime/pipeline.hpp"
#include "onestack/runtime/plugin.hpp"
#include "onestack/runtime/scheduler.hpp"

namespace onestack::runtime::test {

struct Tick {
  static constexpr std::string_view kTypeName = "test.Tick";
  Time stamp{0};
  std::int64_t n = 0;
};

struct Big {
  static constexpr std::string_view kTypeName = "test.Big";
  Time stamp{0};
  std::vector<std::uint8_t> data;
};

// Publishes Tick on "out", n counting up.
class Source : public Component {
 public:
  static ParamSchema schema() {
    ParamSchema s;
    s.add_double("rate_hz", 10, "Hz", "publish rate", 0.001, 10000);
    s.add_int("max_messages", 0, "", "publish only this many (0: no limit)", 0, 1000000000);
    return s;
  }
  void configure(Context& ctx) override {
    ctx_ = &ctx;
    out_ = ctx.writer<Tick>("out");
    max_ = ctx.params().get_int("max_messages");
    ctx.set_default_trigger(Trigger::periodic(ctx.params().get_double("rate_hz")));
  }
  void step() override {
    if (max_ > 0 && n_ >= max_) return;
    out_.publish(Tick{ctx_->now(), n_++});
  }
  std::int64_t max_ = 0;
  Context* ctx_ = nullptr;
  Writer<Tick> out_;
  std::int64_t n_ = 0;
};

// Records every Tick it receives (on-message) and detects re-entrance.
class Sink : public Component {
 public:
  static inline std::atomic<int> reentered{0};
  static inline std::atomic<std::int64_t> received{0};
  static ParamSchema schema() {
    ParamSchema s;
    s.add_int("depth", 64, "", "queue depth", 1, 100000);
    s.add_int("work_us", 0, "us", "busy time per step", 0, 100000);
    return s;
  }
  void configure(Context& ctx) override {
    ctx_ = &ctx;
    in_ = ctx.reader<Tick>("in", ReaderOptions::queue(static_cast<std::size_t>(ctx.params().get_int("depth"))));
    work_ = std::chrono::microseconds(ctx.params().get_int("work_us"));
    ctx.set_default_trigger(Trigger::on_message("in"));
  }
  void step() override {
    if (inside_.exchange(true)) reentered.fetch_add(1);
    if (work_.count() > 0) {
      const auto until = std::chrono::steady_clock::now() + work_;
      while (std::chrono::steady_clock::now() < until) {
      }
    }
    while (auto t = in_->take()) {
      received.fetch_add(1);
      last_ = t->n;
    }
    inside_.store(false);
  }
  Context* ctx_ = nullptr;
  Reader<Tick>* in_ = nullptr;
  std::chrono::microseconds work_{0};
  std::atomic<bool> inside_{false};
  std::int64_t last_ = -1;
};

// Throws on every step after `ok_steps` steps; counts starts.
class Faulty : public Component {
 public:
  static inline std::atomic<int> starts{0};
  static ParamSchema schema() {
    ParamSchema s;
    s.add_int("ok_steps", 0, "", "steps before failing", 0);
    s.add_bool("recover_after_restart", false, "stop throwing after the first restart");
    s.add_int("fail_every", 0, "", "instead: throw on every n-th step only (0: off)", 0);
    return s;
  }
  void configure(Context& ctx) override {
    ok_ = ctx.params().get_int("ok_steps");
    recover_ = ctx.params().get_bool("recover_after_restart");
    every_ = ctx.params().get_int("fail_every");
    ctx.set_default_trigger(Trigger::periodic(10));
  }
  void start() override { ++starts; }
  void step() override {
    ++steps;
    if (every_ > 0) {
      if (++n_ % every_ == 0) throw std::runtime_error("boom");
      return;
    }
    if (n_++ >= ok_ && !(recover_ && starts > 1)) throw std::runtime_error("boom");
  }
  static inline std::atomic<int> steps{0};
  std::int64_t ok_ = 0, n_ = 0, every_ = 0;
  bool recover_ = false;
};

// Blocks inside step() for `hang_ms` of wall time on its `hang_at`-th step (from 1);
// publishes Tick on "out" otherwise.
class Hang : public Component {
 public:
  static inline std::atomic<int> returned{0};
  static ParamSchema schema() {
    ParamSchema s;
    s.add_int("hang_at", 3, "", "the step that blocks", 1);
    s.add_int("hang_ms", 1500, "ms", "how long it blocks", 0, 600000);
    s.add_int("busy_ms", 0, "ms", "wall time every other step takes", 0, 10000);
    return s;
  }
  void configure(Context& ctx) override {
    ctx_ = &ctx;
    at_ = ctx.params().get_int("hang_at");
    hang_ = std::chrono::milliseconds(ctx.params().get_int("hang_ms"));
    busy_ = std::chrono::milliseconds(ctx.params().get_int("busy_ms"));
    out_ = ctx.writer<Tick>("out");
    ctx.set_default_trigger(Trigger::periodic(10));
  }
  void step() override {
    const bool hang = ++n_ == at_;
    const auto until = std::chrono::steady_clock::now() + (hang ? hang_ : busy_);
    while (std::chrono::steady_clock::now() < until) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    if (hang) returned.fetch_add(1);
    out_.publish(Tick{ctx_->now(), n_});
  }
  Context* ctx_ = nullptr;
  Writer<Tick> out_;
  std::int64_t at_ = 3, n_ = 0;
  std::chrono::milliseconds hang_{0}, busy_{0};
};

// Records on which CPUs and under which scheduling policy its steps run.
class Probe : public Component {
 public:
  static inline std::atomic<std::uint64_t> cpus_seen{0};  // bit i: ran on CPU i
  static inline std::atomic<int> policy{-1}, priority{-1};
  static ParamSchema schema() { return ParamSchema{}; }
  void configure(Context& ctx) override { ctx.set_default_trigger(Trigger::periodic(200)); }
  void step() override {
    const int cpu = sched_getcpu();
    if (cpu >= 0 && cpu < 64) cpus_seen.fetch_or(std::uint64_t{1} << cpu);
    sched_param sp{};
    int pol = 0;
    if (pthread_getschedparam(pthread_self(), &pol, &sp) == 0) {
      policy = pol;
      priority = sp.sched_priority;
    }
  }
};

inline const ComponentFactory kSource{"t_source", "generic", "", &schema_of<Source>, []() -> Component* { return new Source(); }};
inline const ComponentFactory kSink{"t_sink", "generic", "", &schema_of<Sink>, []() -> Component* { return new Sink(); }};
inline const ComponentFactory kFaulty{"t_faulty", "generic", "", &schema_of<Faulty>, []() -> Component* { return new Faulty(); }};
inline const ComponentFactory kProbe{"t_probe", "generic", "", &schema_of<Probe>, []() -> Component* { return new Probe(); }};
inline const ComponentFactory kHang{"t_hang", "generic", "", &schema_of<Hang>, []() -> Component* { return new Hang(); }};

inline void add_test_components(PluginRegistry& reg) {
  reg.add_builtin(&kSource, "test");
  reg.add_builtin(&kSink, "test");
  reg.add_builtin(&kFaulty, "test");
  reg.add_builtin(&kHang, "test");
  reg.add_builtin(&kProbe, "test");
}

}  // namespace onestack::runtime::test

namespace onestack::runtime::test {

// Builds a pipeline from YAML text with the in-process test components.
struct Built {
  PluginRegistry registry;
  std::unique_ptr<Pipeline> pipeline;
};

inline std::unique_ptr<Built> build(const std::string& yaml) {
  auto b = std::make_unique<Built>();
  add_test_components(b->registry);
  b->pipeline = std::make_unique<Pipeline>(PipelineConfig::parse(yaml, "test.yaml"), b->registry);
  return b;
}

inline std::string build_error(const std::string& yaml) {
  try {
    build(yaml);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

}  // namespace onestack::runtime::test
