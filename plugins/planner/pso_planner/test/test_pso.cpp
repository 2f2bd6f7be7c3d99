// The PSO planner's core: rollout, constraints, the optimiser, the pre-planner, the cost
// terms on small scenes, determinism across thread counts, the fallback, Curvepoints.
#include <catch2/catch.hpp>

#include <atomic>
#include <cmath>
#include <random>

#include "planner.hpp"
#include "to_curvepoints.hpp"

using namespace onestack;
using namespace onestack::pso;

namespace {

Limits car_limits() {
  Limits l;
  l.v_max = 16.7, l.a_max = 1.5, l.d_max = 3.0, l.jerk_max = 2.0, l.kappa_max = 0.2, l.kappa_rate_max = 0.15, l.a_lat_max = 2.5;
  return l;
}

// A straight road along +x from x = -10 to 250, free width `left` / `right` of the centre
// line, limit `limit`.
Scene straight_scene(double left, double right, double limit, double stop_s = INFINITY) {
  Scene s;
  std::vector<msgs::Point2> line;
  std::vector<double> ss, lim;
  for (int i = 0; i <= 26; ++i) line.push_back({-10.0 + 10 * i, 0}), ss.push_back(10.0 * i), lim.push_back(limit);
  s.reference.build(line, ss, lim, 0, 260, 0.5);
  std::vector<msgs::Point2> l, r;
  for (int i = 0; i <= 26; ++i) l.push_back({-10.0 + 10 * i, left}), r.push_back({-10.0 + 10 * i, -right});
  REQUIRE(s.reference.set_area(l, r, 0));
  s.reference.set_speed(limit, 2.0, 2.0, stop_s);
  s.has_stop = std::isfinite(stop_s), s.stop_s = stop_s;
  s.ego.to_centre = 1.35, s.ego.half_length = 2.3, s.ego.half_width = 0.95, s.ego.radius = std::hypot(2.3, 0.95);
  s.start_station = s.reference.project_global(0, 0).station;
  return s;
}

PlannerParams car_params(std::size_t threads = 1) {
  PlannerParams p;
  p.limits = car_limits();
  p.threads = threads;
  return p;
}

// The shipped terms and weights (the plugin's defaults).
void add_default_terms(Planner& pl, double d_max) {
  for (auto& t : standard_terms(TermWeights{}, 0.95)) pl.add_term(std::move(t));
}

// A standing box at (x, y) with the scene's steps.
void add_box(Scene& s, double x, double y, double length, double width, std::size_t steps, double vx = 0) {
  ObstacleTrack o;
  for (std::size_t i = 0; i <= steps; ++i) o.centre.push_back({x + vx * 0.1 * static_cast<double>(i), y}), o.heading.push_back(0);
  o.half_length = length / 2, o.half_width = width / 2, o.radius = std::hypot(o.half_length, o.half_width);
  s.obstacles.push_back(o);
  s.obstacle_count = s.obstacles.size();
  s.project_objects();
}

}  // namespace

TEST_CASE("rollout: zero offset and constant speed is a straight line at that speed") {
  ControlSpace cs;
  const Scene s = straight_scene(1.75, 1.75, 10);
  std::vector<double> x(cs.dims(), 0.0);
  for (std::size_t k = 0; k < cs.knots; ++k) x[cs.knots + k] = 5.0;
  std::vector<PoseSample> poses;
  std::vector<Frenet> fr;
  rollout(cs, car_limits(), s.reference, s.start_station, StartState{0, 0, 0, 5.0, 0, 0}, x.data(), poses, fr);
  REQUIRE(poses.size() == cs.steps() + 1);
  CHECK(poses.back().x == Approx(5.0 * cs.horizon).margin(1e-9));
  CHECK(poses.back().y == Approx(0).margin(1e-12));
  for (const auto& p : poses) CHECK(p.v == Approx(5.0));
}

