// The map library: loader, traffic rules, routing graph, driving area, queries.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>
#include <random>
#include <tuple>

#include <catch2/catch.hpp>

#include "onestack/map/driving_area.hpp"
#include "onestack/map/map_queries.hpp"
#include "onestack/map/osm_loader.hpp"
#include "onestack/map/routing_graph.hpp"

using namespace onestack;
using namespace onestack::map;
using P2 = msgs::Point2;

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
  // Lanelet2: 153.949 m (the centerlines built as Lanelet2 builds them)
  CHECK(route->length == Approx(153.949).margin(0.001));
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

// A lanelet from two ways of local points (id 30, left way 10, right way 11).
std::string lanelet_of(std::vector<std::pair<double, double>> left, std::vector<std::pair<double, double>> right,
                       bool left_reversed, bool right_reversed) {
  std::string s;
  int id = 1;
  auto way = [&](int way_id, std::vector<std::pair<double, double>> pts, bool reversed) {
    if (reversed) std::reverse(pts.begin(), pts.end());
    std::string w = "<way id='" + std::to_string(way_id) + "'>";
    for (const auto& [x, y] : pts) {
      s += "<node id='" + std::to_string(id) + "' lat='0' lon='0'><tag k='local_x' v='" + std::to_string(x) +
           "'/><tag k='local_y' v='" + std::to_string(y) + "'/></node>\n";
      w += "<nd ref='" + std::to_string(id++) + "'/>";
    }
    return w + "<tag k='type' v='line_thin'/><tag k='subtype' v='solid'/></way>\n";
  };
  const std::string ways = way(10, left, left_reversed) + way(11, right, right_reversed);
  return osm(s + ways + "<relation id='30'><member type='way' ref='10' role='left'/><member type='way' ref='11' role='right'/>"
                        "<tag k='type' v='lanelet'/><tag k='subtype' v='road'/></relation>\n");
}

// A right U-turn (177 deg, 12 m radius) whose inner (right) bound has three points, the
// middle one a corner: the left bound's middle is nearest to that corner, where only
// Lanelet2's corner rule of its signed distance tells the side right.
const std::vector<std::pair<double, double>> kUturnLeft{{0.0, 1.6}, {1.9, 1.4}, {4.3, 0.8},  {7.1, -0.5},
                                                        {8.7, -1.7}, {13.2, -9.3}, {13.4, -10.7}, {0.7, -25.3}},
    kUturnRight{{0.0, -1.6}, {1.1, -1.6}, {0.6, -22.2}};

TEST_CASE("bounds are aligned as Lanelet2 aligns them, its corner rule included") {
  for (bool lr : {false, true})
    for (bool rr : {false, true}) {
      INFO("left way reversed " << lr << ", right way reversed " << rr);
      auto m = load_osm_string(lanelet_of(kUturnLeft, kUturnRight, lr, rr), "u.osm");
      REQUIRE(m->lanelets.size() == 1);
      for (const auto& i : m->issues) FAIL_CHECK(i.str("u.osm"));
      const Lanelet& l = m->lanelets[0];
      // both bounds start at the U-turn's entry, the eight-point bound on the left
      const auto left = m->polyline(l.left), right = m->polyline(l.right);
      CHECK(left.size() == 8);
      CHECK(left.front().y == Approx(1.6));
      CHECK(right.front().y == Approx(-1.6));
      CHECK(right.back().y == Approx(-22.2));
      // the centreline runs from entry to exit without crossing itself
      const auto& c = l.centerline;
      CHECK(std::hypot(c.front().x, c.front().y) < 1e-9);
      CHECK(std::hypot(c.back().x - 0.65, c.back().y + 23.75) < 1e-9);
      const auto cr = [](P2 o, P2 p, P2 q) { return (p.x - o.x) * (q.y - o.y) - (p.y - o.y) * (q.x - o.x); };
      for (std::size_t a = 1; a < c.size(); ++a)
        for (std::size_t b = a + 2; b < c.size(); ++b) {
          const bool crossing = cr(c[a - 1], c[a], c[b - 1]) * cr(c[a - 1], c[a], c[b]) < 0 &&
                                cr(c[b - 1], c[b], c[a - 1]) * cr(c[b - 1], c[b], c[a]) < 0;
          CHECK_FALSE(crossing);
        }
      CHECK(l.length == Approx(30.39).margin(0.05));
    }
  // a lane whose bounds pair up gets no warning (the shipped maps and the Lanelet2 example
  // load without warnings: tests above)
  const auto straight = load_osm_string(two_lanes("line_thin", "dashed"), "m.osm");
  for (const auto& i : straight->issues) FAIL_CHECK(i.str("m.osm"));
}

