// The lane-based predictor on the shipped town map (configs/maps/town_right.osm: a cross
// junction at the origin, lanes 3.5 m wide, right-hand traffic, a crosswalk on the north
// arm at y = 24).
#include <catch2/catch.hpp>

#include <cmath>

#include "lane_predictor.hpp"
#include "onestack/map/osm_loader.hpp"

using namespace onestack;
using namespace onestack::plugins::lane_prediction;

namespace {
std::shared_ptr<map::LaneletMap> town() {
  static auto m = map::load_osm_file(std::filesystem::path(ONESTACK_SOURCE_DIR) / "configs/maps/town_right.osm");
  return m;
}

msgs::Object object(std::uint64_t id, double x, double y, double heading, double v,
                    msgs::ObjectClass c = msgs::ObjectClass::kCar) {
  msgs::Object o;
  o.id = id;
  o.classification = c;
  o.position = {x, y, 0};
  o.extent = {4.5, 1.8, 1.5};
  o.heading = heading;
  o.velocity = v;
  return o;
}

std::vector<Hypothesis> predict_one(LanePredictor& p, const msgs::Object& o, double t = 0) {
  msgs::ObjectList l;
  l.objects.push_back(o);
  std::vector<std::vector<Hypothesis>> out;
  p.predict(l, t, out);
  REQUIRE(out.size() == 1);
  return out[0];
}

double total(const std::vector<Hypothesis>& hs) {
  double s = 0;
  for (const auto& h : hs) s += h.probability;
  return s;
}
}  // namespace

TEST_CASE("lane prediction: IDM reaches its desired speed without overshoot and stops behind a standing leader") {
  Params p;
  double v = 0, prev = 0;
  for (int k = 0; k < 600; ++k) {
    v += idm_accel(p, v, 10, INFINITY, 0) * 0.1;
    CHECK(v >= prev - 1e-12);  // monotone
    CHECK(v <= 10 + 1e-9);     // no overshoot
    prev = v;
  }
  CHECK(v == Approx(10).margin(0.1));
  // A standing leader 100 m ahead: the follower stops short of it, about s0 away.
  double s = 0, u = 10, min_gap = INFINITY;
  for (int k = 0; k < 600; ++k) {
    const double gap = 100 - s;
    u = std::max(0.0, u + idm_accel(p, u, 10, gap, u) * 0.1);
    s += u * 0.1;
    min_gap = std::min(min_gap, 100 - s);
  }
  CHECK(min_gap > 0.5 * p.idm_jam);
  CHECK(min_gap < 2 * p.idm_jam + 1);
  CHECK(u < 0.1);
}

TEST_CASE("lane prediction: a car beside its lane's centre converges onto it, without overshoot") {
  LanePredictor p;
  p.set_map(town().get(), "de");
  // Eastbound on the west arm, lane centre y = -1.75, the car 0.8 m left of it.
  const auto hs = predict_one(p, object(1, -100, -0.95, 0, 10));
  REQUIRE(!hs.empty());
  CHECK(total(hs) == Approx(1));
  const auto& h = hs.front();
  CHECK(std::string(h.model) == "lane");
  REQUIRE(h.points.size() == 21);  // 0 .. 5 s every 0.25 s
  CHECK(h.points.back().t == Approx(5));
  CHECK(h.points.back().y == Approx(-1.75).margin(0.15));
  for (const auto& pt : h.points) CHECK(pt.y >= -1.75 - 0.1);  // never swings past the centre
  CHECK(h.points.back().x == Approx(-50).margin(2));          // 10 m/s kept on a straight road
}

