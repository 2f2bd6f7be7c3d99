// Maneuver traits and the resolver on the shipped maps (docs/maneuver.md). Urban map
// (configs/maps/urban_right.osm): street D runs east-west at y = 100 with 3 m lanes (the
// eastbound one centred on y = 98.5, kerb on its right, the westbound lane on its left), J2
// is the unmarked junction of D and C at (-20, 100), JA the arterial's priority junction
// with street A at (-100, 0). Town map: a crosswalk on the north arm at y = 24.
#include <catch2/catch.hpp>

#include <cmath>

#include "onestack/map/osm_loader.hpp"
#include "traits.hpp"

using namespace onestack;
using namespace onestack::maneuver;

namespace {

std::shared_ptr<map::LaneletMap> load(const char* name) {
  return map::load_osm_file(std::filesystem::path(ONESTACK_SOURCE_DIR) / "configs/maps" / name);
}
std::shared_ptr<map::LaneletMap> urban() {
  static auto m = load("urban_right.osm");
  return m;
}
std::shared_ptr<map::LaneletMap> town() {
  static auto m = load("town_right.osm");
  return m;
}

// A route from (x0, y0) heading yaw to (x1, y1), as mission control would send it.
msgs::Route route_between(const map::RoutingGraph& g, double x0, double y0, double yaw, double x1, double y1, double yaw1) {
  const auto a = map::nearest_lanelets(g, {x0, y0}, yaw), b = map::nearest_lanelets(g, {x1, y1}, yaw1);
  REQUIRE(!a.empty());
  REQUIRE(!b.empty());
  const auto path = g.shortest_path(a.front().vertex, b.front().vertex);
  REQUIRE(path);
  msgs::Route r;
  r.revision = 1;
  for (const auto& st : path->steps) {
    msgs::RouteSegment seg;
    seg.lanelet_id = g.map().lanelets[st.vertex.lanelet].id;
    seg.change_after = st.change_to_next == map::LaneChange::kToLeft    ? msgs::RouteSegment::Change::kLeft
                       : st.change_to_next == map::LaneChange::kToRight ? msgs::RouteSegment::Change::kRight
                                                                        : msgs::RouteSegment::Change::kNone;
    r.segments.push_back(seg);
  }
  r.has_goal = true;
  r.goal = {x1, y1};
  return r;
}

msgs::Object object(std::uint64_t id, msgs::ObjectClass c, double x, double y, double heading, double v, double length = 4.6,
                    double width = 1.8) {
  msgs::Object o;
  o.id = id;
  o.classification = c;
  o.position = {x, y, 0};
  o.extent = {length, width, 1.5};
  o.heading = heading;
  o.velocity = v;
  return o;
}

// The traits of the plugin, on a route, with the resolver: what the maneuver stage decides.
struct Stage {
  explicit Stage(std::shared_ptr<map::LaneletMap> m, const msgs::Route& r, TraitParams p = {})
      : map(std::move(m)), graph(*map, map::TrafficRules("de", map::Participant::kVehicle)), params(p), finder(p) {
    std::string error;
    REQUIRE(model.build(graph, r, {}, error));
    REQUIRE_FALSE(model.empty());
    for (const auto& n : trait_names()) traits.push_back(make_trait(n, p));
  }
  struct Decision {
    double left = 0, right = 0, speed = 0, stop = -1;
    Blocker blocker;
  };
  // One decision at time t with the ego at (x, y) driving v.
  Decision decide(double t, double x, double y, double v, const std::vector<msgs::Object>& objs) {
    list.objects = objs;
    Situation s;
    s.now = runtime::from_seconds(t);
    const auto c = model.project({x, y});
    s.ego.s = c.s, s.ego.d = c.d, s.ego.v = v;
    s.ego.front = 3.73, s.ego.rear = 0.9, s.ego.half_width = 0.945;  // the car (vehicles/cocar.yaml)
    s.route = &model;
    s.objects = &list;
    s.lookahead = 120;
    s.max_speed = 16.7;
    add_objects(s, list, 80, params.standing_speed);
    Decision d;
    d.blocker = finder.find(s);
    Ballot b;
    for (auto& t : traits) {
      b.begin(t->name());
      t->vote(s, d.blocker, b);
    }
    Resolution res[kQuantities];
    for (std::size_t k = 0; k < 2; ++k) res[k] = resolve(b.votes(static_cast<Quantity>(k)), 0);
    for (auto& t : traits) {
      b.begin(t->name());
      t->after_extension(s, d.blocker, std::max(0.0, res[0].value), std::max(0.0, res[1].value), b);
    }
    res[2] = resolve(b.votes(Quantity::kSpeed), s.max_speed);
    res[3] = resolve(b.votes(Quantity::kStop), s.lookahead);
    d.left = std::max(0.0, res[0].value), d.right = std::max(0.0, res[1].value), d.speed = res[2].value;
    d.stop = res[3].decided && res[3].value < s.lookahead - 1e-6 ? res[3].value : -1;
    ego_s = s.ego.s;
    return d;
  }
  // Decisions at 10 Hz from t0 to t1 (the stage's rate), the ego held where it is; the last.
  Decision hold(double t0, double t1, double x, double y, double v, const std::vector<msgs::Object>& objs) {
    Decision d;
    for (double t = t0; t <= t1 + 1e-9; t += 0.1) d = decide(t, x, y, v, objs);
    return d;
  }
  std::shared_ptr<map::LaneletMap> map;
  map::RoutingGraph graph;
  TraitParams params;
  RouteModel model;
  BlockerFinder finder;
  std::vector<std::unique_ptr<Trait>> traits;
  msgs::ObjectList list;
  double ego_s = 0;
};

constexpr auto kCar = msgs::ObjectClass::kCar;

}  // namespace

