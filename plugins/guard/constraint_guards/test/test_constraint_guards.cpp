#include <catch2/catch.hpp>

#include "constraint_guards.hpp"

using namespace onestack;
namespace g = onestack::plugins::guards;

namespace {
vehicles::VehicleDescription vehicle(const std::string& name) {
  return vehicles::VehicleDescription::load(std::string(ONESTACK_SOURCE_DIR) + "/vehicles/" + name + ".yaml");
}
// A straight trajectory along +x at `v`, `dy` to the left, 0.5 m spacing.
std::shared_ptr<msgs::Curvepoints> straight(double v, double dy = 0, int n = 160) {
  auto t = std::make_shared<msgs::Curvepoints>();
  t->spacing = 0.5;
  for (int i = 0; i < n; ++i) t->push_back({i * 0.5, dy, 0, 0, v, 0});
  return t;
}
// An arc of curvature k from the origin heading +x at `v`.
std::shared_ptr<msgs::Curvepoints> arc(double k, double v, int n = 160) {
  auto t = std::make_shared<msgs::Curvepoints>();
  t->spacing = 0.5;
  for (int i = 0; i < n; ++i) {
    const double s = i * 0.5, h = k * s;
    const double x = std::abs(k) > 1e-9 ? std::sin(h) / k : s, y = std::abs(k) > 1e-9 ? (1 - std::cos(h)) / k : 0;
    t->push_back({x, y, h, k, v, 0});
  }
  return t;
}
std::shared_ptr<msgs::Pose> pose_at(double x, double y, double t = 0) {
  auto p = std::make_shared<msgs::Pose>();
  p->stamp = runtime::from_seconds(t);
  p->pose.position = {x, y, 0};
  p->valid = true;
  return p;
}
stages::GuardInputs inputs(std::shared_ptr<msgs::Curvepoints> t, double speed = 8.0) {
  stages::GuardInputs in;
  in.trajectory = std::move(t);
  auto st = std::make_shared<msgs::VehicleState>();
  st->speed = speed;
  in.vehicle = st;
  in.pose = pose_at(0, 0);
  return in;
}
// A straight lane along +x from x0 to x1, half width w.
std::shared_ptr<msgs::DrivingArea> lane(double w, double x0 = -10, double x1 = 60) {
  auto a = std::make_shared<msgs::DrivingArea>();
  for (double x = x0; x <= x1 + 1e-9; x += 1.0) {
    a->left.push_back({x, w});
    a->right.push_back({x, -w});
  }
  return a;
}
template <class G>
bool triggered(G& guard, const stages::GuardInputs& in) {
  msgs::Curvepoints out = *in.trajectory;
  return guard.guard(in, out);
}
}  // namespace

TEST_CASE("input guard: a missing, stale or broken pose or vehicle state, or an erroneous trajectory, is a violation") {
  g::InputGuard guard({vehicle("cocar"), 0.5, 5.0});
  guard.start();
  auto in = inputs(straight(8));
  CHECK_FALSE(triggered(guard, in));
  CHECK(guard.violation().empty());
  const auto expect = [&](stages::GuardInputs bad, const char* why) {
    CHECK(triggered(guard, bad));
    CHECK(guard.violation() == why);
  };
  auto x = in;
  x.pose.reset();
  expect(x, "no pose yet");
  x = in;
  x.now = runtime::from_seconds(0.6);
  x.vehicle = std::make_shared<msgs::VehicleState>(*in.vehicle);
  std::const_pointer_cast<msgs::VehicleState>(x.vehicle)->stamp = x.now;
  std::const_pointer_cast<msgs::Curvepoints>(x.trajectory)->stamp = runtime::from_seconds(0.5);
  expect(x, "the pose is stale");
  x = in;
  auto p = pose_at(0, 0);
  p->valid = false;
  x.pose = p;
  expect(x, "the pose is invalid");
  x = in;
  x.pose = pose_at(std::nan(""), 0);
  expect(x, "the pose is invalid");
  x = in;
  x.vehicle.reset();
  expect(x, "no vehicle state yet");
  x = in;
  x.now = runtime::from_seconds(0.6);
  x.pose = pose_at(0, 0, 0.6);
  x.trajectory = straight(8);
  std::const_pointer_cast<msgs::Curvepoints>(x.trajectory)->stamp = x.now;
  expect(x, "the vehicle state is stale");  // stamped at 0, 0.6 s > 0.5 s
  x = in;
  x.trajectory = std::make_shared<msgs::Curvepoints>();
  expect(x, "the trajectory is empty");
  x = in;
  auto st = std::make_shared<msgs::VehicleState>();
  st->speed = std::numeric_limits<double>::infinity();
  x.vehicle = st;
  expect(x, "the vehicle state is not finite");
  x = in;
  x.pose = pose_at(10, 5.5);  // 5.5 m beside the trajectory
  expect(x, "the vehicle is off the trajectory");
  x = in;
  x.pose = pose_at(10, 4.5);  // 4.5 m: within max_offset
  CHECK_FALSE(triggered(guard, x));
  x = in;
  x.trajectory = straight(20.0);  // the car's top speed is 16.7 m/s
  expect(x, "the trajectory asks for more than the vehicle's top speed");
  CHECK_FALSE(triggered(guard, in));  // and released again
}

