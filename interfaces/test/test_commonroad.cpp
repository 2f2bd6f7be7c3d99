// CommonRoad import: the project's own files in tests/commonroad (2020a and 2018b), the map
// and scenario they become, and bad files refused at file:line.
#include <catch2/catch.hpp>

#include "onestack/map/osm_loader.hpp"
#include "onestack/map/routing_graph.hpp"
#include "onestack/map/traffic_rules.hpp"
#include "onestack/runtime/error.hpp"
#include "onestack/scenario/commonroad.hpp"
#include "onestack/scenario/scenario.hpp"

using namespace onestack;

namespace {
const std::string kDir = std::string(ONESTACK_SOURCE_DIR) + "/tests/commonroad/";

bool warned(const scenario::CommonRoadImport& im, const std::string& where, const std::string& what) {
  for (const auto& w : im.warnings)
    if (w.find(where) != std::string::npos && w.find(what) != std::string::npos) return true;
  return false;
}

std::string error(const std::string& xml) {
  try {
    scenario::import_commonroad_text(xml, "bad.xml", "map.osm");
  } catch (const runtime::ConfigError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST_CASE("CommonRoad 2020a: lanelets, signs, lights, obstacles and the planning problem") {
  const auto im = scenario::import_commonroad(kDir + "ZAM_Straight-1_1_T-1.xml", "map.osm");
  CHECK(im.version == "2020a");
  CHECK(im.name == "ZAM_Straight-1_1_T-1");
  // The map: four lanelets keeping their ids, successors connected, neighbours sharing the
  // dashed bound, the 274 sign's 13.89 m/s on them.
  const auto map = map::load_osm_string(im.osm, "map.osm");
  REQUIRE(map->errors() == 0);
  REQUIRE(map->lanelets.size() == 4);
  map::TrafficRules rules("de", map::Participant::kVehicle);
  const map::RoutingGraph g(*map, rules);
  const auto from = g.vertex(10), to = g.vertex(20), left = g.vertex(11);
  REQUIRE(from);
  REQUIRE(to);
  REQUIRE(left);
  CHECK(std::find(g.following(*from).begin(), g.following(*from).end(), *to) != g.following(*from).end());
  CHECK(g.left(*from) == left);
  CHECK(rules.speed_limit(*map, *map->lanelet(10)) == Approx(13.89));
  // The scenario.
  const auto s = scenario::Scenario::parse(im.scenario_yaml, "scenario.yaml");
  CHECK(s.ego_start.x == 10);
  CHECK(s.ego_start_at_center);
  REQUIRE(s.goal_regions.size() == 1);
  const auto& gr = s.goal_regions.front();
  CHECK(gr.time_lo == Approx(10.0));  // steps 100..300 at 0.1 s
  CHECK(gr.time_hi == Approx(30.0));
  CHECK(gr.velocity_hi == Approx(14));
  CHECK(gr.orientation_lo == Approx(-0.5));
  REQUIRE(gr.polygons.size() == 1);
  CHECK(gr.polygons.front().size() == 4);
  CHECK(s.duration_s == Approx(30));
  REQUIRE(s.actors.size() == 2);
  CHECK(s.actors[0].type == scenario::Actor::Type::kParkedCar);
  CHECK(s.actors[0].start.x == 180);
  CHECK(s.actors[1].type == scenario::Actor::Type::kReplay);
  REQUIRE(s.actors[1].trajectory.size() == 4);
  CHECK(s.actors[1].trajectory[2].t == Approx(10.0));
  CHECK(s.actors[1].trajectory[2].x == Approx(130));
  REQUIRE(s.lights.size() == 1);
  CHECK(s.light_state(s.lights[0].regulatory_id, 5.9) == "red");
  CHECK(s.light_state(s.lights[0].regulatory_id, 6.1) == "green");
  CHECK(map->regulatory.size() == 1);
  CHECK(map->regulatory[0].id == s.lights[0].regulatory_id);
  // Everything not carried over is named with its line.
  CHECK(warned(im, "ZAM_Straight-1_1_T-1.xml:44:", "traffic sign 201 (ZAM 206) not interpreted"));
  CHECK(warned(im, "ZAM_Straight-1_1_T-1.xml:52:", "intersection 400 not imported"));
  CHECK(warned(im, "ZAM_Straight-1_1_T-1.xml:7:", "location"));
  CHECK(warned(im, "ZAM_Straight-1_1_T-1.xml:18:", "lanelet 11: bounds with 2 and 3 points"));
}

TEST_CASE("CommonRoad 2018b: negative ids, speedLimit, roles, a lanelet goal") {
  const auto im = scenario::import_commonroad(kDir + "DEU_Old-1_1_T-1.xml", "map.osm");
  CHECK(im.version == "2018b");
  const auto map = map::load_osm_string(im.osm, "map.osm");
  REQUIRE(map->errors() == 0);
  REQUIRE(map->lanelet(-5));
  map::TrafficRules rules("de", map::Participant::kVehicle);
  CHECK(rules.speed_limit(*map, *map->lanelet(-5)) == Approx(11.11));
  const auto s = scenario::Scenario::parse(im.scenario_yaml, "scenario.yaml");
  REQUIRE(s.actors.size() == 2);
  CHECK(s.actors[0].type == scenario::Actor::Type::kReplay);
  CHECK(s.actors[1].type == scenario::Actor::Type::kStaticObject);  // constructionZone
  CHECK(s.actors[1].length == Approx(0.6));                           // a circle of radius 0.3
  REQUIRE(s.goal_regions.size() == 1);
  CHECK(s.goal_regions[0].polygons.front().size() == 4);  // lanelet 6: right bound, left bound back
  CHECK(!s.goal_regions[0].has_velocity);
  CHECK(s.goals.front().x == Approx(170));  // the mission goes to the goal lanelet's middle
}

TEST_CASE("bad CommonRoad files are refused at file:line") {
  const std::string head =
      "<?xml version='1.0'?>\n<commonRoad timeStepSize='0.1' commonRoadVersion='2020a' benchmarkID='ZAM_X-1_1_T-1'>\n";
  const std::string lanelet =
      "<lanelet id='1'><leftBound><point><x>0</x><y>3</y></point><point><x>9</x><y>3</y></point></leftBound>"
      "<rightBound><point><x>0</x><y>0</y></point><point><x>9</x><y>0</y></point></rightBound><laneletType>urban</laneletType></lanelet>\n";
  const std::string pp =
      "<planningProblem id='9'><initialState><position><point><x>1</x><y>1.5</y></point></position><orientation><exact>0</exact>"
      "</orientation><velocity><exact>0</exact></velocity><time><exact>0</exact></time></initialState>\n"
      "<goalState><position><lanelet ref='1'/></position><time><intervalStart>0</intervalStart><intervalEnd>50</intervalEnd></time></goalState>"
      "</planningProblem>\n";
  CHECK(error(head + lanelet + pp + "</commonRoad>\n").empty());
  CHECK(error(head + lanelet + "<lanelet id='2'>\n").rfind("bad.xml:4: XML error", 0) == 0);
  CHECK(error("<?xml version='1.0'?>\n<commonRoad commonRoadVersion='2020a' benchmarkID='X'>\n" + lanelet + pp + "</commonRoad>") ==
        "bad.xml:2: the root has no timeStepSize");
  CHECK(error("<?xml version='1.0'?>\n<commonRoad timeStepSize='0.1' commonRoadVersion='2017a' benchmarkID='X'>\n</commonRoad>") ==
        "bad.xml:2: commonRoadVersion '2017a' is not one of 2018b, 2020a");
  CHECK(error(head + lanelet + "</commonRoad>\n") == "bad.xml:2: the file has no planningProblem");
  const std::string right = "<rightBound><point><x>0</x><y>0</y></point><point><x>9</x><y>0</y></point></rightBound>";
  CHECK(error(head + "<lanelet id='1'><leftBound><point><x>0</x><y>3</y></point></leftBound></lanelet>\n" + pp + "</commonRoad>") ==
        "bad.xml:3: lanelet 1 needs a leftBound and a rightBound");
  CHECK(error(head + "<lanelet id='1'><leftBound><point><x>0</x><y>3</y></point></leftBound>" + right + "</lanelet>\n" + pp +
              "</commonRoad>") == "bad.xml:3: <leftBound> needs at least 2 points");
  CHECK(error(head + "<lanelet id='1'><leftBound><point><x>zero</x><y>3</y></point><point><x>9</x><y>3</y></point></leftBound>" + right +
              "</lanelet>\n" + pp + "</commonRoad>") == "bad.xml:3: x: 'zero' is not a number");
  std::string point_goal = pp;
  point_goal.replace(point_goal.find("<lanelet ref='1'/>"), 18, "<point><x>5</x><y>1</y></point>");
  CHECK(error(head + lanelet + point_goal + "</commonRoad>") == "bad.xml:5: a goal position must be an area (shapes or lanelets), not a point");
  std::string missing = pp;
  missing.replace(missing.find("<lanelet ref='1'/>"), 18, "<lanelet ref='77'/>");
  CHECK(error(head + lanelet + missing + "</commonRoad>") == "bad.xml:5: goal lanelet 77 is not in the file");
  CHECK(error(head + lanelet + lanelet + pp + "</commonRoad>") == "bad.xml:4: id 1 is used twice");
  CHECK(error("<html/>") == "bad.xml:1: not a CommonRoad file (no <commonRoad> root element)");
}