TEST_CASE("route model: street D's lanes, the oncoming lane beside ours, the kerb, and J2 without lights") {
  auto m = urban();
  map::RoutingGraph g(*m, map::TrafficRules("de", map::Participant::kVehicle));
  RouteModel model;
  std::string error;
  REQUIRE(model.build(g, route_between(g, -88, 98.5, 0, 40, 98.5, 0), {}, error));
  const auto c = model.project({-60, 98.5});
  const Sample& smp = model.at(c.s);
  CHECK(std::abs(c.d) < 0.05);
  CHECK(smp.left.edge == Approx(1.5).margin(0.05));
  CHECK(smp.right.edge == Approx(1.5).margin(0.05));
  CHECK(smp.left.room == Approx(3.0).margin(0.05));
  CHECK(smp.left.oncoming);
  CHECK_FALSE(smp.left.permitted);
  CHECK(smp.right.room == 0);
  CHECK(smp.limit == Approx(30 / 3.6).margin(0.01));
  // J2 (-20, 100): a junction entry without lights, the other arms' lanelets as conflicts.
  bool j2 = false;
  for (const auto& j : model.junctions())
    if (std::hypot(j.at.x + 28, j.at.y - 98.5) < 1.0) j2 = !j.others.empty() && j.our_role == 0;
  CHECK(j2);
  CHECK(model.stop_lines().empty());
}

TEST_CASE("a parked car in our lane: extend left just by what the footprint needs, and not while it may be queueing") {
  auto m = urban();
  map::RoutingGraph g(*m, map::TrafficRules("de", map::Participant::kVehicle));
  Stage st(m, route_between(g, -88, 98.5, 0, 40, 98.5, 0));
  // Half on the parking strip: its left side 0.2 m right of our lane's centre line.
  const auto parked = object(7, kCar, -60, 97.4, 0, 0);
  auto d = st.decide(0.0, -85, 98.5, 5, {parked});
  REQUIRE(d.blocker.found);
  CHECK_FALSE(d.blocker.parked);
  CHECK(d.left == 0);   // standing, but not yet for parked_after: it may be a queue
  CHECK(d.stop > 0);    // approaching: wait where a pass can still begin
  CHECK(st.ego_s + d.stop == Approx(st.model.project({-60 - 2.3, 98.5}).s - st.params.wait_gap).margin(0.1));
  d = st.hold(0.1, st.params.parked_after + 0.1, -80, 98.5, 5, {parked});
  REQUIRE(d.blocker.parked);
  // need = its left side (-0.2) + clearance 0.5 + the car's width 1.89 + margin 0.3 - the lane's half width 1.5
  CHECK(d.left == Approx(-0.2 + 0.5 + 1.89 + 0.3 - 1.5).margin(0.02));
  CHECK(d.right == 0);
  CHECK(d.stop == -1);
  // From beside it, perception sees less of it (narrower): the need does not shrink.
  const double need = d.left;
  auto narrow = parked;
  narrow.extent.y = 1.0, narrow.position.y = 97.0;
  d = st.decide(st.params.parked_after + 0.2, -75, 98.5, 5, {narrow});
  CHECK(d.left == Approx(need));
}

TEST_CASE("a queue is no parked car: a standing car with another one just ahead of it is not passed") {
  auto m = urban();
  map::RoutingGraph g(*m, map::TrafficRules("de", map::Participant::kVehicle));
  Stage st(m, route_between(g, -88, 98.5, 0, 40, 98.5, 0));
  const auto last = object(7, kCar, -60, 98.5, 0, 0), ahead = object(8, kCar, -53, 98.5, 0, 0);
  auto d = st.hold(0, 4, -80, 98.5, 0, {last, ahead});
  REQUIRE(d.blocker.found);
  CHECK(d.blocker.queue);
  CHECK_FALSE(d.blocker.parked);
  CHECK(d.left == 0);
  d = st.decide(4.1, -80, 98.5, 6, {last, ahead});  // approaching a queue: no wait far behind it
  CHECK(d.stop == -1);
  // Alone, the same car is parked after parked_after.
  Stage alone(m, route_between(g, -88, 98.5, 0, 40, 98.5, 0));
  d = alone.hold(0, 4, -80, 98.5, 0, {last});
  CHECK(d.blocker.parked);
}

