// The bad-input corpus: each file says where its error is (`# expect: LINE:COL text`);
// building it must fail with exactly that place and reason, never crash.
#include <catch2/catch.hpp>

#include "onestack/topics.hpp"
#include "test_support.hpp"

using namespace onestack;
using namespace onestack::runtime;

TEST_CASE("every bad pipeline file fails with file:line:column") {
  const auto dir = test::source_dir() / "tests" / "bad_yaml";
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.path().extension() == ".yaml") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  REQUIRE(files.size() >= 15);
  PluginRegistry reg;
  test::load_project_plugins(reg);
  for (const auto& f : files) {
    std::ifstream in(f);
    std::string first;
    std::getline(in, first);
    const std::string tag = "# expect: ";
    INFO(f.filename().string());
    REQUIRE(first.rfind(tag, 0) == 0);
    const std::string expect = first.substr(tag.size());
    const auto space = expect.find(' ');
    const std::string where = f.string() + ":" + expect.substr(0, space) + ": ";
    const std::string reason = expect.substr(space + 1);
    std::string error;
    try {
      Pipeline p(PipelineConfig::load(f), reg);
      topics::apply_topic_table(p);
    } catch (const std::exception& e) {
      error = e.what();
    }
    INFO(error);
    CHECK(error.rfind(where, 0) == 0);
    CHECK(error.find(reason) != std::string::npos);
  }
}
