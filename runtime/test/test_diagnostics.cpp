#include <catch2/catch.hpp>

#include "test_components.hpp"

using namespace onestack::runtime;
using test::build;

namespace {
// Publishes for the first `n` steps only.
class Quiet : public Component {
 public:
  void configure(Context& ctx) override {
    ctx_ = &ctx;
    out_ = ctx.writer<test::Tick>("quiet");
    ctx.set_default_trigger(Trigger::periodic(10));
  }
  void step() override {
    if (n_++ < 5) out_.publish(test::Tick{ctx_->now(), n_});
    ctx_->status().ok("alive");
  }
  Context* ctx_ = nullptr;
  Writer<test::Tick> out_;
  int n_ = 0;
};
const ComponentFactory kQuiet{"t_quiet", "perception", "", []() { return ParamSchema{}; }, []() -> Component* { return new Quiet(); }};
}  // namespace

TEST_CASE("a silent producer turns STALE and the summary is published") {
  PluginRegistry reg;
  test::add_test_components(reg);
  reg.add_builtin(&kQuiet, "test");
  auto cfg = PipelineConfig::parse(R"(
diagnostics: {rate_hz: 2}
topics:
  quiet: {rate_hz: 10, timeout_ms: 300}
  out: {rate_hz: 50}
components:
  - {name: q, component: t_quiet}
  - {name: src, component: t_source, params: {rate_hz: 10}}
)", "d.yaml");
  Pipeline p(cfg, reg);
  // Subscribe to the summary like any other component would.
  auto* summaries = static_cast<Topic<DiagnosticSummary>*>(p.topic(kDiagnosticsTopic));
  REQUIRE(summaries);
  auto* reader = summaries->add_reader("test", ReaderOptions::queue(100));
  make_scheduler(p.config().scheduler)->run(p, from_seconds(3.0));
  std::vector<std::shared_ptr<const DiagnosticSummary>> all;
  while (auto s = reader->take()) all.push_back(s);
  REQUIRE(all.size() == 7);  // 0, 0.5, ..., 3.0 s
  auto level_of = [](const DiagnosticSummary& s, const std::string& name) {
    for (auto& c : s.components)
      if (c.name == name) return c.level;
    return Level::kError;
  };
  // At 0.5 s the producer is alive; from 1.0 s on (last message 0.4 s, timeout 0.3 s) it is STALE.
  CHECK(level_of(*all[1], "q") == Level::kOk);
  CHECK(level_of(*all[2], "q") == Level::kStale);
  CHECK(level_of(*all.back(), "q") == Level::kStale);
  CHECK(level_of(*all.back(), "src") == Level::kOk);
  const auto& last = *all.back();
  for (auto& t : last.topics) {
    if (t.topic == "quiet") {
      CHECK(t.level == Level::kStale);
      CHECK(t.published == 5);
    }
    if (t.topic == "out") {
      // 10 Hz measured against an expectation of 50 Hz: WARN with the measured rate.
      CHECK(t.rate_hz == Approx(10.0).margin(0.5));
      CHECK(t.level == Level::kWarn);
    }
  }
  CHECK(last.overall == Level::kStale);
  // Each component's declared stage is among its values (an operator view groups by it).
  auto value_of = [](const DiagnosticSummary& s, const std::string& name, const std::string& key) {
    for (auto& c : s.components)
      if (c.name == name)
        for (auto& kv : c.values)
          if (kv.key == key) return kv.value;
    return std::string("(none)");
  };
  CHECK(value_of(last, "q", "stage") == "perception");
  CHECK(value_of(last, "src", "stage") == "generic");
}

TEST_CASE("status reports are copied into kept storage: fewer values, shorter text, no leftovers") {
  StatusReporter r;
  r.warn("a rather long message about something that went wrong", {{"k1", "v1"}, {"k2", "v2"}, {"k3", "v3"}});
  auto s = r.snapshot();
  CHECK(s.level == Level::kWarn);
  REQUIRE(s.values.size() == 3);
  r.ok("fine");
  DiagnosticStatus into = s;  // refilled in place from a fuller status
  r.snapshot_into(into);
  CHECK(into.level == Level::kOk);
  CHECK(into.message == "fine");
  CHECK(into.values.empty());
  const std::string value = std::to_string(12.5);
  r.report(Level::kError, "x", {{"only", value}});
  r.snapshot_into(into);
  REQUIRE(into.values.size() == 1);
  CHECK(into.values[0].key == "only");
  CHECK(into.values[0].value == value);
  std::vector<KeyValue> kv{{"a", "1"}, {"b", "2"}};
  r.report(Level::kOk, "vector", kv);
  CHECK(r.snapshot().values.size() == 2);
}
