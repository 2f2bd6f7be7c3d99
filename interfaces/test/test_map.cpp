// The map library: loader, traffic rules, routing graph, driving area, queries.
#include <cmath>
#include <filesystem>

#include <catch2/catch.hpp>

#include "onestack/map/driving_area.hpp"
#include "onestack/map/map_queries.hpp"
#include "onestack/map/osm_loader.hpp"
#include "onestack/map/routing_graph.hpp"

using namespace onestack;
using namespace onestack::map;

namespace {
const std::filesystem::path kSource = ONESTACK_SOURCE_DIR;
const std::filesystem::path kExample = kSource / ".." / "shared" / "data" / "lanelet2" / "mapping_example.osm";

std::shared_ptr<LaneletMap> town(bool left_hand) {
  return load_osm_file(kSource / "configs" / "maps" / (left_hand ? "town_left.osm" : "town_right.osm"));
}

std::string osm(const std::string& body) {
  return "<?xml version='1.0'?>\n<osm version='0.6'>\n" + body + "</osm>\n";
}

// Two parallel 100 m lanes along +x sharing the middle line (a dashed marking by default).
std::string two_lanes(const std::string& middle_type, const std::string& middle_subtype) {
  std::string s;
  int id = 1;
  for (double y : {0.0, 3.5, 7.0})
    for (double x : {0.0, 100.0}) {
      s += "<node id='" + std::to_string(id++) + "' lat='0' lon='0'><tag k='local_x' v='" + std::to_string(x) +
           "'/><tag k='local_y' v='" + std::to_string(y) + "'/></node>\n";
    }
  s += "<way id='10'><nd ref='1'/><nd ref='2'/><tag k='type' v='road_border'/></way>\n";
  s += "<way id='11'><nd ref='3'/><nd ref='4'/><tag k='type' v='" + middle_type + "'/><tag k='subtype' v='" +
       middle_subtype + "'/></way>\n";
  s += "<way id='12'><nd ref='5'/><nd ref='6'/><tag k='type' v='road_border'/></way>\n";
  s += "<relation id='20'><member type='way' ref='11' role='left'/><member type='way' ref='10' role='right'/>"
       "<tag k='type' v='lanelet'/><tag k='subtype' v='road'/></relation>\n";
  s += "<relation id='21'><member type='way' ref='12' role='left'/><member type='way' ref='11' role='right'/>"
       "<tag k='type' v='lanelet'/><tag k='subtype' v='road'/></relation>\n";
  return osm(s);
}
}  // namespace

TEST_CASE("mapping_example.osm: what Lanelet2 itself reports") {
  if (!std::filesystem::exists(kExample)) {
    WARN("skipped: " << kExample << " is absent (../shared/data not present)");
    return;
  }
  LoadOptions o;
  o.origin = msgs::GeoPoint{49.0, 8.4, 0};
  auto m = load_osm_file(kExample, o);
  CHECK(m->issues.empty());
  CHECK(m->lanelets.size() == 371);
  CHECK(m->areas.size() == 76);
  CHECK(m->regulatory.size() == 9);
  CHECK(m->linestrings.size() == 1140);
  CHECK(m->points.size() == 2258);
  CHECK(m->lanelet(329661501650965856));  // 64-bit ids
  int lights = 0, row = 0, speed = 0;
  for (const auto& r : m->regulatory) {
    lights += r.kind == RegulatoryKind::kTrafficLight;
    row += r.kind == RegulatoryKind::kRightOfWay;
    speed += r.kind == RegulatoryKind::kSpeedLimit;
  }
  CHECK(lights == 6);
  CHECK(row == 2);
  CHECK(speed == 1);

  TrafficRules rules("de", Participant::kVehicle);
  int passable = 0;
  for (const auto& l : m->lanelets) passable += rules.can_pass(*m, l);
  CHECK(passable == 328);

  RoutingGraph g(*m, rules);
  const auto v = g.vertex(4984315);
  REQUIRE(v);
  CHECK(g.following(*v).size() == 1);
  CHECK(g.besides(*v).size() == 3);
  CHECK(g.right(*v));
  CHECK_FALSE(g.adjacent_left(*v));
  CHECK_FALSE(g.left(*v));

  const auto to = g.vertex(2925017);
  REQUIRE(to);
  auto route = g.shortest_path(*v, *to);
  REQUIRE(route);
  CHECK(route->steps.size() == 18);
  CHECK(route->lane_changes() == 1);
  CHECK(route->steps[0].change_to_next == LaneChange::kToRight);  // directly after 4984315
  // Lanelet2: 153.949 m. Our centerline pairs bound points the same way but without
  // Lanelet2's intersection checks; the sum differs by 0.014 m.
  CHECK(route->length == Approx(153.949).margin(0.02));
  CHECK_FALSE(g.shortest_path(*v, *to, {}, false));
}

