// Plugin discovery and the ABI check, with real shared libraries.
#include <catch2/catch.hpp>

#include "example_msgs.hpp"
#include "onestack/runtime/scheduler.hpp"
#include "test_support.hpp"

using namespace onestack;
using namespace onestack::runtime;

TEST_CASE("the example plugins load and offer their components") {
  PluginRegistry reg;
  test::load_project_plugins(reg);
  const auto& f = reg.find("example_counter");
  CHECK(std::string(f.stage) == "generic");
  CHECK(std::string(reg.find("example_line_planner").stage) == "planner");
  CHECK(std::string(reg.find("example_speed_cap_guard").stage) == "guard");
  const ParamSchema schema = f.schema();
  REQUIRE(schema.find("noise_std"));
  CHECK(schema.find("noise_std")->type == ParamType::kDouble);
  for (const auto& p : reg.plugins()) CHECK(p.accepted);
}

TEST_CASE("a plugin with a mismatched compiler tag is refused, naming both sides") {
  PluginRegistry reg;
  const PluginInfo& info = reg.load(test::bad_plugin_dir() / "onestack_bad_abi.so");
  CHECK_FALSE(info.accepted);
  CHECK(info.refusal == std::string("plugin compiler gcc-3, runtime compiler ") + ONESTACK_COMPILER_TAG);
  CHECK(info.factories.empty());
  CHECK(reg.try_find("bad_component") == nullptr);
}

TEST_CASE("a plugin with another descriptor ABI version is refused") {
  PluginRegistry reg;
  const PluginInfo& info = reg.load(test::bad_plugin_dir() / "onestack_bad_version.so");
  CHECK_FALSE(info.accepted);
  CHECK(info.refusal == "plugin ABI version " + std::to_string(kPluginAbiVersion + 1) + ", runtime expects " +
                         std::to_string(kPluginAbiVersion));
}

TEST_CASE("a file that is not a plugin is refused with the loader's reason") {
  const auto dir = std::filesystem::temp_directory_path() / "onestack_not_a_plugin";
  std::filesystem::create_directories(dir);
  { std::ofstream(dir / "onestack_garbage.so") << "not an ELF file"; }
  PluginRegistry reg;
  reg.scan({dir});
  REQUIRE(reg.plugins().size() == 1);
  CHECK_FALSE(reg.plugins()[0].accepted);
  CHECK(reg.plugins()[0].refusal.rfind("cannot load:", 0) == 0);
  std::filesystem::remove_all(dir);
}

TEST_CASE("an unknown component lists what was found, what was refused, and where the loader looked") {
  PluginRegistry reg;
  reg.scan({test::plugin_dir(), test::bad_plugin_dir(), "/nonexistent/onestack"});
  try {
    reg.find("example_countr");
    FAIL("no error");
  } catch (const PluginError& e) {
    const std::string m = e.what();
    CHECK(m.find("unknown component 'example_countr'") != std::string::npos);
    CHECK(m.find("example_counter") != std::string::npos);
    CHECK(m.find("Refused ") != std::string::npos);
    CHECK(m.find("onestack_bad_abi.so: plugin compiler gcc-3") != std::string::npos);
    CHECK(m.find("/nonexistent/onestack") != std::string::npos);
  }
}

TEST_CASE("the search path honours ONESTACK_PLUGIN_PATH and the install prefix") {
  ::setenv("ONESTACK_PLUGIN_PATH", "/tmp/a:/tmp/b", 1);
  auto path = PluginRegistry::default_search_path({"/first"});
  ::unsetenv("ONESTACK_PLUGIN_PATH");
  REQUIRE(path.size() == 4);
  CHECK(path[0] == "/first");
  CHECK(path[1] == "/tmp/a");
  CHECK(path[2] == "/tmp/b");
  CHECK(path[3].string().find("lib/onestack/plugins") != std::string::npos);
}

TEST_CASE("a plugin that throws from step does not take the process down") {
  PluginRegistry reg;
  test::load_project_plugins(reg);
  auto cfg = PipelineConfig::parse(R"(
components:
  - name: thrower
    component: example_thrower
    params: {throw_every: 3}
    on_error: {policy: restart, backoff_ms: 0, max_restarts: 1000}
  - name: odd
    component: example_thrower
    remap: {out: odd}
    params: {fail_after: 2, throw_non_std: true}
    on_error: {policy: disable}
  - {name: counter, component: example_counter, remap: {out: count}}
)", "throw.yaml");
  Pipeline p(cfg, reg);
  make_scheduler(p.config().scheduler)->run(p, from_seconds(3.0));
  CHECK(p.slot("thrower")->faults() == 10);   // steps 3, 6, ..., 30 of 31
  CHECK(p.slot("thrower")->restarts() == 10);
  CHECK(p.slot("odd")->state() == ComponentState::kDisabled);
  CHECK(p.slot("odd")->last_error() == "step() threw a non-standard exception");
  CHECK(p.slot("counter")->steps() == 31);
}
