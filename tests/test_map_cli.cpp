// onestack map info / route / render, driven like a script.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "test_support.hpp"

using namespace onestack;
using nlohmann::json;

namespace {
std::string town() { return "\"" + (test::source_dir() / "configs" / "maps" / "town_right.osm").string() + "\""; }
std::string example() { return (test::shared_data_dir() / "lanelet2" / "mapping_example.osm").string(); }
}  // namespace

TEST_CASE("map info --json counts the test town") {
  auto r = test::run_onestack("map info " + town() + " --json");
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  json j = json::parse(r.out);
  CHECK(j["projection"] == "local_xy");
  CHECK(j["lanelets"] == 41);
  CHECK(j["regulatory_kinds"]["traffic_light"] == 4);
  CHECK(j["errors"] == 0);
  CHECK(j["rules"] == "de");
  CHECK(j["passable_lanelets"] == 40);
}

TEST_CASE("map route on mapping_example.osm matches Lanelet2") {
  if (!std::filesystem::exists(example())) {
    WARN("skipped: " << example() << " is absent");
    return;
  }
  auto r = test::run_onestack("map route \"" + example() + "\" 4984315 2925017 --origin 49.0,8.4 --json");
  REQUIRE(r.exit_code == 0);
  json j = json::parse(r.out);
  CHECK(j["route_found"] == true);
  CHECK(j["lanelets"].size() == 18);
  CHECK(j["lane_changes"] == 1);
  CHECK(j["lanelets"][0]["lane_change_to_next"] == "right");
  CHECK(j["length_m"].get<double>() == Approx(153.949).margin(0.02));
  auto none = test::run_onestack("map route \"" + example() + "\" 4984315 2925017 --no-lane-changes");
  CHECK(none.exit_code == 1);
  CHECK(none.out == "no route from 4984315 to 2925017 without lane changes\n");
  CHECK(none.err.empty());
}

TEST_CASE("map route answers clearly for unknown, impassable and unreachable lanelets") {
  auto unknown = test::run_onestack("map route " + town() + " 100017 999");
  CHECK(unknown.exit_code == 2);
  CHECK(unknown.err == "error: lanelet 999 is not in the map\n");
  auto crosswalk = test::run_onestack("map route " + town() + " 100017 100029");
  CHECK(crosswalk.exit_code == 2);
  CHECK(crosswalk.err.find("is not passable for a vehicle") != std::string::npos);
  auto ok = test::run_onestack("map route " + town() + " 100017 100046 --json");
  REQUIRE(ok.exit_code == 0);
  CHECK(json::parse(ok.out)["lanelets"].size() == 6);
  auto bad = test::run_onestack("map route " + town() + " 100017 abc");
  CHECK(bad.exit_code == 2);
  CHECK(bad.err.find("'abc' is not a lanelet id") != std::string::npos);
  auto missing = test::run_onestack("map info /nonexistent.osm");
  CHECK(missing.exit_code == 2);
  CHECK(missing.err == "error: /nonexistent.osm: cannot open map file\n");
}

TEST_CASE("map render writes an SVG with lanes, markings, route and driving area") {
  const auto svg = std::filesystem::temp_directory_path() / "onestack_town_test.svg";
  auto r = test::run_onestack("map render " + town() + " --route 100017,100046 -o \"" + svg.string() + "\"");
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  std::ifstream in(svg);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string s = ss.str();
  CHECK(s.rfind("<svg xmlns='http://www.w3.org/2000/svg'", 0) == 0);
  CHECK(s.find("stroke-dasharray:8,8") != std::string::npos);  // dashed lane markings
  CHECK(s.find("fill:#3cb371") != std::string::npos);          // driving area
  CHECK(s.find("stroke:#1f5fd1") != std::string::npos);        // route
  CHECK(s.find("fill:#e0301e") != std::string::npos);          // traffic lights
  std::filesystem::remove(svg);
  CHECK(test::run_onestack("map render " + town()).exit_code == 2);  // no -o
}