TEST_CASE("oncoming traffic narrows the extension until the gap allows it, a pass under way keeps it") {
  auto m = urban();
  map::RoutingGraph g(*m, map::TrafficRules("de", map::Participant::kVehicle));
  Stage st(m, route_between(g, -88, 98.5, 0, 40, 98.5, 0));
  const auto parked = object(7, kCar, -60, 97.4, 0, 0);
  st.decide(0.0, -85, 98.5, 3, {parked});  // approaching: the wait begins
  // The ego waits behind it; a car comes the other way 40 m beyond it at 8 m/s.
  const auto oncoming = object(9, kCar, -20, 101.5, M_PI, 8);
  auto d = st.hold(0.1, 3.0, -82, 98.5, 0, {parked, oncoming});
  CHECK(d.left == 0);
  CHECK(d.stop > 0);  // and waits
  // The same car 150 m away: the pass (about 30 m from standstill) is done long before.
  const auto far = object(9, kCar, 90, 101.5, M_PI, 8);
  d = st.decide(3.1, -82, 98.5, 0, {parked, far});
  CHECK(d.left == Approx(d.blocker.need_left));
  CHECK(d.left > 0.9);
  // A car of ours going the same way in the oncoming lane is no oncoming traffic.
  d = st.decide(3.2, -82, 98.5, 0, {parked, object(10, kCar, -20, 101.5, 0, 8)});
  CHECK(d.left == Approx(d.blocker.need_left));
  CHECK(d.left > 0.9);
  // Once the ego is out in the oncoming lane beside the car, the pass is kept.
  d = st.decide(3.3, -63, 98.5 + 1.0, 4, {parked, oncoming});
  CHECK(d.left == Approx(d.blocker.need_left));
  CHECK(d.left > 0.9);
}

TEST_CASE("a cyclist is overtaken through the lane beside ours, not while a car comes up in it") {
  auto m = town();
  map::RoutingGraph g(*m, map::TrafficRules("de", map::Participant::kVehicle));
  // The avenue eastbound, outer lane (y = -5.25); the inner lane (y = -1.75) beside it our way.
  Stage st(m, route_between(g, -240, -5.25, 0, -40, -5.25, 0));
  const auto bike = object(2, msgs::ObjectClass::kBicycle, -180, -6.05, 0, 4.5, 1.8, 0.7);
  auto d = st.decide(0, -200, -5.25, 8, {bike, object(3, kCar, -230, -1.75, 0, 13)});
  REQUIRE(d.blocker.found);
  CHECK(d.blocker.clearance == Approx(1.5));
  CHECK(d.left == 0);  // the car behind would reach us during the pass
  d = st.decide(0.1, -200, -5.25, 8, {bike, object(3, kCar, -400, -1.75, 0, 13)});
  CHECK(d.left > 1.0);  // far behind: overtake
  d = st.decide(0.2, -200, -5.25, 8, {bike, object(3, kCar, -203, -1.75, 0, 8)});
  CHECK(d.left == 0);  // beside us
  // A cyclist as fast as the limit allows less overtake_speed_gain is followed.
  d = st.decide(1.5, -200, -5.25, 8, {object(2, msgs::ObjectClass::kBicycle, -180, -6.05, 0, 12.5, 1.8, 0.7)});  // (past blocker_hold)
  CHECK_FALSE(d.blocker.found);
}

TEST_CASE("no room beside the lane: no extension, the ego waits") {
  auto m = urban();
  map::RoutingGraph g(*m, map::TrafficRules("de", map::Participant::kVehicle));
  Stage st(m, route_between(g, -88, 98.5, 0, 40, 98.5, 0));
  // A van across our lane and most of the oncoming one: the road edge bounds the extension.
  const auto van = object(7, kCar, -60, 99.5, 0, 0, 6.0, 4.0);
  st.decide(0.0, -85, 98.5, 4, {van});
  const auto d = st.hold(0.1, 5.0, -84, 98.5, 4, {van});
  REQUIRE(d.blocker.parked);
  CHECK(d.blocker.need_left > d.blocker.room_left);
  CHECK(d.left == 0);
  CHECK(d.stop > 0);
}