TEST_CASE("rollout: the vehicle step at constant curvature is a circle of radius 1/kappa") {
  Limits lim = car_limits();
  const double kappa = 0.05, v = 5.0;  // 30 m driven on a 20 m radius
  PoseSample p = PoseSample::at(0, 0, 0, kappa, v, 0);
  for (int i = 0; i < 60; ++i) {
    step_pose(p, lim, 0.1, kappa, v, 0, 0.6);
    CHECK(std::hypot(p.x, p.y - 1 / kappa) == Approx(1 / kappa).margin(0.01));
  }
  CHECK(p.s == Approx(30.0));
}

TEST_CASE("rollout: a lateral offset knot moves the vehicle onto the offset line of a curved reference") {
  // A 40 m radius left curve; the particle asks for 1.5 m left of it.
  Scene s;
  std::vector<msgs::Point2> line;
  std::vector<double> ss, lim;
  for (int i = 0; i <= 120; ++i) {
    const double a = i * 0.02;
    line.push_back({40 * std::sin(a), 40 - 40 * std::cos(a)}), ss.push_back(40 * a), lim.push_back(10);
  }
  s.reference.build(line, ss, lim, 0, 96, 0.5);
  ControlSpace cs;
  std::vector<double> x(cs.dims(), 1.5);
  for (std::size_t k = 0; k < cs.knots; ++k) x[cs.knots + k] = 6.0;
  std::vector<PoseSample> poses;
  std::vector<Frenet> fr;
  rollout(cs, car_limits(), s.reference, 0, StartState{0, 0, 0, 6.0, 0, 0}, x.data(), poses, fr, false);
  for (std::size_t i = poses.size() / 2; i < poses.size(); ++i) CHECK(fr[i].d == Approx(1.5).margin(0.15));
  CHECK(fr.back().s > 40);
}

TEST_CASE("rollout: every rollout of random particles keeps the internal limits") {
  ControlSpace cs;
  const Limits lim = car_limits();
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> k(-0.4, 0.4), v(-5, 25), v0(0, 16.7);
  std::uniform_real_distribution<double> d(-6, 6);
  const Scene sc = straight_scene(5, 5, 16.7);
  std::vector<PoseSample> poses;
  std::vector<Frenet> fr;
  std::vector<double> x(cs.dims());
  int checked = 0;
  for (int n = 0; n < 10000; ++n) {
    for (std::size_t q = 0; q < cs.knots; ++q) x[q] = d(rng), x[cs.knots + q] = v(rng);
    // Any start: speed and curvature anywhere, even beyond the limits.
    std::uniform_real_distribution<double> acc(-6, 1.5);  // braking harder than the plan may (a guard), accelerating within it
    const StartState s{0, d(rng) / 3, k(rng), v0(rng), acc(rng), k(rng)};
    rollout(cs, lim, sc.reference, sc.start_station, s, x.data(), poses, fr);
    {  // the first pose is the start within the limits
      const auto& a = poses[0];
      if (!(std::abs(a.kappa) <= lim.kappa_limit(a.v) + 1e-12 && a.v >= 0 && a.v <= lim.v_max)) FAIL("start pose outside the limits");
    }
    for (std::size_t i = 1; i < poses.size(); ++i) {
      const auto& a = poses[i - 1];
      const auto& b = poses[i];
      // an acceleration outside the limits (a start braking harder) only returns towards them
      const bool ok = b.v >= 0 && b.v <= lim.v_max + 1e-9 && b.a <= std::max(lim.a_max, a.a) + 1e-9 &&
                      b.a >= std::min(-lim.d_max, a.a) - 1e-9 &&
                      // the step that lands on v_max or standstill ends the acceleration at once (as a
                      // stopping vehicle's deceleration does); every other step keeps the jerk
                      (b.v == 0 || b.v == lim.v_max || std::abs(b.a - a.a) <= lim.jerk_max * cs.dt + 1e-9) &&
                      std::abs(b.kappa - a.kappa) <= lim.kappa_rate_max * cs.dt + 1e-9 &&
                      std::abs(b.kappa) <= lim.kappa_limit(std::max(a.v, b.v)) + 1e-9;
      if (!ok) FAIL("pose " << i << " of particle " << n << " breaks a limit: v " << a.v << " -> " << b.v << " a " << a.a << " -> " << b.a << " kappa " << a.kappa << " -> " << b.kappa);
      ++checked;
    }
    // Written back: the knots are what the rollout reached.
    CHECK(x[2 * cs.knots - 1] == Approx(poses.back().v));
    CHECK(x[cs.knots - 1] == Approx(fr.back().d));
  }
  CHECK(checked == 10000 * static_cast<int>(cs.steps()));
}