TEST_CASE("the test towns load cleanly in both handednesses") {
  for (bool left : {false, true}) {
    INFO((left ? "left-hand" : "right-hand"));
    auto m = town(left);
    for (const auto& i : m->issues) FAIL_CHECK(i.str(m->source));
    CHECK(m->projection == "local_xy");
    CHECK(m->lanelets.size() >= 40);
    CHECK(m->areas.size() == 1);
    int lights = 0;
    for (const auto& r : m->regulatory) lights += r.kind == RegulatoryKind::kTrafficLight;
    CHECK(lights == 4);
    bool crosswalk = false;
    for (const auto& l : m->lanelets) crosswalk = crosswalk || l.subtype == "crosswalk";
    CHECK(crosswalk);
  }
}

TEST_CASE("loader: broken input gives issues naming the element and the line, never a crash") {
  SECTION("missing node") {
    auto m = load_osm_string(osm("<node id='1' lat='49' lon='8.4'/>\n<node id='2' lat='49.001' lon='8.4'/>\n"
                                 "<way id='5'>\n<nd ref='1'/>\n<nd ref='2'/>\n<nd ref='3'/>\n</way>\n"),
                             "m.osm");
    REQUIRE(m->issues.size() == 1);
    CHECK(m->issues[0].str("m.osm") == "m.osm:8: error: way 5: references missing node 3 (point dropped)");
    CHECK(m->linestrings.size() == 1);
  }
  SECTION("dangling lanelet bound") {
    auto m = load_osm_string(osm("<relation id='7'>\n<member type='way' ref='99' role='left'/>\n"
                                 "<member type='way' ref='98' role='right'/>\n<tag k='type' v='lanelet'/>\n</relation>\n"),
                             "m.osm");
    REQUIRE(m->issues.size() == 3);
    CHECK(m->issues[0].str("m.osm") == "m.osm:4: error: lanelet 7: references missing way 99");
    CHECK(m->issues[2].message == "dropped: a bound is missing");
    CHECK(m->lanelets.empty());
  }
  SECTION("area that does not close") {
    auto m = load_osm_string(osm("<node id='1' lat='49' lon='8.4'/><node id='2' lat='49.001' lon='8.4'/>"
                                 "<node id='3' lat='49.001' lon='8.401'/>\n"
                                 "<way id='5'><nd ref='1'/><nd ref='2'/><nd ref='3'/></way>\n"
                                 "<relation id='8'><member type='way' ref='5' role='outer'/>"
                                 "<tag k='type' v='multipolygon'/></relation>\n"),
                             "m.osm");
    REQUIRE(m->issues.size() == 1);
    CHECK(m->issues[0].str("m.osm") == "m.osm:5: error: area 8: outer ring is not closed (dropped)");
    CHECK(m->areas.empty());
  }
  SECTION("unknown tag values are warnings") {
    auto m = load_osm_string(two_lanes("line_thin", "dashed").replace(
                                 two_lanes("line_thin", "dashed").find("v='road_border'"), 15, "v='painted_wall'"),
                             "m.osm");
    REQUIRE(m->issues.size() == 1);
    CHECK(m->issues[0].severity == MapIssue::Severity::kWarning);
    CHECK(m->issues[0].message == "unknown linestring type 'painted_wall'");
    CHECK(m->lanelets.size() == 2);
  }
  SECTION("bad coordinates and ids") {
    auto m = load_osm_string(osm("<node id='x1' lat='49' lon='8.4'/>\n<node id='2' lat='91' lon='8.4'/>\n"
                                 "<node id='3' lat='49' lon='8.4'/>\n"),
                             "m.osm");
    CHECK(m->issues.size() == 2);
    CHECK(m->points.size() == 1);
  }
  SECTION("XML errors and non-OSM files throw MapError with the place") {
    CHECK_THROWS_WITH(load_osm_string("<osm><node id='1'></osm>", "bad.osm"), Catch::StartsWith("bad.osm:1: XML error"));
    CHECK_THROWS_WITH(load_osm_string("<html/>", "x.osm"), "x.osm:1: not an OSM file (no <osm> element)");
    CHECK_THROWS_WITH(load_osm_file("/nonexistent/map.osm"), "/nonexistent/map.osm: cannot open map file");
  }
}

