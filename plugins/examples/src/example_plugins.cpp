// Example components exercising the runtime: periodic and on-message triggers, queue
// readers, loans, faults, silence. Used by the tests and the example pipeline.
#include <filesystem>
#include <chrono>
#include <cmath>
#include <random>
#include <stdexcept>
#include <thread>

#include "example_msgs.hpp"
#include "onestack/runtime/plugin.hpp"

namespace onestack::examples {
namespace rt = onestack::runtime;

// Publishes an increasing counter with seeded noise.
class CounterSource final : public rt::Component {
 public:
  static rt::ParamSchema schema() {
    rt::ParamSchema s;
    s.add_int("start", 0, "", "first value")
        .add_int("increment", 1, "", "added every step", -1000, 1000)
        .add_int("seed", 42, "", "noise generator seed", 0)
        .add_double("noise_std", 0.0, "", "standard deviation of the noise", 0.0, 1e6);
    return s;
  }
  void configure(rt::Context& ctx) override {
    ctx_ = &ctx;
    out_ = ctx.writer<Counter>("out");
    value_ = ctx.params().get_int("start");
    increment_ = ctx.params().get_int("increment");
    rng_.seed(static_cast<std::uint64_t>(ctx.params().get_int("seed")));
    noise_std_ = ctx.params().get_double("noise_std");
    ctx.set_default_trigger(rt::Trigger::periodic(10));
  }
  void step() override {
    Counter c;
    c.stamp = ctx_->now();
    c.value = value_;
    c.seq = seq_++;
    // Box-Muller on the raw engine output: the same on every standard library.
    const double u1 = (static_cast<double>(rng_() >> 11) + 0.5) * 0x1.0p-53;
    const double u2 = (static_cast<double>(rng_() >> 11) + 0.5) * 0x1.0p-53;
    c.noise = noise_std_ * std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
    value_ += increment_;
    out_.publish(c);
  }

 private:
  rt::Context* ctx_ = nullptr;
  rt::Writer<Counter> out_;
  std::int64_t value_ = 0, increment_ = 1;
  std::uint64_t seq_ = 0;
  std::mt19937_64 rng_;
  double noise_std_ = 0;
};

// On each message: sums what is queued, publishes the running total.
class Accumulator final : public rt::Component {
 public:
  static rt::ParamSchema schema() {
    rt::ParamSchema s;
    s.add_int("depth", 8, "messages", "input queue depth", 1, 4096);
    return s;
  }
  void configure(rt::Context& ctx) override {
    ctx_ = &ctx;
    in_ = ctx.reader<Counter>("in", rt::ReaderOptions::queue(static_cast<std::size_t>(ctx.params().get_int("depth"))));
    out_ = ctx.writer<Counter>("out");
    ctx.set_default_trigger(rt::Trigger::on_message("in"));
  }
  void step() override {
    while (auto m = in_->take()) {
      total_ += m->value;
      noise_ += m->noise;
      ++seq_;
    }
    out_.publish(Counter{ctx_->now(), total_, noise_, seq_});
  }

 private:
  rt::Context* ctx_ = nullptr;
  rt::Reader<Counter>* in_ = nullptr;
  rt::Writer<Counter> out_;
  std::int64_t total_ = 0;
  double noise_ = 0;
  std::uint64_t seq_ = 0;
};

// Reads a topic of another type: wiring it to a Counter topic must fail.
class LabelSink final : public rt::Component {
 public:
  void configure(rt::Context& ctx) override {
    in_ = ctx.reader<Label>("in");
    ctx.set_default_trigger(rt::Trigger::periodic(1));
  }
  void step() override { (void)in_->latest(); }

 private:
  rt::Reader<Label>* in_ = nullptr;
};

// Throws from step(): every `throw_every`-th step, or always after `fail_after` steps.
class Thrower final : public rt::Component {
 public:
  static rt::ParamSchema schema() {
    rt::ParamSchema s;
    s.add_int("throw_every", 0, "steps", "throw on every n-th step (0 = never)", 0)
        .add_int("fail_after", -1, "steps", "throw on every step after this many (-1 = never)", -1)
        .add_bool("throw_non_std", false, "throw an int instead of a std::exception")
        .add_string("fail_when_file", "", "throw on every step once this file exists (a fault another process triggers)");
    return s;
  }
  void configure(rt::Context& ctx) override {
    ctx_ = &ctx;
    if (const std::string f = ctx.params().get_string("fail_when_file"); !f.empty()) fail_file_ = ctx.resolve_path(f);
    every_ = ctx.params().get_int("throw_every");
    fail_after_ = ctx.params().get_int("fail_after");
    non_std_ = ctx.params().get_bool("throw_non_std");
    out_ = ctx.writer<Counter>("out");
    ctx.set_default_trigger(rt::Trigger::periodic(10));
  }
  void start() override { ++starts_; }
  void step() override {
    ++n_;
    std::error_code ec;
    const bool file_says = !fail_file_.empty() && std::filesystem::exists(fail_file_, ec);
    if ((every_ > 0 && n_ % every_ == 0) || (fail_after_ >= 0 && n_ > fail_after_) || file_says) {
      if (non_std_) throw 42;
      if (file_says) throw std::runtime_error("deliberate failure: " + std::filesystem::path(fail_file_).filename().string() + " exists");
      throw std::runtime_error("deliberate failure at step " + std::to_string(n_));
    }
    out_.publish(Counter{ctx_->now(), n_, static_cast<double>(starts_), 0});
  }

