#include <catch2/catch.hpp>

#include "test_components.hpp"

using namespace onestack::runtime;
using test::build;
using test::build_error;

TEST_CASE("a pipeline wires ports to topics, with remapping") {
  auto b = build(R"(
components:
  - {name: src, component: t_source, remap: {out: ticks}}
  - {name: dst, component: t_sink, remap: {in: ticks}}
)");
  auto& p = *b->pipeline;
  REQUIRE(p.topic("ticks"));
  CHECK(p.topic("ticks")->writer() == "src");
  CHECK(p.topic("ticks")->readers().size() == 1);
  CHECK(p.slot("dst")->trigger().kind == Trigger::Kind::kOnMessage);
  CHECK(p.slot("src")->trigger().kind == Trigger::Kind::kPeriodic);
  CHECK(p.slot("runtime/diagnostics"));
  CHECK(p.report().warnings.empty());
}

TEST_CASE("a YAML trigger overrides the component's default") {
  auto b = build(R"(
components:
  - {name: src, component: t_source, trigger: {periodic_hz: 25}}
)");
  CHECK(b->pipeline->slot("src")->trigger().rate_hz == 25.0);
}

TEST_CASE("wiring errors name both sides") {
  SECTION("two writers") {
    auto e = build_error(R"(
components:
  - {name: a, component: t_source}
  - {name: b, component: t_source}
)");
    CHECK(e == "test.yaml:4:5: component 'b' (t_source) failed to configure: topic 'out' has two writers: 'a' and 'b' "
               "(each topic has exactly one writer)");
  }
  SECTION("remap of a port the component lacks") {
    auto e = build_error("components:\n  - {name: a, component: t_source, remap: {output: x}}\n");
    CHECK(e.rfind("test.yaml:2:5: component 'a': remap names port 'output', which it does not have (ports: out)", 0) == 0);
  }
  SECTION("on_message trigger on a port that is not an input") {
    auto e = build_error("components:\n  - {name: a, component: t_source, trigger: {on_message: out}}\n");
    CHECK(e.find("trigger on_message 'out' is not one of its inputs (none)") != std::string::npos);
  }
  SECTION("a trigger timeout goes with on_message, and is > 0") {
    auto e = build_error("components:\n  - {name: a, component: t_source, trigger: {periodic_hz: 5, timeout_ms: 100}}\n");
    CHECK(e.find("timeout_ms goes with on_message") != std::string::npos);
    e = build_error("components:\n  - {name: a, component: t_sink, trigger: {on_message: in, timeout_ms: 0}}\n");
    CHECK(e.find("timeout_ms must be > 0") != std::string::npos);
  }
  SECTION("inject_fault needs both keys and a known mode") {
    auto e = build_error("components:\n  - {name: a, component: t_source, inject_fault: {after_ms: 100}}\n");
    CHECK(e.find("inject_fault: give after_ms and mode") != std::string::npos);
    e = build_error("components:\n  - {name: a, component: t_source, inject_fault: {after_ms: 100, mode: hang}}\n");
    CHECK(e.find("inject_fault.mode") != std::string::npos);
    e = build_error("clock: system\nscheduler: {mode: realtime}\ncomponents:\n  - {name: a, component: t_source, inject_fault: {after_ms: 100, mode: throw}}\n");
    INFO(e);
    CHECK(e.find("inject_fault is for simulated runs only") != std::string::npos);
  }
  SECTION("unknown component lists what was found and where the loader looked") {
    auto e = build_error("components:\n  - {name: a, component: t_sorce}\n");
    CHECK(e.rfind("test.yaml:2:26: component 'a': unknown component 't_sorce'. Found: t_faulty, t_hang, t_probe, t_sink, t_source.", 0) == 0);
    CHECK(e.find("Searched:") != std::string::npos);
  }
  SECTION("bad parameter names its place before anything is created") {
    auto e = build_error("components:\n  - name: a\n    component: t_source\n    params: {rate_hz: -1}\n");
    CHECK(e == "test.yaml:4:23: parameter 'rate_hz' = -1 Hz is out of range [0.001, 10000]");
  }
}

TEST_CASE("an input without writer is a warning, not an error") {
  auto b = build("components:\n  - {name: dst, component: t_sink}\n");
  REQUIRE(b->pipeline->report().warnings.size() == 1);
  CHECK(b->pipeline->report().warnings[0].find("topic 'in' has no writer") != std::string::npos);
}

TEST_CASE("pipeline file errors carry file:line:column") {
  auto parse_error = [](const std::string& y) {
    try {
      PipelineConfig::parse(y, "p.yaml");
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  CHECK(parse_error("components: []\nclok: system\n").rfind("p.yaml:2:1: unknown key 'clok' in the pipeline file", 0) == 0);
  CHECK(parse_error("components:\n  - {name: a}\n") == "p.yaml:2:5: component entry has no 'component' (the factory name)");
  CHECK(parse_error("clock: system\ncomponents: []\n") == "p.yaml:1:8: the deterministic scheduler needs clock: simulated");
  CHECK(parse_error("components: [\n") .rfind("p.yaml:2:1: YAML syntax error", 0) == 0);
  CHECK(parse_error("scheduler: {mode: fast}\ncomponents: []\n") == "p.yaml:1:19: scheduler.mode: 'fast' is not one of deterministic, realtime");
  CHECK(parse_error("components:\n  - {name: a, component: x}\n  - {name: a, component: y}\n").rfind("p.yaml:3:12: component name 'a' is used twice", 0) == 0);
}