TEST_CASE("traffic rules: lane changes from the markings between neighbours") {
  auto change = [](const std::string& type, const std::string& sub) {
    auto m = load_osm_string(two_lanes(type, sub), "m.osm");
    RoutingGraph g(*m, TrafficRules("de", Participant::kVehicle));
    const auto right = *g.vertex(20), left = *g.vertex(21);
    return std::pair<bool, bool>{g.left(right).has_value(), g.right(left).has_value()};
  };
  CHECK(change("line_thin", "dashed") == std::pair<bool, bool>{true, true});
  CHECK(change("line_thick", "dashed") == std::pair<bool, bool>{true, true});
  CHECK(change("line_thin", "solid") == std::pair<bool, bool>{false, false});
  // solid_dashed: solid on the line's left, dashed on its right -> change from right to left only
  CHECK(change("line_thin", "solid_dashed") == std::pair<bool, bool>{true, false});
  CHECK(change("line_thin", "dashed_solid") == std::pair<bool, bool>{false, true});
  CHECK(change("curbstone", "high") == std::pair<bool, bool>{false, false});
  // No change allowed: still adjacent.
  auto m = load_osm_string(two_lanes("line_thin", "solid"), "m.osm");
  RoutingGraph g(*m, TrafficRules("de", Participant::kVehicle));
  CHECK(g.adjacent_left(*g.vertex(20)));
  CHECK(g.adjacent_right(*g.vertex(21)));
}

TEST_CASE("traffic rules: passability, participants, one-way, speed limits, handedness") {
  auto m = town(false);
  TrafficRules car("de", Participant::kVehicle), walker("de", Participant::kPedestrian), bike("de", Participant::kBicycle);
  const Lanelet* crosswalk = nullptr;
  const Lanelet* road = nullptr;
  for (const auto& l : m->lanelets) {
    if (l.subtype == "crosswalk") crosswalk = &l;
    if (l.subtype == "road" && !road) road = &l;
  }
  REQUIRE(crosswalk);
  REQUIRE(road);
  CHECK_FALSE(car.can_pass(*m, *crosswalk));
  CHECK(walker.can_pass(*m, *crosswalk));
  CHECK(walker.can_pass(*m, *crosswalk, true));  // one_way=no
  CHECK(car.can_pass(*m, *road));
  CHECK_FALSE(car.can_pass(*m, *road, true));    // one_way=yes
  CHECK(bike.can_pass(*m, *road));
  CHECK_FALSE(walker.can_pass(*m, *road));
  CHECK(car.speed_limit(*m, *road) == Approx(50 / 3.6));
  CHECK(TrafficRules("gb", Participant::kVehicle).handedness() == Handedness::kLeft);
  CHECK(TrafficRules("jp", Participant::kVehicle).handedness() == Handedness::kLeft);
  CHECK(car.handedness() == Handedness::kRight);
  CHECK_THROWS_AS(TrafficRules("xx", Participant::kVehicle), std::invalid_argument);
  // participant:* overrides: only the named participants may pass
  Lanelet l = *road;
  l.attributes.items.push_back({"participant:bicycle", "yes"});
  CHECK_FALSE(car.can_pass(*m, l));
  CHECK(bike.can_pass(*m, l));
  // The 30 km/h sign on the south arm.
  bool found30 = false;
  for (const auto& x : m->lanelets)
    for (Index r : x.regulatory)
      if (m->regulatory[r].kind == RegulatoryKind::kSpeedLimit) {
        found30 = true;
        CHECK(car.speed_limit(*m, x) == Approx(30 / 3.6));
      }
  CHECK(found30);
  // UK default: 30 mph in town
  Lanelet plain = *road;
  plain.attributes.items.clear();
  CHECK(TrafficRules("gb", Participant::kVehicle).speed_limit(*m, plain) == Approx(30 * 0.44704));
}

