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
  CHECK(j["length_m"].get<double>() == Approx(153.949).margin(0.001));
  CHECK(j["cost_kind"] == "distance");
  // The split after a tapered lane: Lanelet2's distance and the centerline length part ways.
  const std::string split = "map route \"" + example() + "\" 104180959442016125 5219605276379452838 --origin 49.0,8.4 --json";
  auto by_distance = test::run_onestack(split);
  auto by_centerline = test::run_onestack(split + " --cost centerline");
  REQUIRE(by_distance.exit_code == 0);
  REQUIRE(by_centerline.exit_code == 0);
  CHECK(json::parse(by_distance.out)["lanelets"][1]["lanelet"] == 5500878114409909220ull);
  CHECK(json::parse(by_centerline.out)["lanelets"][1]["lanelet"] == 5872433480342781773ull);
  // travel time: seconds, a lane change 5 s unless told
  auto by_time = test::run_onestack(split + " --cost travel_time");
  REQUIRE(by_time.exit_code == 0);
  const json t = json::parse(by_time.out);
  CHECK(t["cost_kind"] == "travel_time");
  auto by_time_10 = test::run_onestack(split + " --cost travel_time --lane-change-cost 10");
  REQUIRE(by_time_10.exit_code == 0);
  const json t10 = json::parse(by_time_10.out);
  REQUIRE(t["lane_changes"] == 1);
  REQUIRE(t10["lanelets"] == t["lanelets"]);
  CHECK(t10["cost"].get<double>() - t["cost"].get<double>() == Approx(5.0));  // the default penalty is 5 s
  // the former name "time" is the same cost, reported by its name
  auto by_old_name = test::run_onestack(split + " --cost time");
  REQUIRE(by_old_name.exit_code == 0);
  CHECK(json::parse(by_old_name.out)["cost_kind"] == "travel_time");
  CHECK(json::parse(by_old_name.out)["cost"] == t["cost"]);
  auto by_time_old_name = test::run_onestack(split + " --cost time");
  REQUIRE(by_time_old_name.exit_code == 0);  // the former name still works
  CHECK(json::parse(by_time_old_name.out)["cost"] == t["cost"]);
  auto bad = test::run_onestack(split + " --cost fastest");
  CHECK(bad.exit_code == 2);
  CHECK(bad.err.find("--cost must be distance, travel_time or centerline, not 'fastest'") != std::string::npos);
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
