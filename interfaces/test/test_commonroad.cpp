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

namespace {
scenario::CommonRoadImport import_text(const std::string& xml) { return scenario::import_commonroad_text(xml, "t.xml", "map.osm"); }
const std::string kHead = "<?xml version='1.0'?>\n<commonRoad timeStepSize='0.1' commonRoadVersion='2020a' benchmarkID='ZAM_T-1_1_T-1'>\n";
std::string lanelet(int id, double x0, double x1, double y0, double y1, const std::string& extra = "",
                    const std::string& left_points = "") {
  auto pt = [](double x, double y) { return "<point><x>" + std::to_string(x) + "</x><y>" + std::to_string(y) + "</y></point>"; };
  return "<lanelet id='" + std::to_string(id) + "'><leftBound>" + (left_points.empty() ? pt(x0, y1) + pt(x1, y1) : left_points) +
         "</leftBound><rightBound>" + pt(x0, y0) + pt(x1, y0) + "</rightBound>" + extra + "<laneletType>urban</laneletType></lanelet>\n";
}
const std::string kProblem =
    "<planningProblem id='99'><initialState><position><point><x>1</x><y>1.5</y></point></position><orientation><exact>0</exact>"
    "</orientation><velocity><exact>0</exact></velocity><time><exact>0</exact></time></initialState>\n"
    "<goalState><position><lanelet ref='1'/></position><time><intervalStart>0</intervalStart><intervalEnd>50</intervalEnd></time>"
    "<orientation><intervalStart>3.0</intervalStart><intervalEnd>3.6</intervalEnd></orientation></goalState></planningProblem>\n";
}  // namespace

TEST_CASE("CommonRoad import: successors within a centimetre connect, shared bounds stay shared") {
  // Lanelet 2 starts 0.6 mm away from lanelet 1's end; lanelet 3 is 1's left neighbour, its
  // right bound is 1's left bound, and 1's left bound has an extra point in the middle.
  const std::string mid = "<point><x>0</x><y>3</y></point><point><x>50</x><y>3</y></point><point><x>100</x><y>3</y></point>";
  const std::string l3 = "<lanelet id='3'><leftBound><point><x>0</x><y>6</y></point><point><x>100</x><y>6</y></point></leftBound><rightBound>" +
                         mid + "</rightBound><laneletType>urban</laneletType></lanelet>\n";
  const auto im = import_text(kHead + lanelet(1, 0, 100, 0, 3, "<successor ref='2'/>", mid) + lanelet(2, 100.0006, 200, 0, 3) + l3 +
                              kProblem + "</commonRoad>");
  const auto map = map::load_osm_string(im.osm, "map.osm");
  map::TrafficRules rules("de", map::Participant::kVehicle);
  const map::RoutingGraph g(*map, rules);
  const auto v1 = g.vertex(1), v2 = g.vertex(2), v3 = g.vertex(3);
  REQUIRE(v1);
  REQUIRE(v2);
  REQUIRE(v3);
  CHECK(std::find(g.following(*v1).begin(), g.following(*v1).end(), *v2) != g.following(*v1).end());
  CHECK((g.left(*v1) == v3 || g.adjacent_left(*v1) == v3));  // neighbours, the bound is one linestring
  // The goal's orientation interval [3.0, 3.6] rad is shifted to start inside [-pi, pi).
  const auto s = scenario::Scenario::parse(im.scenario_yaml, "scenario.yaml");
  CHECK(s.goal_regions[0].orientation_lo == Approx(3.0).margin(1e-3));
  CHECK(s.goal_regions[0].orientation_hi == Approx(3.6).margin(1e-3));
}

TEST_CASE("CommonRoad import: light offsets, derived velocities, refused values") {
  // timeOffset 30 steps: CommonRoad's phase at step k is (k - 30) mod 660.
  const std::string light =
      "<trafficLight id='50'><cycle><cycleElement><duration>60</duration><color>red</color></cycleElement>"
      "<cycleElement><duration>600</duration><color>green</color></cycleElement><timeOffset>30</timeOffset></cycle></trafficLight>\n";
  const std::string mover =
      "<dynamicObstacle id='60'><type>car</type><shape><rectangle><length>4</length><width>2</width></rectangle></shape>"
      "<initialState><position><point><x>10</x><y>1.5</y></point></position><orientation><exact>0</exact></orientation><time><exact>0</exact></time></initialState>"
      "<trajectory><state><position><point><x>20</x><y>1.5</y></point></position><time><exact>10</exact></time></state></trajectory></dynamicObstacle>\n";
  const auto im = import_text(kHead + lanelet(1, 0, 100, 0, 3, "<trafficLightRef ref='50'/>") + light + mover + kProblem + "</commonRoad>");
  const auto s = scenario::Scenario::parse(im.scenario_yaml, "scenario.yaml");
  REQUIRE(s.lights.size() == 1);
  const auto id = s.lights[0].regulatory_id;
  CHECK(s.light_state(id, 2.9) == "green");  // step 29: (29 - 30) mod 660 = 659, the end of green
  CHECK(s.light_state(id, 3.05) == "red");
  CHECK(s.light_state(id, 8.95) == "red");
  CHECK(s.light_state(id, 9.05) == "green");
  // No <velocity> in the states: 10 m in 1 s.
  REQUIRE(s.actors.size() == 1);
  CHECK(s.actors[0].trajectory[0].v == Approx(10));
  CHECK(s.actors[0].trajectory[1].v == Approx(10));
  bool told = false;
  for (const auto& w : im.warnings) told = told || w.find("taken from the motion") != std::string::npos;
  CHECK(told);
  // Refused.
  auto err = [&](const std::string& body) { return error(kHead + body + "</commonRoad>"); };
  CHECK(err("<lanelet id='1e30'/>" + kProblem) == "bad.xml:3: lanelet id: '1e30' is not a whole number");
  CHECK(err(lanelet(1, 0, 100, 0, 3) + "<staticObstacle id='7'><type>unknown</type><shape><circle><radius>-1</radius></circle></shape>"
            "<initialState><position><point><x>1</x><y>1</y></point></position><time><exact>0</exact></time></initialState></staticObstacle>\n" + kProblem)
            .find("a circle needs a positive radius") != std::string::npos);
  std::string no_time = kProblem;
  no_time.replace(no_time.find("<time><intervalStart>0</intervalStart><intervalEnd>50</intervalEnd></time>"), 72, "");
  CHECK(err(lanelet(1, 0, 100, 0, 3) + no_time).find("a goalState needs a time interval") != std::string::npos);
  const std::string old = "<?xml version='1.0'?>\n<commonRoad timeStepSize='0.1' commonRoadVersion='2018b' benchmarkID='ZAM_T-1_1_T-1'>\n";
  CHECK(error(old + lanelet(1, 0, 100, 0, 3) + "<obstacle id='8'><role>moving</role></obstacle>\n" + kProblem + "</commonRoad>") ==
        "bad.xml:4: obstacle role 'moving' is not one of static, dynamic");
}