TEST_CASE("lane prediction: at a junction the routes become hypotheses, and a turning car is predicted turning") {
  LanePredictor p;
  p.set_map(town().get(), "de");
  // Westbound towards the junction (lane centre y = 1.75): straight, left and right all possible,
  // straight the likeliest without a yaw rate.
  const auto approach = predict_one(p, object(2, 25, 1.75, M_PI, 8));
  REQUIRE(approach.size() >= 2);
  CHECK(total(approach) == Approx(1));
  CHECK(approach.front().points.back().x < -5);  // the likeliest goes on west
  CHECK(approach.front().probability > 0.6);     // the turn prior: straight on before the junction

  // The same car seen turning left (a yaw rate of the left-turn lanelet): fed 10 Hz along the
  // turn's centre line, the left turn dominates within a second.
  map::RoutingGraph g(*town(), map::TrafficRules("de", map::Participant::kVehicle));
  auto m = map::nearest_lanelets(g, {15, 1.75}, M_PI, {.max_distance = 2, .heading_weight = 2, .max_results = 1});
  REQUIRE(m.size() == 1);
  std::optional<std::size_t> left;
  for (std::size_t n : g.following(m.front().vertex)) {
    auto c = town()->lanelets[g.at(n).lanelet].centerline;
    if (g.at(n).inverted) std::reverse(c.begin(), c.end());
    const double end = std::atan2(c.back().y - c[c.size() - 2].y, c.back().x - c[c.size() - 2].x);
    if (std::abs(std::remainder(end + M_PI / 2, 2 * M_PI)) < 0.3) left = n;  // ends heading south
  }
  REQUIRE(left);
  auto c = town()->lanelets[g.at(*left).lanelet].centerline;
  if (g.at(*left).inverted) std::reverse(c.begin(), c.end());
  const std::vector<double> s = map::arc_lengths(c);
  LanePredictor q;
  q.set_map(town().get(), "de");
  std::vector<Hypothesis> hs;
  const double v = 6;
  for (int k = 0; k <= 12 && k * 0.1 * v < s.back() * 0.6; ++k) {
    const double at = k * 0.1 * v;
    std::size_t i = 1;
    while (i + 1 < s.size() && s[i] < at) ++i;
    const double f = (at - s[i - 1]) / std::max(1e-9, s[i] - s[i - 1]);
    const double x = c[i - 1].x + f * (c[i].x - c[i - 1].x), y = c[i - 1].y + f * (c[i].y - c[i - 1].y);
    hs = predict_one(q, object(3, x, y, std::atan2(c[i].y - c[i - 1].y, c[i].x - c[i - 1].x), v), k * 0.1);
  }
  REQUIRE(!hs.empty());
  CHECK(q.filter(3)->state()(4) > 0.1);  // the filter found the yaw rate the list does not carry
  CHECK(hs.front().vertices.size() >= 1);
  CHECK(hs.front().vertices.front() == *left);
  CHECK(hs.front().probability > 0.8);
  CHECK(hs.front().points.back().y < -5);  // heading down the south arm
}

TEST_CASE("lane prediction: standing, off-map, not finite, and pedestrians at the crosswalk") {
  LanePredictor p;
  p.set_map(town().get(), "de");
  const auto standing = predict_one(p, object(4, -100, -1.75, 0, 0.1));
  REQUIRE(standing.size() == 1);
  CHECK(std::string(standing[0].model) == "standing");
  CHECK(standing[0].points.back().x == Approx(-100));

  // Far off the map: constant velocity, one hypothesis.
  const auto off = predict_one(p, object(5, 500, 500, M_PI / 2, 5));
  REQUIRE(off.size() == 1);
  CHECK(std::string(off[0].model) == "cv");
  CHECK(off[0].points.back().y == Approx(525).margin(0.01));

  auto bad = object(6, NAN, 0, 0, 5);
  CHECK(predict_one(p, bad).empty());

  // A pedestrian at the kerb of the north arm's crosswalk, walking across: crossing is likelier.
  const auto walker = predict_one(p, object(7, -6, 24, 0, 1.0, msgs::ObjectClass::kPedestrian));
  REQUIRE(walker.size() == 2);
  CHECK(std::string(walker[0].model) == "crosswalk");
  CHECK(walker[0].probability > walker[1].probability);
  CHECK(total(walker) == Approx(1));
  CHECK(walker[0].points.back().x > -2);  // 5 s at 1.2 m/s along the crosswalk
  // Without a map every object falls back.
  LanePredictor none;
  const auto cv = predict_one(none, object(8, -100, -1.75, 0, 10));
  REQUIRE(cv.size() == 1);
  CHECK(std::string(cv[0].model) == "cv");
}