namespace {
// The vertex whose lanelet centerline passes nearest (x, y) heading `yaw`.
std::size_t at(const RoutingGraph& g, double x, double y, double yaw) {
  auto matches = nearest_lanelets(g, {x, y}, yaw);
  REQUIRE_FALSE(matches.empty());
  return matches.front().vertex;
}
}  // namespace

TEST_CASE("town routing: across the intersection, through the curve, into the one-way street") {
  for (bool left : {false, true}) {
    INFO((left ? "left-hand" : "right-hand"));
    auto m = town(left);
    RoutingGraph g(*m, TrafficRules(left ? "gb" : "de", Participant::kVehicle));
    const double s = left ? -1 : 1;  // mirrored x
    // Eastbound (right-hand) on the outer lane of the west arm, at x = -200.
    const auto start = at(g, s * -200, -5.25, left ? M_PI : 0);
    // Goal: the east leg after the curve, x = 200, heading away from the curve.
    const auto goal = at(g, s * 200, 118.25, left ? M_PI : 0);
    auto route = g.shortest_path(start, goal);
    REQUIRE(route);
    CHECK(route->lane_changes() == 1);  // to the inner lane for the turn into the north arm
    CHECK(route->length > 400);
    // The one-way street is reachable only in its direction.
    const auto oneway = at(g, s * -130, 100, M_PI / 2);
    CHECK(g.shortest_path(at(g, s * 200, 5.25, left ? 0 : M_PI), oneway));
    CHECK_FALSE(g.vertex(m->lanelets[g.at(oneway).lanelet].id, true));
    // Via points.
    const auto south = at(g, s * -1.75, -100, -M_PI / 2);
    auto via = g.shortest_path(start, goal, {south});
    CHECK_FALSE(via);  // the south arm (southbound) leads away and never back
    auto reach = g.reachable(start, 150.0);
    CHECK(std::find(reach.begin(), reach.end(), start) != reach.end());
    CHECK(std::find(reach.begin(), reach.end(), goal) == reach.end());
  }
}

TEST_CASE("driving area: route lanes widened to permitted neighbours, never into oncoming lanes") {
  for (bool left : {false, true}) {
    INFO((left ? "left-hand" : "right-hand"));
    auto m = town(left);
    RoutingGraph g(*m, TrafficRules(left ? "gb" : "de", Participant::kVehicle));
    const double s = left ? -1 : 1;
    // Along the avenue on the outer lane, from x = -200 to x = -20 (before the intersection).
    const auto a = at(g, s * -200, -5.25, left ? M_PI : 0);
    const auto b = at(g, s * -60, -5.25, left ? M_PI : 0);
    auto route = g.shortest_path(a, b);
    REQUIRE(route);
    auto area = driving_area(g, *route);
    REQUIRE(area.left.size() >= 2);
    REQUIRE(area.right.size() >= 2);
    // The outer lane and the dashed-separated inner lane are inside; the oncoming lanes are not.
    CHECK(point_in_polygon(area.polygon, {s * -150, -5.25}));
    CHECK(point_in_polygon(area.polygon, {s * -150, -1.75}));
    CHECK_FALSE(point_in_polygon(area.polygon, {s * -150, 1.75}));
    CHECK_FALSE(point_in_polygon(area.polygon, {s * -150, 5.25}));
    // Boundaries in driving direction: the centre line is on the driver's left in
    // right-hand traffic and on the right in left-hand traffic.
    const auto& centre_side = left ? area.right : area.left;
    const auto& curb_side = left ? area.left : area.right;
    for (const auto& p : centre_side) CHECK(p.y == Approx(0).margin(1e-6));
    for (const auto& p : curb_side) CHECK(p.y == Approx(-7).margin(1e-6));
    CHECK(area.lanelets.size() == 4);  // two lanelets long, two lanes wide
    auto narrow = driving_area(g, *route, {.widen_to_neighbours = false});
    CHECK_FALSE(point_in_polygon(narrow.polygon, {s * -150, -1.75}));
    CHECK(narrow.speed_limit.size() == narrow.left.size());
    CHECK(narrow.speed_limit.front() == Approx(50 / 3.6));
    auto msg = to_message(area);
    CHECK(msg.left.size() == area.left.size());
  }
}