TEST_CASE("right before left at J2: yield to a car from the right, not to one from the left") {
  auto m = urban();
  map::RoutingGraph g(*m, map::TrafficRules("de", map::Participant::kVehicle));
  // Northbound on street C through J2.
  Stage st(m, route_between(g, -18.5, 60, M_PI / 2, -18.5, 150, M_PI / 2));
  const double ego_y = 80;  // 12 m before J2's entry at y = 92
  // From the right: westbound on D, 15 m east of the junction, 8 m/s.
  auto d = st.decide(0, -18.5, ego_y, 6, {object(3, kCar, -5, 101.5, M_PI, 8)});
  REQUIRE(d.stop > 0);
  CHECK(st.ego_s + d.stop == Approx(st.model.project({-18.5, 92}).s).margin(1.0));
  // From the left: eastbound on D, as far away: it yields to us.
  d = st.decide(0.1, -18.5, ego_y, 6, {object(4, kCar, -35, 98.5, 0, 8)});
  CHECK(d.stop == -1);
  // From the right but standing (waiting itself): no deadlock.
  d = st.decide(0.2, -18.5, ego_y, 6, {object(5, kCar, -5, 101.5, M_PI, 0)});
  CHECK(d.stop == -1);
}

TEST_CASE("the map's right of way at JA: street A yields to the arterial, the arterial does not") {
  auto m = urban();
  map::RoutingGraph g(*m, map::TrafficRules("de", map::Participant::kVehicle));
  // Southbound on A, turning right into the arterial's outer westbound lane.
  Stage a(m, route_between(g, -101.5, 40, -M_PI / 2, -150, 5.25, M_PI));
  auto d = a.decide(0, -101.5, 30, 5, {object(3, kCar, -75, 5.25, M_PI, 12)});  // westbound on the arterial, coming
  CHECK(d.stop > 0);
  d = a.decide(0.1, -101.5, 30, 5, {object(3, kCar, -40, 5.25, M_PI, 12)});  // 48 m before JA: through after us
  CHECK(d.stop == -1);
  // On the arterial eastbound past JA, with a car waiting to come out of A: no stop.
  Stage e(m, route_between(g, -150, -1.75, 0, -50, -1.75, 0));
  d = e.decide(0, -130, -1.75, 12, {object(4, kCar, -101.5, 20, -M_PI / 2, 4)});
  CHECK(d.stop == -1);
}

TEST_CASE("a pedestrian on or at the crosswalk stops the ego before it, one walking away does not") {
  auto m = town();
  map::RoutingGraph g(*m, map::TrafficRules("de", map::Participant::kVehicle));
  // Northbound on the north arm across the crosswalk at y = 24.
  Stage st(m, route_between(g, 1.75, 8, M_PI / 2, 1.75, 80, M_PI / 2));
  REQUIRE(st.model.crosswalks().size() == 1);
  const auto walker = [](double x, double y, double heading, double v) {
    return object(1, msgs::ObjectClass::kPedestrian, x, y, heading, v, 0.5, 0.5);
  };
  auto d = st.decide(0, 1.75, 10, 6, {walker(0, 24, 0, 1.2)});  // on it, crossing eastwards
  REQUIRE(d.stop > 0);
  CHECK(st.ego_s + d.stop == Approx(st.model.crosswalks()[0].s0).margin(0.01));
  d = st.decide(0.1, 1.75, 10, 6, {walker(5, 24, 0, 1.2)});  // on it, past our lane, walking on away from it
  CHECK(d.stop == -1);
  d = st.decide(0.2, 1.75, 10, 6, {walker(-7, 24, 0, 1.2)});  // 1.5 m beside its end, coming
  CHECK(d.stop > 0);
  d = st.decide(0.3, 1.75, 10, 6, {walker(-9, 24, 0, 1.2)});  // 3.5 m beside it: beyond crosswalk_reach
  CHECK(d.stop == -1);
}

TEST_CASE("the speed is the lane's limit, and an unknown trait is refused with the known ones") {
  auto m = urban();
  map::RoutingGraph g(*m, map::TrafficRules("de", map::Participant::kVehicle));
  Stage st(m, route_between(g, -88, 98.5, 0, 40, 98.5, 0));
  const auto d = st.decide(0, -80, 98.5, 5, {});
  CHECK(d.speed == Approx(30 / 3.6).margin(0.01));
  CHECK(d.left == 0);
  CHECK(d.right == 0);
  CHECK(d.stop == -1);
  // Objects without a usable box are left out.
  auto huge = object(9, kCar, -70, 98.5, 0, 0);
  huge.extent.x = INFINITY;
  const auto n = st.decide(1, -80, 98.5, 5, {huge});
  CHECK_FALSE(n.blocker.found);
  CHECK_THROWS_WITH(make_trait("overtake_everything", {}), Catch::Contains("unknown trait 'overtake_everything'") &&
                                                             Catch::Contains("parked_vehicle"));
}