 private:
  rt::Context* ctx_ = nullptr;
  rt::Writer<Counter> out_;
  std::int64_t every_ = 0, fail_after_ = -1, n_ = 0, starts_ = 0;
  bool non_std_ = false;
  std::string fail_file_;
};

// Blocks inside step() on purpose (for the step watchdog): its `hang_at`-th step sleeps
// `hang_ms` (0 = for ever); every other step publishes the step count.
class Hang final : public rt::Component {
 public:
  static rt::ParamSchema schema() {
    rt::ParamSchema s;
    s.add_int("hang_at", 3, "steps", "the step that blocks (from 1)", 1)
        .add_int("hang_ms", 0, "ms", "how long it blocks (0 = for ever)", 0, 3600000);
    return s;
  }
  void configure(rt::Context& ctx) override {
    ctx_ = &ctx;
    at_ = ctx.params().get_int("hang_at");
    hang_ms_ = ctx.params().get_int("hang_ms");
    out_ = ctx.writer<Counter>("out");
    ctx.set_default_trigger(rt::Trigger::periodic(10));
  }
  void step() override {
    if (++n_ == at_) {
      const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(hang_ms_);
      while (hang_ms_ == 0 || std::chrono::steady_clock::now() < until)
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    out_.publish(Counter{ctx_->now(), n_, 0, 0});
  }

 private:
  rt::Context* ctx_ = nullptr;
  rt::Writer<Counter> out_;
  std::int64_t at_ = 3, hang_ms_ = 0, n_ = 0;
};

// Publishes for `active_steps` steps, then falls silent.
class Silent final : public rt::Component {
 public:
  static rt::ParamSchema schema() {
    rt::ParamSchema s;
    s.add_int("active_steps", 5, "steps", "steps that publish before silence", 0);
    return s;
  }
  void configure(rt::Context& ctx) override {
    ctx_ = &ctx;
    active_ = ctx.params().get_int("active_steps");
    out_ = ctx.writer<Counter>("out");
    ctx.set_default_trigger(rt::Trigger::periodic(10));
  }
  void step() override {
    if (n_++ < active_) out_.publish(Counter{ctx_->now(), n_, 0, 0});
  }

 private:
  rt::Context* ctx_ = nullptr;
  rt::Writer<Counter> out_;
  std::int64_t active_ = 0, n_ = 0;
};

// Publishes large blobs from the loan pool.
class BlobSource final : public rt::Component {
 public:
  static rt::ParamSchema schema() {
    rt::ParamSchema s;
    s.add_int("size", 65536, "bytes", "payload size", 1, 1 << 28);
    return s;
  }
  void configure(rt::Context& ctx) override {
    ctx_ = &ctx;
    size_ = static_cast<std::size_t>(ctx.params().get_int("size"));
    out_ = ctx.writer<Blob>("out", {.pool_slots = 4, .pool_max = 16});
    ctx.set_default_trigger(rt::Trigger::periodic(100));
  }
  void step() override {
    auto loan = out_.loan();
    if (!loan) {
      ctx_->status().warn("loan pool exhausted");
      return;
    }
    loan->data.resize(size_);
    loan->stamp = ctx_->now();
    loan->seq = seq_;
    loan->data[0] = static_cast<std::uint8_t>(seq_);
    loan->data[size_ - 1] = static_cast<std::uint8_t>(seq_ * 7);
    ++seq_;
    out_.publish(std::move(loan));
  }

 private:
  rt::Context* ctx_ = nullptr;
  rt::Writer<Blob> out_;
  std::size_t size_ = 0;
  std::uint64_t seq_ = 0;
};

// Checks every blob it receives; reports ERROR on a corrupted payload.
class BlobSink final : public rt::Component {
 public:
  void configure(rt::Context& ctx) override {
    ctx_ = &ctx;
    in_ = ctx.reader<Blob>("in", rt::ReaderOptions::queue(4));
    ctx.set_default_trigger(rt::Trigger::on_message("in"));
  }
  void step() override {
    while (auto b = in_->take()) {
      const auto s = static_cast<std::uint8_t>(b->seq);
      if (b->data.empty() || b->data[0] != s || b->data.back() != static_cast<std::uint8_t>(b->seq * 7))
        ctx_->status().error("corrupted blob " + std::to_string(b->seq));
      ++received_;
    }
  }

 private:
  rt::Context* ctx_ = nullptr;
  rt::Reader<Blob>* in_ = nullptr;
  std::uint64_t received_ = 0;
};

}  // namespace onestack::examples

using namespace onestack::examples;
ONESTACK_PLUGIN("example_plugins",
                ONESTACK_COMPONENT(CounterSource, "example_counter", "generic", "publishes an increasing counter with seeded noise"),
                ONESTACK_COMPONENT(Accumulator, "example_accumulator", "generic", "sums queued counters on each message"),
                ONESTACK_COMPONENT(LabelSink, "example_label_sink", "generic", "reads a Label topic"),
                ONESTACK_COMPONENT(Thrower, "example_thrower", "generic", "throws from step() on purpose"),
                ONESTACK_COMPONENT(Hang, "example_hang", "generic", "blocks inside step() on purpose"),
                ONESTACK_COMPONENT(Silent, "example_silent", "generic", "publishes a few messages, then falls silent"),
                ONESTACK_COMPONENT(BlobSource, "example_blob_source", "generic", "publishes large loaned blobs"),
                ONESTACK_COMPONENT(BlobSink, "example_blob_sink", "generic", "verifies received blobs"))