TEST_CASE("bounds: offsets within the widest free width, speeds within what the limits reach") {
  Planner pl(car_params());
  const auto& cs = pl.params().space;
  const Limits lim = car_limits();
  std::vector<double> lo, hi;
  for (double v : {0.0, 3.0, 16.7}) {
    pl.bounds(StartState{0, 0, 0, v, 0, 0}, straight_scene(5.25, 1.75, 10), lo, hi);
    for (std::size_t k = 0; k < cs.knots; ++k) {
      CHECK(lo[k] == Approx(-(1.75 - 0.95)));
      CHECK(hi[k] == Approx(5.25 - 0.95));
      const double t = cs.knot_time(k);
      CHECK(lo[cs.knots + k] == Approx(std::max(0.0, v - lim.d_max * t)));
      CHECK(hi[cs.knots + k] == Approx(std::min(lim.v_max, v + lim.a_max * t)));
    }
  }
}

TEST_CASE("WorkPool: every index runs exactly once, round after round of changing sizes") {
  WorkPool pool(3);
  std::vector<std::atomic<int>> hits(200);
  for (int round = 0; round < 3000; ++round) {
    const std::size_t n = std::size_t{21} + static_cast<std::size_t>(round % 3) * 70;
    for (auto& h : hits) h.store(0);
    auto f = [&](std::size_t i) { hits[i].fetch_add(1); };
    pool.run(n, f);
    for (std::size_t i = 0; i < hits.size(); ++i)
      if (hits[i].load() != (i < n ? 1 : 0)) FAIL("round " << round << " index " << i << " ran " << hits[i].load() << " times");
  }
}

TEST_CASE("plan: objects and predictions that are not finite are skipped, the plan stays feasible") {
  Planner pl(car_params());
  add_default_terms(pl, 3.0);
  Scene s = straight_scene(1.75, 1.75, 10.0);
  msgs::ObjectList list;
  msgs::Object o;
  o.position = {30, 0, 0}, o.extent = {4.5, 1.8, 1.5};
  msgs::PredictedTrajectory bad;
  bad.probability = NAN;
  bad.points = {{0, 30, 0, 0, 0}, {1, 30, 0, 0, 0}};
  msgs::PredictedTrajectory nanpoint;
  nanpoint.probability = 0.5;
  nanpoint.points = {{0, 30, 0, 0, 0}, {1, NAN, 0, 0, 0}};
  o.predictions = {bad, nanpoint};
  list.objects.push_back(o);  // both hypotheses skipped: the object stands still at 30 m
  msgs::Object inf = o;
  inf.extent.x = INFINITY;
  list.objects.push_back(inf);  // skipped
  msgs::Object nan = o;
  nan.position.x = NAN;
  list.objects.push_back(nan);  // skipped
  s.set_objects(&list, 0, pl.params().space.steps(), pl.params().space.dt, 0.05);
  s.project_objects();
  REQUIRE(s.obstacle_count == 1);
  CHECK(s.obstacles[0].probability == 1.0);  // the constant-velocity stand-in, not the NaN hypothesis
  const auto& r = pl.plan(StartState{0, 0, 0, 8.0, 0, 0}, s, nullptr, 1);
  CHECK(r.feasible);
  CHECK(std::isfinite(r.cost));
  for (const auto& p : r.poses) CHECK(p.x + 1.35 + 2.3 < 30 - 2.25);  // stops for the standing one
}

