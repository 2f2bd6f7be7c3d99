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
}  // namespace

TEST_CASE("the guard starts triggered, brakes on a predicted collision and recovers") {
  plugins::CollisionGuard g;
  g.start();
  stages::GuardInputs in;
  in.trajectory = straight();
  auto state = std::make_shared<msgs::VehicleState>();
  state->speed = 8.0;
  in.vehicle = state;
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
  plugins::CollisionGuard g;
  g.start();
  stages::GuardInputs in;
  in.trajectory = straight();
  auto state = std::make_shared<msgs::VehicleState>();
  state->speed = 8.0;
  in.vehicle = state;
  auto grid = std::make_shared<msgs::OccupancyGrid>();
  grid->resolution = 0.2, grid->width = grid->height = 200;
  grid->origin.position = {-5, -20, 0};
  grid->cells.assign(200 * 200, msgs::OccupancyGrid::kFree);
  const auto cell = [&](double x, double y) -> std::uint8_t& {
    return grid->cells[static_cast<std::size_t>((y + 20) / 0.2) * 200 + static_cast<std::size_t>((x + 5) / 0.2)];
  };
  in.costmap = grid;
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
