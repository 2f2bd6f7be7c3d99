// The same pipeline twice in deterministic mode: every published message, byte for byte.
#include <catch2/catch.hpp>

#include "onestack/runtime/scheduler.hpp"
#include "onestack/topics.hpp"
#include "test_support.hpp"

using namespace onestack;
using namespace onestack::runtime;

namespace {

struct Record {
  std::string topic;
  Time stamp;
  std::uint64_t seq;
  std::vector<std::byte> bytes;
  bool has_bytes;
  bool operator==(const Record&) const = default;
};

std::vector<Record> record_run(const std::string& yaml_text, double seconds) {
  PluginRegistry reg;
  test::load_project_plugins(reg);
  Pipeline p(PipelineConfig::parse(yaml_text, "det.yaml"), reg);
  topics::apply_topic_table(p);
  std::vector<Record> out;
  p.set_publish_observer([&](const std::string& topic, Time stamp, std::uint64_t seq, const std::vector<std::byte>* b) {
    out.push_back({topic, stamp, seq, b ? *b : std::vector<std::byte>{}, b != nullptr});
  });
  make_scheduler(p.config().scheduler)->run(p, from_seconds(seconds));
  return out;
}

std::string read_file(const std::filesystem::path& f) {
  std::ifstream in(f);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

TEST_CASE("two deterministic runs publish byte-identical messages") {
  const std::string yaml = read_file(test::source_dir() / "configs" / "example_pipeline.yaml");
  const auto a = record_run(yaml, 5.0);
  const auto b = record_run(yaml, 5.0);
  REQUIRE(a.size() > 1000);
  REQUIRE(a.size() == b.size());
  std::size_t with_bytes = 0, total_bytes = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    INFO("message " << i << " on " << a[i].topic);
    REQUIRE(a[i] == b[i]);
    with_bytes += a[i].has_bytes;
    total_bytes += a[i].bytes.size();
  }
  CHECK(with_bytes > 900);
  CHECK(total_bytes > 100u * 1024 * 1024);  // the 1 MiB blobs are compared in full
}

TEST_CASE("the determinism check detects a different seed") {
  std::string yaml = read_file(test::source_dir() / "configs" / "example_pipeline.yaml");
  const auto a = record_run(yaml, 2.0);
  const auto pos = yaml.find("seed: 7");
  REQUIRE(pos != std::string::npos);
  yaml.replace(pos, 7, "seed: 8");
  const auto b = record_run(yaml, 2.0);
  REQUIRE(a.size() == b.size());
  bool differs = false;
  for (std::size_t i = 0; i < a.size(); ++i) differs = differs || !(a[i] == b[i]);
  CHECK(differs);
}