TEST_CASE("swarm: converges on the sphere and Rosenbrock functions in 10-D, g never worse") {
  WorkPool pool(2);
  Swarm sw;
  SwarmParams p;
  p.particles = 40, p.iterations = 400, p.stagnation = 0, p.seed = 3;
  std::vector<double> lo(10, -5.0), hi(10, 5.0);
  const auto run = [&](auto f, double tolerance) {
    sw.reset(p.particles, 10);
    for (std::size_t i = 0; i < p.particles; ++i)
      for (std::size_t d = 0; d < 10; ++d) sw.position(i)[d] = -5 + 10 * uniform(key(9, 0, i, 0, d));
    auto eval = [&](std::size_t, double* x) { return f(x); };
    auto none = [](std::size_t) {};
    sw.run(p, lo.data(), hi.data(), 0, pool, eval, none);
    CHECK(sw.best_cost() < tolerance);
    for (std::size_t i = 1; i < sw.history().size(); ++i) CHECK(sw.history()[i] <= sw.history()[i - 1]);
  };
  run([](const double* x) { double s = 0; for (int d = 0; d < 10; ++d) s += x[d] * x[d]; return s; }, 1e-6);
  p.iterations = 3000;
  run([](const double* x) {
    double s = 0;
    for (int d = 0; d < 9; ++d) s += 100 * std::pow(x[d + 1] - x[d] * x[d], 2) + std::pow(1 - x[d], 2);
    return s;
  }, 4.0);  // the 10-D valley's floor (the second minimum near x0 = -1 is at 3.99)
}

TEST_CASE("pre-planner: a lane with a central obstacle seeds pass-left, pass-right and braking") {
  Planner pl(car_params());
  add_default_terms(pl, 3.0);
  Scene s = straight_scene(5.0, 5.0, 10.0);
  add_box(s, 40, 0, 4.5, 1.8, pl.params().space.steps());
  const StartState start{0, 0, 0, 8.0, 0, 0};
  const auto seeds = pl.tree_seeds(start, s);
  bool left = false, right = false, stop = false;
  std::vector<PoseSample> poses;
  std::vector<Frenet> fr;
  for (auto knots : seeds) {
    rollout(pl.params().space, pl.params().limits, s.reference, s.start_station, start, knots.data(), poses, fr, false);
    const Frenet f = fr.back();
    left = left || f.d > 1.0;
    right = right || f.d < -1.0;
    stop = stop || poses.back().v < start.v - 1.5;
  }
  CHECK(left);
  CHECK(right);
  CHECK(stop);
}

TEST_CASE("plan: an empty straight road is driven on the centre at the reference speed") {
  Planner pl(car_params());
  add_default_terms(pl, 3.0);
  const Scene s = straight_scene(1.75, 1.75, 10.0);
  const auto& r = pl.plan(StartState{0, 0, 0, 10.0, 0, 0}, s, nullptr, 1);
  REQUIRE(r.feasible);
  CHECK_FALSE(r.fallback);
  for (const auto& p : r.poses) {
    CHECK(std::abs(p.y) < 0.1);
    CHECK(p.v <= 10.0 + 1e-6);
  }
  CHECK(r.poses.back().v > 9.5);
}

TEST_CASE("plan: passes a parked car with the margin when the area allows, stops when it does not") {
  SECTION("room on the left: passes") {
    Planner pl(car_params());
    add_default_terms(pl, 3.0);
    Scene s = straight_scene(5.25, 1.75, 8.0);
    add_box(s, 30, 0, 4.5, 1.8, pl.params().space.steps());
    const auto& r = pl.plan(StartState{0, 0, 0, 8.0, 0, 0}, s, nullptr, 1);
    REQUIRE(r.feasible);
    CHECK(r.poses.back().x > 40);  // beyond the car
    double closest = INFINITY;
    for (const auto& p : r.poses)
      closest = std::min(closest, box_distance({p.x + 1.35 * std::cos(p.heading), p.y + 1.35 * std::sin(p.heading)}, p.heading,
                                               2.3, 0.95, {30, 0}, 0, 2.25, 0.9));
    CHECK(closest >= 0.3);
  }
  SECTION("no room: stops behind it") {
    Planner pl(car_params());
    add_default_terms(pl, 3.0);
    Scene s = straight_scene(1.75, 1.75, 8.0);
    add_box(s, 30, 0, 4.5, 1.8, pl.params().space.steps());
    const auto& r = pl.plan(StartState{0, 0, 0, 8.0, 0, 0}, s, nullptr, 1);
    REQUIRE(r.feasible);
    for (const auto& p : r.poses) CHECK(p.x + 1.35 + 2.3 < 30 - 2.25 - 4.0 + 0.5);  // about the standstill gap, or more
    CHECK(r.poses.back().x + 1.35 + 2.3 > 30 - 2.25 - 4.0 - 3.0);                 // and not far short of it
    CHECK(r.poses.back().v < 1.0);
  }
}

