// Every shipped pipeline file is loaded, validated against the plugins and wired.
#include <catch2/catch.hpp>

#include "onestack/runtime/pipeline_config.hpp"
#include "onestack/topics.hpp"
#include "test_support.hpp"

using namespace onestack;
using namespace onestack::runtime;

TEST_CASE("every shipped pipeline file builds") {
  std::vector<std::filesystem::path> files;
  for (const char* dir : {"configs", "tests/configs"})
    for (const auto& e : std::filesystem::recursive_directory_iterator(test::source_dir() / dir))
      if (e.path().extension() == ".yaml") files.push_back(e.path());
  REQUIRE(files.size() >= 3);
  std::size_t pipelines = 0;
  for (const auto& f : files) {
    INFO(f.string());
    YAML::Node root = load_yaml_file(f);
    if (!root["components"]) continue;  // not a pipeline file (maps, scenarios, ... have their own tests)
    PluginRegistry reg;
    PipelineConfig cfg = PipelineConfig::load(f);
    std::vector<std::filesystem::path> path = cfg.plugin_path;
    path.push_back(test::plugin_dir());
    reg.scan(path);
    Pipeline p(std::move(cfg), reg);
    CHECK_NOTHROW(topics::apply_topic_table(p));
    CHECK(p.slots().size() >= 2);
    ++pipelines;
  }
  CHECK(pipelines >= 3);
}

TEST_CASE("every plugin's default config matches its schema") {
  PluginRegistry reg;
  test::load_project_plugins(reg);
  std::size_t checked = 0;
  for (const auto& e : std::filesystem::recursive_directory_iterator(test::source_dir() / "plugins")) {
    if (e.path().filename() != "default.yaml") continue;
    INFO(e.path().string());
    YAML::Node root = load_yaml_file(e.path());
    REQUIRE(root.IsMap());
    for (const auto& kv : root) {
      const std::string name = kv.first.as<std::string>();
      const ComponentFactory* f = reg.try_find(name);
      INFO(name);
      REQUIRE(f);
      CHECK_NOTHROW(Params::from_yaml(f->schema(), kv.second, e.path().string()));
      ++checked;
    }
  }
  CHECK(checked >= 1);
}