TEST_CASE("bounds that still run against each other after the alignment are named in a warning") {
  // a 146 deg bend whose coarse inner bound crosses the outer one: Lanelet2's alignment
  // leaves the bounds against each other, and so does this loader
  const std::vector<std::pair<double, double>> left{{0.0, 17.8}, {0.4, 17.8}, {1.7, 17.7},  {10.7, 14.3},
                                                    {15.5, -8.8}, {14.0, -11.0}, {11.4, -13.7}, {10.0, -14.8}},
      right{{0.0, 14.2}, {6.0, 12.9}, {14.1, 1.7}, {8.0, -11.8}};
  auto m = load_osm_string(lanelet_of(left, right, false, false), "x.osm");
  REQUIRE(m->lanelets.size() == 1);
  REQUIRE(m->issues.size() == 1);
  CHECK(m->issues[0].severity == MapIssue::Severity::kWarning);
  CHECK(m->issues[0].element == "lanelet 30");
  CHECK(m->issues[0].line > 0);
  CHECK_THAT(m->issues[0].message, Catch::Contains("against each other"));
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
    const auto dir = std::filesystem::temp_directory_path();
    CHECK_THROWS_WITH(load_osm_file(dir), dir.string() + ": is a directory, not a map file");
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

namespace {
// Lanelet2's approximatedLength2d written out again for the checks below.
double sampled_length(const std::vector<msgs::Point2>& l) {
  const std::size_t n = l.size(), step = n / 10 > 1 ? n / 10 : 1;
  double len = 0;
  std::size_t a = 0;
  for (std::size_t b = step; b < n; b += step) len += std::hypot(l[b].x - l[a].x, l[b].y - l[a].y), a = b;
  if (a + 1 < n) len += std::hypot(l[n - 1].x - l[a].x, l[n - 1].y - l[a].y);
  return len;
}
std::shared_ptr<LaneletMap> example_map() {
  LoadOptions o;
  o.origin = msgs::GeoPoint{49.0, 8.4, 0};
  return load_osm_file(kExample, o);
}
std::vector<Id> ids_of(const LaneletMap& m, const RoutePath& p) {
  std::vector<Id> out;
  for (const auto& s : p.steps) out.push_back(m.lanelets[s.vertex.lanelet].id);
  return out;
}
}  // namespace

TEST_CASE("approximated_length samples every max(1, n / 10)-th point as Lanelet2 does") {
  CHECK(approximated_length({}) == 0);
  CHECK(approximated_length({{1, 1}}) == 0);
  CHECK(approximated_length({{0, 0}, {3, 4}}) == Approx(5));
  // 25 points on a unit zig-zag: step 2 skips every other point
  std::vector<msgs::Point2> zig;
  for (int k = 0; k < 25; ++k) zig.push_back({double(k), k % 2 ? 1.0 : 0.0});
  CHECK(approximated_length(zig) == Approx(24.0));  // points 0, 2, ..., 24 all on y = 0
  CHECK(polyline_length(zig) == Approx(24 * std::sqrt(2.0)));
  zig.pop_back();  // 24 points: 0, 2, ..., 22, then on to 23
  CHECK(approximated_length(zig) == Approx(22.0 + std::sqrt(2.0)));
  CHECK(approximated_length(zig) == Approx(sampled_length(zig)));
}

TEST_CASE("mapping_example.osm: centerlines and routing costs as Lanelet2's") {
  if (!std::filesystem::exists(kExample)) {
    WARN("skipped: " << kExample << " is absent (../shared/data not present)");
    return;
  }
  auto m = example_map();
  const Lanelet* l45096 = m->lanelet(45096);
  REQUIRE(l45096);
  CHECK(l45096->length == Approx(14.252).margin(0.001));  // Lanelet2: 14.252 m (the old walk: 15.269 m)
  // No centerline segment crosses a bound of its lanelet.
  for (const auto& l : m->lanelets) {
    if (l.centerline_ls != kNoIndex) continue;
    const auto left = m->polyline(l.left), right = m->polyline(l.right);
    for (std::size_t k = 1; k < l.centerline.size(); ++k)
      for (const auto* b : {&left, &right})
        for (std::size_t q = 1; q < b->size(); ++q) {
          const auto& a1 = l.centerline[k - 1];
          const auto& a2 = l.centerline[k];
          const auto& b1 = (*b)[q - 1];
          const auto& b2 = (*b)[q];
          const auto side = [](const msgs::Point2& o, const msgs::Point2& p, const msgs::Point2& r) {
            return (p.x - o.x) * (r.y - o.y) - (p.y - o.y) * (r.x - o.x);
          };
          const double d1 = side(b1, b2, a1), d2 = side(b1, b2, a2), d3 = side(a1, a2, b1), d4 = side(a1, a2, b2);
          const bool crossing = ((d1 > 1e-9 && d2 < -1e-9) || (d1 < -1e-9 && d2 > 1e-9)) && ((d3 > 1e-9 && d4 < -1e-9) || (d3 < -1e-9 && d4 > 1e-9));
          if (crossing) FAIL_CHECK("lanelet " << l.id << ": centerline segment " << k << " crosses a bound");
        }
  }

  TrafficRules rules("de", Participant::kVehicle);
  RoutingGraph g(*m, rules);  // Lanelet2's distance cost by default
  RoutingGraph by_centerline(*m, rules, {RoutingCost::Kind::kCenterline, 10});
  RoutingGraph by_time(*m, rules, {RoutingCost::Kind::kTravelTime, 5});
  // The split after 104180959442016125 (a tapered lane): Lanelet2's left-bound length takes
  // the successor first and changes right after it; the centerline length changes first.
  const auto from = g.vertex(104180959442016125), to = g.vertex(5219605276379452838);
  REQUIRE(from);
  REQUIRE(to);
  const auto p = g.shortest_path(*from, *to);
  REQUIRE(p);
  CHECK(ids_of(*m, *p) == std::vector<Id>{104180959442016125, 5500878114409909220, 5219605276379452838});
  CHECK(p->steps[1].change_to_next == LaneChange::kToRight);
  const auto q = by_centerline.shortest_path(*from, *to);
  REQUIRE(q);
  CHECK(ids_of(*m, *q) == std::vector<Id>{104180959442016125, 5872433480342781773, 5219605276379452838});
  CHECK(q->steps[0].change_to_next == LaneChange::kToRight);

  // A lanelet's cost is its left bound sampled; driven against its direction, its right
  // bound reversed (Lanelet2's inverted lanelet).
  int inverted = 0;
  for (std::size_t v = 0; v < g.size(); ++v) {
    const Lanelet& l = m->lanelets[g.at(v).lanelet];
    auto bound = m->polyline(g.at(v).inverted ? l.right : l.left);
    if (g.at(v).inverted) std::reverse(bound.begin(), bound.end()), ++inverted;
    CHECK(g.cost_of(v) == Approx(sampled_length(bound)).epsilon(1e-12));
  }
  CHECK(inverted > 0);

  // Every route's cost is the sum of its edges' costs: a successor half of each lanelet's
  // cost (its left bound, sampled), a lane change the fixed penalty.
  const auto lanelet_cost = [&](const RoutingGraph& gr, std::size_t v, RoutingCost::Kind kind) {
    const Lanelet& l = m->lanelets[gr.at(v).lanelet];
    if (kind == RoutingCost::Kind::kCenterline) return l.length;
    const double len = sampled_length(m->polyline(gr.left_bound(v)));
    return kind == RoutingCost::Kind::kDistance ? len : len / rules.speed_limit(*m, l);
  };
  std::size_t routes = 0, differ = 0;
  for (auto [gr, kind, change] : {std::tuple{&g, RoutingCost::Kind::kDistance, 10.0},
                                  std::tuple{&by_time, RoutingCost::Kind::kTravelTime, 5.0},
                                  std::tuple{&by_centerline, RoutingCost::Kind::kCenterline, 10.0}})
    for (std::size_t a = 0; a < gr->size(); ++a)
      for (std::size_t b = 0; b < gr->size(); ++b) {
        if (a == b) continue;
        const auto r = gr->shortest_path(a, b);
        if (!r) continue;
        ++routes;
        double sum = 0;
        for (std::size_t k = 0; k + 1 < r->steps.size(); ++k) {
          const auto v = *gr->vertex(m->lanelets[r->steps[k].vertex.lanelet].id, r->steps[k].vertex.inverted);
          const auto w = *gr->vertex(m->lanelets[r->steps[k + 1].vertex.lanelet].id, r->steps[k + 1].vertex.inverted);
          sum += r->steps[k].change_to_next == LaneChange::kNone ? (lanelet_cost(*gr, v, kind) + lanelet_cost(*gr, w, kind)) / 2 : change;
        }
        if (std::abs(r->cost - sum) > 1e-6 * std::max(1.0, sum)) {
          FAIL_CHECK("route " << gr->id(a) << " -> " << gr->id(b) << ": cost " << r->cost << ", edges " << sum);
          break;
        }
        if (kind == RoutingCost::Kind::kDistance) {
          const auto c = by_centerline.shortest_path(a, b);
          differ += !c || ids_of(*m, *c) != ids_of(*m, *r);
        }
      }
  CHECK(routes > 3 * 16000);  // every pair with a route, for each cost
  CHECK(differ > 0);          // the two lengths do pick different paths
}

namespace {
// A plain port of the centerline rule for the check below: every candidate in order of
// distance, every segment tested, no boxes.
double cr(const P2& o, const P2& a, const P2& b) { return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x); }
bool on(const P2& p, const P2& q, const P2& r) {
  return std::min(p.x, q.x) <= r.x && r.x <= std::max(p.x, q.x) && std::min(p.y, q.y) <= r.y && r.y <= std::max(p.y, q.y);
}
bool meet(const P2& a, const P2& b, const P2& c, const P2& d) {
  const double d1 = cr(c, d, a), d2 = cr(c, d, b), d3 = cr(a, b, c), d4 = cr(a, b, d);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) return true;
  return (d1 == 0 && on(c, d, a)) || (d2 == 0 && on(c, d, b)) || (d3 == 0 && on(a, b, c)) || (d4 == 0 && on(a, b, d));
}
bool eq(const P2& a, const P2& b) { return a.x == b.x && a.y == b.y; }
bool eq(const std::vector<P2>& a, const std::vector<P2>& b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](const P2& p, const P2& q) { return eq(p, q); });
}
P2 half(const P2& a, const P2& b) { return {(a.x + b.x) / 2, (a.y + b.y) / 2}; }
std::vector<P2> reference_centerline(const std::vector<P2>& L, const std::vector<P2>& R) {
  std::vector<P2> c;
  if (L.empty() || R.empty()) return c;
  const auto hits_bound = [&](const std::vector<P2>& b, const P2& s0, const P2& s1) {
    for (std::size_t k = 1; k < b.size(); ++k)
      if (meet(b[k - 1], b[k], s0, s1) && !eq(b[k - 1], s0)) return true;
    return false;
  };
  const auto crosses_own = [&](const std::vector<P2>& b, const P2& s0, const P2& s1) {  // except at s1
    for (std::size_t k = 1; k < b.size(); ++k)
      if (meet(b[k - 1], b[k], s0, s1) && !eq(b[k - 1], s1) && !eq(b[k], s1)) return true;
    return false;
  };
  const auto leaves = [&](const P2& l0, const P2& l1, const P2& s0, const P2& s1) { return meet(s0, s1, l0, l1) && cr(l0, l1, s1) > 0; };
  const auto find = [&](const std::vector<P2>& side, const std::vector<P2>& own, const std::vector<P2>& oth, std::size_t from,
                        const P2& other, const P2& last) -> std::optional<std::pair<std::size_t, double>> {
    std::vector<std::pair<double, std::size_t>> order;
    for (std::size_t k = from; k < side.size(); ++k)
      order.push_back({(side[k].x - other.x) * (side[k].x - other.x) + (side[k].y - other.y) * (side[k].y - other.y), k});
    std::sort(order.begin(), order.end());
    for (const auto& [d2, k] : order) {
      const P2 m = half(other, side[k]);
      if (hits_bound(L, last, m) || hits_bound(R, last, m) || leaves(R.front(), L.front(), last, m) || leaves(L.back(), R.back(), last, m))
        continue;
      if (crosses_own(own, other, side[k]) || crosses_own(oth, side[k], other)) continue;
      return std::pair{k, std::sqrt(d2) / 2};
    }
    return std::nullopt;
  };
  c.push_back(half(L[0], R[0]));
  std::size_t i = 0, j = 0;
  if (eq(L[0], R[0])) {
    if (L.size() < 2) return c;
    i = 1;
  }
  while (true) {
    const auto l = find(L, L, R, i + 1, R[j], c.back());
    const auto r = find(R, R, L, j + 1, L[i], c.back());
    if (l && (!r || l->second <= r->second)) i = l->first;
    else if (r) j = r->first;
    else break;
    c.push_back(half(L[i], R[j]));
  }
  if (!(i + 1 == L.size() && j + 1 == R.size())) c.push_back(half(L.back(), R.back()));
  return c;
}
}  // namespace