TEST_CASE("plan: stops before a required stop, and follows a slower lead at a gap") {
  SECTION("stop line 25 m ahead") {  // the reference starts 10 m behind the vehicle
    Planner pl(car_params());
    add_default_terms(pl, 3.0);
    const Scene s = straight_scene(1.75, 1.75, 10.0, 35.0);
    const auto& r = pl.plan(StartState{0, 0, 0, 8.0, 0, 0}, s, nullptr, 1);
    REQUIRE(r.feasible);
    for (const auto& p : r.poses) CHECK(p.x <= 25.0 + 1e-6);
    CHECK(r.poses.back().v < 0.5);
    CHECK(r.poses.back().x > 22.0);  // not stopping far short either
  }
  SECTION("lead at 5 m/s, 25 m ahead") {
    Planner pl(car_params());
    add_default_terms(pl, 3.0);
    Scene s = straight_scene(1.75, 1.75, 10.0);
    add_box(s, 25, 0, 4.5, 1.8, pl.params().space.steps(), 5.0);
    const auto& r = pl.plan(StartState{0, 0, 0, 8.0, 0, 0}, s, nullptr, 1);
    REQUIRE(r.feasible);
    for (const auto& p : r.poses) {  // the gap stays above the standstill gap, and closes to less than the time gap
      const double gap = 25 + 5.0 * p.t - 2.25 - (p.x + 1.35 + 2.3);
      CHECK(gap > 4.0);
    }
    const auto& last = r.poses.back();
    CHECK(std::abs(last.v - 5.0) < 2.5);  // slowed towards the lead's speed
  }
}

TEST_CASE("plan: the same scene gives the same plan on 1 and 4 threads") {
  const auto run = [](std::size_t threads) {
    Planner pl(car_params(threads));
    add_default_terms(pl, 3.0);
    Scene s = straight_scene(5.25, 1.75, 10.0);
    add_box(s, 30, 0, 4.5, 1.8, pl.params().space.steps());
    add_box(s, 80, 3.5, 4.5, 1.8, pl.params().space.steps(), -8.0);
    return pl.plan(StartState{0, 0.2, 0.02, 9.0, 0.3, 0.01}, s, nullptr, 42);
  };
  const Result a = run(1), b = run(4);
  REQUIRE(a.knots.size() == b.knots.size());
  for (std::size_t d = 0; d < a.knots.size(); ++d) CHECK(a.knots[d] == b.knots[d]);
  CHECK(a.cost == b.cost);
  CHECK(a.iterations == b.iterations);
}

TEST_CASE("plan: with no feasible particle it brakes along the best path") {
  Planner pl(car_params());
  add_default_terms(pl, 3.0);
  Scene s = straight_scene(1.75, 1.75, 10.0);
  // Something moves along with the vehicle, overlapping its front: every rollout collides.
  const std::size_t steps = pl.params().space.steps();
  ObstacleTrack o;
  for (std::size_t i = 0; i <= steps; ++i) o.centre.push_back({4.0, 0}), o.heading.push_back(0);
  o.half_length = 1, o.half_width = 1, o.radius = std::sqrt(2.0);
  s.obstacles.push_back(o), s.obstacle_count = 1;
  s.project_objects();
  const auto& r = pl.plan(StartState{0, 0, 0, 6.0, 0, 0}, s, nullptr, 1);
  CHECK_FALSE(r.feasible);
  CHECK(r.fallback);
  for (std::size_t i = 1; i < r.poses.size(); ++i) CHECK(r.poses[i].v <= r.poses[i - 1].v + 1e-9);
  CHECK(r.poses.back().v == 0);
}

