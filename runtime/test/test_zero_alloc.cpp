// Steady-state publish/receive through loans and the deterministic scheduler must not
// touch the heap. The global operator new is replaced to count every allocation.

#include <catch2/catch.hpp>

#include "../../tests/support/counting_new.hpp"

#include "test_components.hpp"

using onestack::test::g_allocations;

using namespace onestack::runtime;

namespace {

constexpr std::size_t kPayload = 4 << 20;

class BigSource : public Component {
 public:
  void configure(Context& ctx) override {
    ctx_ = &ctx;
    out_ = ctx.writer<test::Big>("big", {.pool_slots = 4, .pool_max = 8});
    ctx.set_default_trigger(Trigger::periodic(100));
  }
  void step() override {
    auto loan = out_.loan();
    if (!loan) return;
    loan->data.resize(kPayload);  // no-op once the slot's buffer has grown
    loan->data[0] = static_cast<std::uint8_t>(n_++);
    loan->stamp = ctx_->now();
    out_.publish(std::move(loan));
  }
  Context* ctx_ = nullptr;
  Writer<test::Big> out_;
  std::uint8_t n_ = 0;
};

// Samples the allocation counter at step 50 and step 550.
class BigSink : public Component {
 public:
  static inline std::uint64_t at_50 = 0, at_550 = 0, steps = 0, bytes = 0;
  void configure(Context& ctx) override {
    in_ = ctx.reader<test::Big>("big", ReaderOptions::queue(2));
    latest_ = ctx.reader<test::Big>("big", ReaderOptions::latest());
    ctx.set_default_trigger(Trigger::on_message("big"));
  }
  void step() override {
    while (auto m = in_->take()) bytes += m->data.size();
    (void)latest_->latest();
    ++steps;
    if (steps == 50) at_50 = g_allocations.load();
    if (steps == 550) at_550 = g_allocations.load();
  }
  Reader<test::Big>* in_ = nullptr;
  Reader<test::Big>* latest_ = nullptr;
};

const ComponentFactory kBigSource{"big_source", "generic", "", []() { return ParamSchema{}; }, []() -> Component* { return new BigSource(); }};
const ComponentFactory kBigSink{"big_sink", "generic", "", []() { return ParamSchema{}; }, []() -> Component* { return new BigSink(); }};

}  // namespace

TEST_CASE("steady-state loaned publish/receive does zero heap allocations") {
  PluginRegistry reg;
  reg.add_builtin(&kBigSource, "test");
  reg.add_builtin(&kBigSink, "test");
  auto cfg = PipelineConfig::parse(R"(
diagnostics: {rate_hz: 0.001}
components:
  - {name: src, component: big_source}
  - {name: a, component: big_sink}
  - {name: b, component: big_sink}
  - {name: c, component: big_sink}
)", "alloc.yaml");
  Pipeline p(cfg, reg);
  make_scheduler(p.config().scheduler)->run(p, from_seconds(8.0));
  REQUIRE(BigSink::steps >= 3 * 550);
  CHECK(BigSink::bytes >= 550ull * kPayload);
  const std::uint64_t during_steady_state = BigSink::at_550 - BigSink::at_50;
  CHECK(during_steady_state == 0);
  // The counter works: building a pipeline allocates.
  CHECK(g_allocations.load() > 100);
}

TEST_CASE("a plain topic publish of a loan allocates nothing") {
  Topic<test::Big> topic("big");
  auto* r = topic.add_reader("r", ReaderOptions::queue(4));
  auto& pool = topic.pool(2, 2);
  for (int warm = 0; warm < 3; ++warm) {
    auto l = pool.loan();
    l->data.resize(1024);
    topic.publish(std::move(l).freeze(), Time{warm});
    (void)r->take();
  }
  const auto before = g_allocations.load();
  for (int i = 0; i < 1000; ++i) {
    auto l = pool.loan();
    REQUIRE(l);
    l->data[0] = static_cast<std::uint8_t>(i);
    topic.publish(std::move(l).freeze(), Time{i});
    auto m = r->take();
    REQUIRE(m);
  }
  CHECK(g_allocations.load() - before == 0);
}