TEST_CASE("area guard: the footprint leaving the driving area along the trajectory is a violation") {
  g::AreaGuard guard({vehicle("cocar"), 3.0, 0.1, 1.0});
  guard.start();
  auto in = inputs(straight(8));
  CHECK(triggered(guard, in));
  CHECK(guard.violation() == "no driving area yet");
  in.area = lane(1.75);  // a 3.5 m lane, the car 1.89 m wide
  CHECK_FALSE(triggered(guard, in));
  // 0.7 m off centre: a corner at 0.7 + 0.945 = 1.645 m, inside.
  in.trajectory = straight(8, 0.7);
  in.pose = pose_at(0, 0.7);
  CHECK_FALSE(triggered(guard, in));
  // 1.0 m off centre: 1.945 m, 0.195 m outside, beyond the 0.1 m tolerance.
  in.trajectory = straight(8, 1.0);
  in.pose = pose_at(0, 1.0);
  CHECK(triggered(guard, in));
  CHECK(guard.violation() == "the footprint leaves the driving area along the trajectory");
  // Leaving the lane 20 m ahead: seen at 8 m/s (3 s cover 24 m), not at 3 m/s (9 m).
  const auto leave_at_20 = [](double v) {
    auto t = straight(v);
    for (std::uint32_t i = 40; i < t->num_valid; ++i) t->points[i].y = 1.5;
    return t;
  };
  in.pose = pose_at(0, 0);
  in.trajectory = leave_at_20(8);
  CHECK(triggered(guard, in));
  in.trajectory = leave_at_20(3);
  CHECK_FALSE(triggered(guard, in));
  // Past the area's end (x = 20 here) nothing is judged.
  in.area = lane(1.75, -10, 20);
  in.trajectory = straight(8, 1.0);
  in.pose = pose_at(25, 1.0);
  CHECK_FALSE(triggered(guard, in));
  in.pose = pose_at(0, 1.0);
  CHECK(triggered(guard, in));
  // An area of one point per side, or with a non-finite point, is unusable.
  auto broken = std::make_shared<msgs::DrivingArea>();
  broken->left = {{0, 1.75}};
  broken->right = {{0, -1.75}};
  in.area = broken;
  in.trajectory = straight(8);
  in.pose = pose_at(0, 0);
  CHECK(triggered(guard, in));
  CHECK(guard.violation() == "the driving area is unusable");
  auto nan_area = lane(1.75);
  nan_area->left[3].x = std::nan("");
  in.area = nan_area;
  CHECK(triggered(guard, in));
  CHECK(guard.violation() == "the driving area is unusable");
  // A stale area is a violation.
  in.area = lane(1.75);
  in.trajectory = straight(8);
  in.pose = pose_at(0, 0);
  CHECK_FALSE(triggered(guard, in));
  in.now = runtime::from_seconds(1.2);
  std::const_pointer_cast<msgs::Curvepoints>(in.trajectory)->stamp = in.now;
  CHECK(triggered(guard, in));
  CHECK(guard.violation() == "the driving area is stale");
}