TEST_CASE("lane prediction: the filter estimates acceleration, and a braking car off the map is predicted braking") {
  LanePredictor p;  // no map: the fallback uses the filtered acceleration
  std::vector<Hypothesis> hs;
  for (int k = 0; k <= 20; ++k) {
    const double t = k * 0.1, v = 10 - 3 * t;
    hs = predict_one(p, object(9, 10 * t - 1.5 * t * t, 0, 0, v), t);
  }
  CHECK(p.filter(9)->state()(5) == Approx(-3).margin(0.8));
  REQUIRE(hs.size() == 1);
  CHECK(std::string(hs[0].model) == "ca");
  // From 4 m/s at -3 m/s^2: standing after about 1.3 s, about 2.7 m on.
  CHECK(hs[0].points.back().velocity == Approx(0).margin(1e-9));
  CHECK(hs[0].points.back().x - hs[0].points.front().x < 4.5);
}

TEST_CASE("lane prediction: a follower is predicted behind its slower leader, never into it") {
  LanePredictor p;
  p.set_map(town().get(), "de");
  msgs::ObjectList l;
  l.objects.push_back(object(10, -120, -1.75, 0, 12));  // follower, 12 m/s
  l.objects.push_back(object(11, -95, -1.75, 0, 5));    // leader 25 m ahead (20.5 m gap), 5 m/s
  std::vector<std::vector<Hypothesis>> out;
  p.predict(l, 0, out);
  REQUIRE(out.size() == 2);
  REQUIRE(!out[0].empty());
  const auto& f = out[0].front().points;
  double min_gap = INFINITY;
  for (const auto& q : f) min_gap = std::min(min_gap, (-95 + 5 * q.t) - q.x - 4.5);  // the leader at 5 m/s
  CHECK(min_gap > 1.0);                   // never into it
  CHECK(f.back().velocity < 8);           // slowed down towards the leader's speed
  // Alone, the same car keeps its 12 m/s.
  const auto alone = predict_one(p, object(12, -120, -1.75, 0, 12));
  CHECK(alone.front().points.back().velocity == Approx(12).margin(0.3));
}

TEST_CASE("lane prediction: bad measurements neither hang nor poison the state") {
  LanePredictor p;
  p.set_map(town().get(), "de");
  // Absurd speed: held to 70 m/s, predicted in bounded time.
  const auto fast = predict_one(p, object(20, -100, -1.75, 0, 1e12));
  REQUIRE(!fast.empty());
  for (const auto& h : fast)
    for (const auto& q : h.points) CHECK((std::isfinite(q.x) && std::isfinite(q.y) && q.velocity <= 70 + 1e-9));
  // A heading or speed that is not finite: the object stays where it is.
  auto nan_heading = object(21, -100, -1.75, NAN, 10);
  const auto stay = predict_one(p, nan_heading);
  REQUIRE(stay.size() == 1);
  CHECK(std::string(stay[0].model) == "standing");
  CHECK(stay[0].points.back().x == Approx(-100));
  // An id reused 20 m away within the timeout: a fresh state, not a blend.
  predict_one(p, object(22, -100, -1.75, 0, 10), 0.0);
  predict_one(p, object(22, -80, 5.25, M_PI, 3), 0.1);
  CHECK(p.filter(22)->state()(0) == Approx(-80));
  CHECK(p.filter(22)->state()(3) == Approx(3));
  // The same stamp twice is fused once: the state does not move.
  const double x_before = p.filter(22)->state()(0);
  predict_one(p, object(22, -79, 5.25, M_PI, 3), 0.1);
  CHECK(p.filter(22)->state()(0) == x_before);
  // A pedestrian past the crosswalk's far end, walking on: no crossing hypothesis.
  const auto beyond = predict_one(p, object(23, 8, 24, 0, 1.0, msgs::ObjectClass::kPedestrian));
  REQUIRE(beyond.size() == 1);
  CHECK(std::string(beyond[0].model) == "cv");
}