TEST_CASE("plan: a deadline stops the loop early") {
  PlannerParams p = car_params();
  p.swarm.iterations = 100000, p.swarm.stagnation = 0, p.deadline = 0.02;
  Planner pl(p);
  add_default_terms(pl, 3.0);
  const Scene s = straight_scene(1.75, 1.75, 10.0);
  const auto& r = pl.plan(StartState{0, 0, 0, 5.0, 0, 0}, s, nullptr, 1);
  CHECK(r.deadline_hit);
  CHECK(r.iterations < 100000);
}

TEST_CASE("shift_knots: the previous plan seen from a later start") {
  ControlSpace cs;  // knots every 1 s
  std::vector<double> k(cs.dims()), out;
  for (std::size_t i = 0; i < cs.knots; ++i) k[i] = 0.01 * static_cast<double>(i + 1), k[cs.knots + i] = static_cast<double>(i + 1);
  Planner::shift_knots(cs, k, 0.0, 0.0, 0.5, out);
  CHECK(out[0] == Approx(0.015));           // the offset at t = 1.5 s
  CHECK(out[cs.knots] == Approx(1.5));      // v at 1.5 s
  CHECK(out[cs.knots - 1] == Approx(0.08)); // held past the horizon
}

TEST_CASE("to_curvepoints: equidistant points with one history point, and a tail when stopping") {
  ControlSpace cs;
  const Scene s = straight_scene(5, 5, 10);
  std::vector<double> x(cs.dims(), 1.0);
  for (std::size_t k = 0; k < cs.knots; ++k) x[cs.knots + k] = k < 3 ? 4.0 - 2.0 * static_cast<double>(k) : 0.0;
  std::vector<PoseSample> poses;
  std::vector<Frenet> fr;
  rollout(cs, car_limits(), s.reference, s.start_station, StartState{0, 0, 0, 6.0, 0, 0.02}, x.data(), poses, fr, false);
  msgs::Curvepoints cp;
  to_curvepoints(poses, 0.5, cp);
  CHECK(cp.contract_violation() == "");
  CHECK(cp.car_index == 1);
  CHECK(cp.points[1].x == Approx(0.0));
  CHECK(cp.points[cp.num_valid - 1].velocity == 0);
  CHECK(cp.points[0].x == Approx(-0.5));
  msgs::Curvepoints still;
  to_curvepoints(std::vector<PoseSample>(5), 0.5, still);
  CHECK(still.num_valid >= 4);
  CHECK(still.contract_violation() == "");
}


TEST_CASE("box_distance: apart, touching and overlapping boxes") {
  CHECK(box_distance({0, 0}, 0, 1, 1, {5, 0}, 0, 1, 1) == Approx(3.0));
  CHECK(box_distance({0, 0}, 0, 1, 1, {2, 0}, 0, 1, 1) == Approx(0.0).margin(1e-12));
  CHECK(box_distance({0, 0}, 0, 1, 1, {1, 1}, 0.5, 1, 1) == 0.0);
  CHECK(box_distance({0, 0}, 0, 1, 1, {0, 4}, M_PI / 4, 1, 1) == Approx(3.0 - std::sqrt(2.0)));
}

