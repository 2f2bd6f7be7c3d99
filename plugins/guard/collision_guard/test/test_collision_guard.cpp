#include <catch2/catch.hpp>

#include "collision_guard.hpp"

using namespace onestack;

namespace {
// A straight trajectory along +x at 8 m/s, 0.5 m spacing, vehicle at its start.
std::shared_ptr<msgs::Curvepoints> straight() {
  auto t = std::make_shared<msgs::Curvepoints>();
  t->spacing = 0.5;
  for (int i = 0; i < 120; ++i) t->push_back({i * 0.5, 0, 0, 0, 8.0, 0});
  return t;
}
msgs::Object standing(double x, double y) {
  msgs::Object o;
  o.position = {x, y, 0.75};
  o.extent = {4.5, 1.8, 1.5};
  return o;
}
vehicles::VehicleDescription vehicle(const std::string& name) {
  return vehicles::VehicleDescription::load(std::string(ONESTACK_SOURCE_DIR) + "/vehicles/" + name + ".yaml");
}
plugins::CollisionGuard::Options options(const std::string& name = "cocar") {
  plugins::CollisionGuard::Options o;
  o.vehicle = vehicle(name);
  return o;
}
// Inputs with a fresh, empty object list and costmap at time 0.
stages::GuardInputs inputs(double speed = 8.0) {
  stages::GuardInputs in;
  in.trajectory = straight();
  auto state = std::make_shared<msgs::VehicleState>();
  state->speed = speed;
  in.vehicle = state;
  in.objects = std::make_shared<msgs::ObjectList>();
  auto grid = std::make_shared<msgs::OccupancyGrid>();
  grid->resolution = 0.2, grid->width = grid->height = 200;
  grid->origin.position = {-5, -20, 0};
  grid->cells.assign(200 * 200, msgs::OccupancyGrid::kFree);
  in.costmap = grid;
  return in;
}
}  // namespace

TEST_CASE("the guard starts triggered, brakes on a predicted collision and recovers") {
  plugins::CollisionGuard g(options());
  g.start();
  stages::GuardInputs in = inputs();
  auto state = std::const_pointer_cast<msgs::VehicleState>(in.vehicle);
  auto objects = std::make_shared<msgs::ObjectList>();
  in.objects = objects;

  // Nothing ahead: not triggered; the first cycle after the initial trigger recovers from 8 m/s,
  // which equals the plan, so the plan passes through.
  msgs::Curvepoints out = *in.trajectory;
  CHECK_FALSE(g.guard(in, out));
  CHECK(out.points[50].velocity == Approx(8.0));

  // A standing car 15 m ahead, reached in under 2 s: triggered, braking profile.
  objects->objects.push_back(standing(15, 0));
  out = *in.trajectory;
  CHECK(g.guard(in, out));
  CHECK(out.points[0].velocity == Approx(8.0));
  CHECK(out.points[5].velocity == Approx(std::sqrt(64 - 2 * 4.0 * 2.5)).margin(1e-6));  // 4 m/s^2 over 2.5 m
  CHECK(out.points[40].velocity == 0);

  // The car beside the path (4 m lateral) is no threat.
  objects->objects = {standing(15, 4.0)};
  out = *in.trajectory;
  CHECK_FALSE(g.guard(in, out));

  // After a release the plan is capped by an acceleration profile from the current speed.
  state->speed = 2.0;
  objects->objects = {standing(15, 0)};
  out = *in.trajectory;
  g.guard(in, out);  // triggered again
  objects->objects.clear();
  out = *in.trajectory;
  CHECK_FALSE(g.guard(in, out));
  CHECK(out.points[10].velocity == Approx(std::sqrt(4 + 2 * 1.0 * 5)).margin(1e-6));
  CHECK(out.points[100].velocity == Approx(8.0));
}

TEST_CASE("the guard brakes for the costmap: an inscribed or lethal cell under the body's path, not for unknown") {
  plugins::CollisionGuard g(options());
  g.start();
  stages::GuardInputs in = inputs();
  auto grid = std::const_pointer_cast<msgs::OccupancyGrid>(in.costmap);
  const auto cell = [&](double x, double y) -> std::uint8_t& {
    return grid->cells[static_cast<std::size_t>((y + 20) / 0.2) * 200 + static_cast<std::size_t>((x + 5) / 0.2)];
  };
  msgs::Curvepoints out = *in.trajectory;
  CHECK_FALSE(g.guard(in, out));  // all free: the plan passes (after the initial recovery)
  // unknown ahead (behind an obstacle, never seen) is no reason to brake
  for (double x = 10; x < 14; x += 0.2) cell(x, 0.1) = msgs::OccupancyGrid::kUnknown;
  out = *in.trajectory;
  CHECK_FALSE(g.guard(in, out));
  // an inscribed cell 12 m ahead on the path: brake
  cell(12.1, 0.1) = msgs::OccupancyGrid::kInscribed;
  out = *in.trajectory;
  CHECK(g.guard(in, out));
  CHECK(out.points[30].velocity < 8.0);
  // the same cell 3 m to the side of the path: no brake (the inflation says the body clears it)
  cell(12.1, 0.1) = msgs::OccupancyGrid::kFree;
  cell(12.1, 3.1) = msgs::OccupancyGrid::kLethal;
  for (int k = 0; k < 3; ++k) {
    out = *in.trajectory;
    g.guard(in, out);
  }
  out = *in.trajectory;
  CHECK_FALSE(g.guard(in, out));
}

