#include <catch2/catch.hpp>

#include "onestack/map/lanelet_map.hpp"
#include "onestack/runtime/scheduler.hpp"
#include "onestack/topics.hpp"

using namespace onestack;
using namespace onestack::runtime;

namespace {
PipelineConfig config(const std::string& params) {
  return PipelineConfig::parse("components:\n  - name: map\n    component: lanelet2_map_loader\n    params: " + params + "\n",
                               std::string(ONESTACK_SOURCE_DIR) + "/configs/pipeline.yaml");
}
}  // namespace

TEST_CASE("the loader publishes the map once on the latched map topic") {
  PluginRegistry reg;
  reg.scan({ONESTACK_PLUGIN_DIR});
  Pipeline p(config("{file: maps/town_left.osm}"), reg);  // relative to the pipeline file
  topics::apply_topic_table(p);
  auto* topic = static_cast<Topic<map::LaneletMap>*>(p.topic(topics::kMap));
  REQUIRE(topic);
  CHECK(topic->latched());
  make_scheduler(p.config().scheduler)->run(p, from_seconds(3.0));
  CHECK(topic->stats().published == 1);
  auto* late = topic->add_reader("late", ReaderOptions::latest());  // joins after publication
  REQUIRE(late->latest());
  CHECK(late->latest()->lanelets.size() == 41);
  CHECK(p.slot("map")->status().snapshot().level == Level::kOk);
}

TEST_CASE("a map that cannot be read fails the pipeline before start, naming the file") {
  PluginRegistry reg;
  reg.scan({ONESTACK_PLUGIN_DIR});
  try {
    Pipeline p(config("{file: maps/nope.osm}"), reg);
    FAIL("no error");
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    CHECK(m.find("component 'map' (lanelet2_map_loader) failed to configure") != std::string::npos);
    CHECK(m.find("configs/maps/nope.osm: cannot open map file") != std::string::npos);
  }
  CHECK_THROWS_WITH(Pipeline(config("{file: maps/town_left.osm, origin_lat: 49}"), reg),
                    Catch::Contains("give both origin_lat and origin_lon, or neither"));
  CHECK_THROWS_WITH(Pipeline(config("{}"), reg), Catch::Contains("parameter 'file' is required"));
}