TEST_CASE("centerline: the same points as a plain port of the rule, on random bounds of 1 to 40 points") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  int compared = 0, skipped_points = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const std::size_t nl = 1 + trial % 40, nr = 1 + (trial * 7 + 3) % 40;
    const double len = 5 + 30 * u(rng), width = 2 + 3 * u(rng), wiggle = trial % 3 == 0 ? 1.5 : 0.2;
    const auto bound = [&](std::size_t n, double y) {
      std::vector<P2> b;
      for (std::size_t k = 0; k < n; ++k) {
        const double x = n == 1 ? len / 2 : len * (static_cast<double>(k) + 0.4 * (u(rng) - 0.5)) / static_cast<double>(n - 1);
        b.push_back({x, y + wiggle * (u(rng) - 0.5)});
      }
      return b;
    };
    const auto L = bound(nl, width), R = bound(nr, 0);
    const auto got = compute_centerline(L, R), want = reference_centerline(L, R);
    INFO("trial " << trial << ": " << nl << " / " << nr << " points");
    REQUIRE(got.size() == want.size());
    for (std::size_t k = 0; k < got.size(); ++k) {
      CHECK(got[k].x == want[k].x);
      CHECK(got[k].y == want[k].y);
    }
    skipped_points += got.size() < nl + nr - 1;
    ++compared;
  }
  CHECK(compared == 3000);
  CHECK(skipped_points > 100);  // the rule skips points, unlike a walk over every one
  // A closed start: the left side starts at its second point; its third is no usable next
  // point (the connection to (0, 0) runs along the left bound), so the right side moves.
  const auto closed = compute_centerline({{0, 0}, {0, 3}, {10, 3}}, {{0, 0}, {10, 0}});
  CHECK(eq(closed, {{0, 0}, {5, 1.5}, {10, 1.5}}));
  // A tie goes to the left: (4, 2) is as far from (1, 0) as (3, 0) from (0, 2), and the two
  // steps end at different centre points (2.5, 1) and (1.5, 1).
  const std::vector<P2> tie_left{{0, 2}, {4, 2}}, tie_right{{1, 0}, {3, 0}};
  const auto tie = compute_centerline(tie_left, tie_right);
  CHECK(eq(tie, {{0.5, 1}, {2.5, 1}, {3.5, 1}}));
  CHECK(eq(reference_centerline(tie_left, tie_right), tie));
}