TEST_CASE("area guard: the shuttle's footprint (its file) in a narrow lane") {
  const auto shuttle = vehicle("ez10_shuttle");
  g::AreaGuard guard({shuttle, 3.0, 0.0, 1.0});
  guard.start();
  auto in = inputs(straight(4));
  in.area = lane(shuttle.width / 2 + 0.05);
  CHECK_FALSE(triggered(guard, in));
  in.area = lane(shuttle.width / 2 - 0.05);
  CHECK(triggered(guard, in));
}

TEST_CASE("limits guard: curvature, lateral acceleration and curvature rate beyond the vehicle's") {
  const auto car = vehicle("cocar");
  g::LimitsGuard guard({car, 3.0, 4.0, 0.1, 2.0});
  guard.start();
  CHECK_FALSE(triggered(guard, inputs(straight(8))));
  // Tighter than the steering allows (1.2x the car's largest curvature), even slowly.
  CHECK(triggered(guard, inputs(arc(1.2 * car.max_curvature(), 2.0))));
  CHECK(guard.violation() == "the trajectory is curvier than the steering allows");
  CHECK_FALSE(triggered(guard, inputs(arc(0.9 * car.max_curvature(), 2.0))));
  // R 20 m from here on: 10 m/s is 5 m/s^2, 8 m/s is 3.2.
  CHECK(triggered(guard, inputs(arc(0.05, 10.0), 10.0)));
  CHECK(guard.violation() == "the trajectory's lateral acceleration exceeds the limit, too near to slow down");
  CHECK_FALSE(triggered(guard, inputs(arc(0.05, 8.0), 8.0)));
  // The same curve 30 m ahead at 10 m/s: braking (4 m/s^2) gets below 8.9 m/s in time: no
  // violation yet.
  auto later = straight(10.0);
  for (std::uint32_t i = 60; i < later->num_valid; ++i) later->points[i].curvature = 0.05;
  CHECK_FALSE(triggered(guard, inputs(later, 10.0)));
  // A step in curvature to 0.15 1/m, seen over the 2 m window, changes at 0.375 1/(m s) at
  // 5 m/s: above the car's 40 deg/s through its steering there (0.29, +10 %: 0.32), so the
  // steering follows it at up to 4.3 m/s. 1 m ahead the braking profile cannot get there
  // that slowly: a violation. 5 m ahead it can (the controller slows): none. At 3 m/s: none.
  const auto step = [](double k, double v, std::uint32_t at) {
    auto t = straight(v);
    for (std::uint32_t i = at; i < t->num_valid; ++i) t->points[i].curvature = k;
    return t;
  };
  CHECK(guard.curvature_rate_limit(0) == Approx(car.max_steer_rate / car.wheelbase).epsilon(1e-4));
  CHECK(triggered(guard, inputs(step(0.15, 5.0, 2), 5.0)));
  CHECK(guard.violation() == "the trajectory's curvature changes faster than the steering can follow, too near to slow down");
  CHECK_FALSE(triggered(guard, inputs(step(0.15, 5.0, 12), 5.0)));
  CHECK_FALSE(triggered(guard, inputs(step(0.15, 3.0, 2), 3.0)));
}

TEST_CASE("limits guard: the shuttle's dual-axle steering turns the path twice as fast per wheel angle") {
  const auto shuttle = vehicle("ez10_shuttle");
  g::LimitsGuard guard({shuttle, 3.0, 4.0, 0.1, 2.0});
  CHECK(guard.curvature_rate_limit(0) == Approx(2 * shuttle.max_steer_rate / shuttle.wheelbase).epsilon(1e-4));
  CHECK(guard.curvature_rate_limit(0.1) > guard.curvature_rate_limit(0));  // tan' grows with the angle
  guard.start();
  // 0.1 1/m over 2 m just ahead at 4 m/s: 0.2 1/(m s), twice the shuttle's 0.1; it follows
  // that at up to 2.2 m/s, and cannot brake to it within 1 m.
  auto t = straight(4.0);
  for (std::uint32_t i = 2; i < t->num_valid; ++i) t->points[i].curvature = 0.1;
  CHECK(triggered(guard, inputs(t, 4.0)));
  for (auto& p : t->points) p.velocity = 1.5;  // 0.075: within
  CHECK_FALSE(triggered(guard, inputs(t, 1.5)));
}