TEST_CASE("costmap: a lethal cell inside the area blocks, one at the kerb does not") {
  Planner pl(car_params());
  add_default_terms(pl, 3.0);
  Scene s = straight_scene(1.75, 1.75, 8.0);
  msgs::OccupancyGrid g;
  g.resolution = 0.2, g.width = 1000, g.height = 100;
  g.origin.position = {-20, -10, 0};
  g.cells.assign(static_cast<std::size_t>(g.width) * g.height, msgs::OccupancyGrid::kFree);
  const auto mark = [&](double x, double y) {
    g.cells[static_cast<std::size_t>((y + 10) / 0.2) * g.width + static_cast<std::size_t>((x + 20) / 0.2)] = msgs::OccupancyGrid::kLethal;
  };
  SECTION("a kerb along the area's edge: driven past at speed") {
    for (double x = 0; x < 200; x += 0.2) mark(x, 1.72), mark(x, -1.72);
    s.set_costmap(&g, 0.4);
    REQUIRE(s.lethal_d.empty());  // the kerb is the area's, not an obstacle
    const auto& r = pl.plan(StartState{0, 0, 0, 8.0, 0, 0}, s, nullptr, 1);
    REQUIRE(r.feasible);
    CHECK(r.poses.back().v > 7.5);
  }
  SECTION("a block across the lane 30 m ahead: stops before it") {
    for (double y = -1.2; y <= 1.2; y += 0.2) mark(30, y);
    s.set_costmap(&g, 0.4);
    REQUIRE(s.lethal_d.size() > 5);
    const auto& r = pl.plan(StartState{0, 0, 0, 8.0, 0, 0}, s, nullptr, 1);
    REQUIRE(r.feasible);
    for (const auto& p : r.poses) CHECK(p.x + 1.35 + 2.3 < 30 - 0.3);
    CHECK(r.poses.back().v < 1.0);
  }
}

TEST_CASE("terms: a required stop is hard while it can be made, the clearance hard unless the object is behind") {
  const Scene base = straight_scene(5, 5, 10.0, 30.0);  // stop at x = 20
  ControlSpace cs;
  std::vector<double> x(cs.dims(), 0.0);
  for (std::size_t k = 0; k < cs.knots; ++k) x[cs.knots + k] = 8.0;  // 8 m/s straight on: 64 m
  std::vector<PoseSample> poses;
  std::vector<Frenet> fr;
  rollout(cs, car_limits(), base.reference, base.start_station, StartState{0, 0, 0, 8.0, 0, 0}, x.data(), poses, fr, false);
  const Evaluated e{poses, fr, cs.dt};
  SECTION("stop") {
    Scene s = base;
    StopTerm stop(1.0);
    s.can_stop = true;
    CHECK(stop.evaluate(e, s).hard > 40);
    s.can_stop = false;  // too late to stop: the overshoot only costs
    CHECK(stop.evaluate(e, s).hard == 0);
    CHECK(stop.evaluate(e, s).soft > 40);
    CHECK(braking_distance(StartState{0, 0, 0, 8.0, 0, 0}, car_limits()) > 8.0 * 8.0 / (2 * 3.0));  // the jerk adds to v²/2d
  }
  SECTION("clearance") {
    ClearanceTerm c(1.0, ClearanceParams{});
    Scene s = base;
    add_box(s, 30, 0, 4.5, 1.8, cs.steps());  // standing ahead: driven into
    CHECK(c.evaluate(e, s).hard > 0);
    Scene side = base;
    ObstacleTrack o;  // crossing from the left at 3 m/s into the car's side: at t = 3.6 s it is beside the body's centre
    for (std::size_t i = 0; i <= cs.steps(); ++i) {
      const double t = 0.1 * static_cast<double>(i);
      o.centre.push_back({30.0, 14.24 - 3.0 * t}), o.heading.push_back(-M_PI / 2);
    }
    o.half_length = 2.25, o.half_width = 0.9, o.radius = std::hypot(2.25, 0.9);
    side.obstacles.push_back(o), side.obstacle_count = 1, side.project_objects();
    CHECK(c.evaluate(e, side).hard > 0);
    Scene rear = base;
    add_box(rear, -8, 0, 4.5, 1.8, cs.steps(), 9.0);  // closing from behind at 1 m/s: overlaps the rear after 4.8 s
    CHECK(c.evaluate(e, rear).hard == 0);
    CHECK(c.evaluate(e, rear).soft > 0);
  }
}