TEST_CASE("a missing or stale object list or costmap is a violation, not a pass") {
  plugins::CollisionGuard g(options());
  g.start();
  auto check = [&](stages::GuardInputs in, const std::string& why) {
    msgs::Curvepoints out = *in.trajectory;
    CHECK(g.guard(in, out));
    CHECK(g.violation() == why);
    CHECK(out.points[40].velocity == 0);  // 20 m at 4 m/s^2 from 8 m/s: a standstill
  };
  auto in = inputs();
  in.now = runtime::from_seconds(10.0);
  std::const_pointer_cast<msgs::ObjectList>(in.objects)->stamp = runtime::from_seconds(9.8);
  std::const_pointer_cast<msgs::OccupancyGrid>(in.costmap)->stamp = runtime::from_seconds(9.8);
  msgs::Curvepoints out = *in.trajectory;
  CHECK_FALSE(g.guard(in, out));  // fresh (0.2 s old) and empty: the plan passes
  CHECK(g.violation().empty());
  auto none = in;
  none.objects.reset();
  check(none, "no object list yet");
  auto old = in;
  auto stale = std::make_shared<msgs::ObjectList>();
  stale->stamp = runtime::from_seconds(9.4);  // 0.6 s > max_input_age 0.5 s
  old.objects = stale;
  check(old, "the object list is stale");
  auto no_grid = in;
  no_grid.costmap.reset();
  check(no_grid, "no costmap yet");
  auto old_grid = in;
  auto grid = std::make_shared<msgs::OccupancyGrid>(*in.costmap);
  grid->stamp = runtime::from_seconds(9.0);
  old_grid.costmap = grid;
  check(old_grid, "the costmap is stale");
  auto bad_grid = in;
  auto empty = std::make_shared<msgs::OccupancyGrid>();
  empty->stamp = in.now;
  bad_grid.costmap = empty;
  check(bad_grid, "the costmap is unusable");
  // A pipeline with no writer of the costmap (the ground-truth stand-in) checks objects only.
  auto unwritten = no_grid;
  unwritten.costmap_written = false;
  out = *unwritten.trajectory;
  CHECK_FALSE(g.guard(unwritten, out));
  // Without the costmap in use, none is needed.
  auto o = options();
  o.use_costmap = false;
  plugins::CollisionGuard without(o);
  without.start();
  out = *no_grid.trajectory;
  without.guard(no_grid, out);
  out = *no_grid.trajectory;
  CHECK_FALSE(without.guard(no_grid, out));
}

TEST_CASE("the braking profile stays within the vehicle's deceleration limit") {
  // The shuttle brakes at most 3 m/s^2 (its file), whatever brake_decel says (4).
  plugins::CollisionGuard g(options("ez10_shuttle"));
  g.start();
  auto in = inputs(5.0);
  std::const_pointer_cast<msgs::ObjectList>(in.objects)->objects = {standing(10, 0)};
  msgs::Curvepoints out = *in.trajectory;
  REQUIRE(g.guard(in, out));
  CHECK(out.points[4].velocity == Approx(std::sqrt(25 - 2 * 3.0 * 2.0)).margin(1e-6));  // 3 m/s^2 over 2 m
}

TEST_CASE("geometry footprint: the vehicle's own body box, so the wider shuttle meets an object the car passes") {
  // An object's box 2.17 m beside the path: the car's half width 0.945 + margin 0.3 + the
  // object's half width 0.9 = 2.145 clears it; the shuttle's 1.0 + 0.3 + 0.9 = 2.2 does not.
  for (const auto& [name, hits] : {std::pair<std::string, bool>{"cocar", false}, {"ez10_shuttle", true}}) {
    INFO(name);
    auto o = options(name);
    o.footprint = true;
    plugins::CollisionGuard g(o);
    g.start();
    auto in = inputs();
    std::const_pointer_cast<msgs::ObjectList>(in.objects)->objects = {standing(15, 2.17)};
    msgs::Curvepoints out = *in.trajectory;
    g.guard(in, out);  // the initial trigger's recovery
    out = *in.trajectory;
    CHECK(g.guard(in, out) == hits);
  }
  // The box is oriented: the same object turned across the path at 2.17 m reaches into it.
  auto o = options();
  o.footprint = true;
  plugins::CollisionGuard g(o);
  g.start();
  auto in = inputs();
  auto across = standing(15, 2.17);
  across.heading = M_PI / 2;
  std::const_pointer_cast<msgs::ObjectList>(in.objects)->objects = {across};
  msgs::Curvepoints out = *in.trajectory;
  CHECK(g.guard(in, out));
  CHECK(g.violation() == "an object within the margin along the trajectory");
  // The default circles brake for the object 2.17 m aside even with the car.
  plugins::CollisionGuard circles(options());
  circles.start();
  auto in2 = inputs();
  std::const_pointer_cast<msgs::ObjectList>(in2.objects)->objects = {standing(15, 2.17)};
  out = *in2.trajectory;
  circles.guard(in2, out);
  out = *in2.trajectory;
  CHECK(circles.guard(in2, out));
}

TEST_CASE("two boxes overlap exactly when no edge separates them") {
  const auto a = plugins::object_box(0, 0, 0, 2, 2, 0);
  CHECK(plugins::quads_overlap(a, plugins::object_box(1.9, 0, 0, 2, 2, 0)));
  CHECK_FALSE(plugins::quads_overlap(a, plugins::object_box(2.1, 0, 0, 2, 2, 0)));
  CHECK(plugins::quads_overlap(a, plugins::object_box(2.1, 0, 0, 2, 2, 0.1)));  // the margin closes the gap
  // Diagonal: corner to corner at 45 degrees, apart along the diagonal.
  CHECK_FALSE(plugins::quads_overlap(a, plugins::object_box(2.5, 2.5, M_PI / 4, 2, 2, 0)));
  CHECK(plugins::quads_overlap(a, plugins::object_box(1.6, 1.6, M_PI / 4, 2, 2, 0)));
}