TEST_CASE("queries: heading-aware nearest lanelets and arc coordinates") {
  auto m = town(false);
  RoutingGraph g(*m, TrafficRules("de", Participant::kVehicle));
  // On the centre line of the north-south street, the heading decides the lane.
  auto north = nearest_lanelets(g, {0.2, -100}, M_PI / 2);
  auto south = nearest_lanelets(g, {0.2, -100}, -M_PI / 2);
  REQUIRE_FALSE(north.empty());
  REQUIRE_FALSE(south.empty());
  CHECK(north.front().lanelet != south.front().lanelet);
  CHECK(north.front().heading_error < 0.1);
  CHECK(north.front().inside);
  ArcCoordinates c = project({{0, 0}, {10, 0}, {10, 10}}, {12, 5});
  CHECK(c.s == Approx(15));
  CHECK(c.d == Approx(-2));
  CHECK(c.heading == Approx(M_PI / 2));
  CHECK(project({{0, 0}, {10, 0}}, {5, 3}).d == Approx(3));
}

TEST_CASE("centerline pairs the closer next bound point") {
  auto c = compute_centerline({{0, 1}, {5, 1}, {10, 1}}, {{0, -1}, {10, -1}});
  // (0,0), then left advances (5,1)-(0,-1), then right (5,1)-(10,-1), then the end pair.
  REQUIRE(c.size() == 4);
  CHECK(c[0].x == 0);
  CHECK(c[1].x == Approx(2.5));
  CHECK(c[2].x == Approx(7.5));
  CHECK(c[3].x == Approx(10));
  CHECK(polyline_length(c) == Approx(10));
}

TEST_CASE("route centerline crosses over at a lane change instead of jumping back") {
  auto m = town(false);
  RoutingGraph g(*m, TrafficRules("de", Participant::kVehicle));
  // West arm, outer eastbound lane, to the north arm: needs a change to the inner lane.
  const auto a = nearest_lanelets(g, {-200, -5.25}, 0).front().vertex;
  const auto b = nearest_lanelets(g, {1.75, 60}, M_PI / 2).front().vertex;
  auto route = g.shortest_path(a, b);
  REQUIRE(route);
  REQUIRE(route->lane_changes() == 1);
  const auto line = route_centerline(g, *route);
  REQUIRE(line.size() > 10);
  for (std::size_t i = 2; i < line.size(); ++i) {
    const double h1 = std::atan2(line[i - 1].y - line[i - 2].y, line[i - 1].x - line[i - 2].x);
    const double h2 = std::atan2(line[i].y - line[i - 1].y, line[i].x - line[i - 1].x);
    CHECK(std::abs(std::remainder(h2 - h1, 2 * M_PI)) < M_PI / 2);  // never turns back
  }
  // And the message round trip keeps lanelets and changes.
  msgs::Route msg;
  for (const auto& s : route->steps)
    msg.segments.push_back({m->lanelets[s.vertex.lanelet].id,
                            s.change_to_next == LaneChange::kToLeft ? msgs::RouteSegment::Change::kLeft
                                                                    : s.change_to_next == LaneChange::kToRight ? msgs::RouteSegment::Change::kRight
                                                                                                               : msgs::RouteSegment::Change::kNone,
                            0});
  std::size_t missing = 99;
  auto back = route_path(g, msg, &missing);
  CHECK(missing == 0);
  REQUIRE(back.steps.size() == route->steps.size());
  for (std::size_t i = 0; i < back.steps.size(); ++i) {
    CHECK(back.steps[i].vertex == route->steps[i].vertex);
    CHECK(back.steps[i].change_to_next == route->steps[i].change_to_next);
  }
}
