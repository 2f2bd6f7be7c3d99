// The guards' common structure (stages::GuardProfile, stages::ConstraintGuard): profiles
// within their deceleration, acceleration and jerk, from the vehicle's position on the
// trajectory; the state machine; a stale trajectory is a violation.
#include <catch2/catch.hpp>

#include "onestack/stages/guard_stage.hpp"

using namespace onestack;
using stages::GuardProfile;

namespace {
msgs::Curvepoints straight(double v, int n = 400) {
  msgs::Curvepoints t;
  t.spacing = 0.5;
  for (int i = 0; i < n; ++i) t.push_back({i * 0.5, 0, 0, 0, v, 0});
  return t;
}
// Time, acceleration and jerk along the profile from point `from` on, while it is moving
// and below `plan` (where it meets the plan, the cap's kink is the plan's business).
struct Motion {
  double min_a = 1e9, max_a = -1e9, max_jerk = 0;
};
Motion motion(const msgs::Curvepoints& t, std::uint32_t from, double plan = 1e9) {
  Motion m;
  double prev_a = std::numeric_limits<double>::quiet_NaN(), prev_t = 0, time = 0;
  for (std::uint32_t i = from; i + 1 < t.num_valid; ++i) {
    const double va = t.points[i].velocity, vb = t.points[i + 1].velocity;
    if (va + vb < 1e-9 || vb > plan - 1e-6) break;
    if (std::min(va, vb) < 1.0) {  // near a standstill 0.5 m samples say little about the jerk
      prev_a = std::numeric_limits<double>::quiet_NaN(), time += 2 * t.spacing / (va + vb);
      continue;
    }
    const double dt = 2 * t.spacing / (va + vb);
    const double a = (vb - va) / dt;
    m.min_a = std::min(m.min_a, a), m.max_a = std::max(m.max_a, a);
    const double mid = time + dt / 2;
    if (!std::isnan(prev_a)) m.max_jerk = std::max(m.max_jerk, std::abs(a - prev_a) / (mid - prev_t));
    prev_a = a, prev_t = mid, time += dt;
  }
  return m;
}
}  // namespace

TEST_CASE("the braking profile lifts off, builds up at its jerk and holds its deceleration to a standstill") {
  msgs::Curvepoints t = straight(12.0);
  REQUIRE(GuardProfile::cap(t, {0, 0.0}, 12.0, 0.0, -4.0, -4.0));
  const Motion m = motion(t, 0);
  CHECK(m.min_a >= -4.0 * 1.03);
  CHECK(m.min_a < -3.9);          // it does reach the deceleration
  CHECK(m.max_jerk <= 4.0 * 1.1);  // within the jerk (sampled on 0.5 m points)
  // Standstill: 1 s of ramp (12 -> 10 m/s, 11.33 m) then 10^2 / 8 = 12.5 m: 23.8 m.
  std::uint32_t stop = 0;
  while (t.points[stop].velocity > 0) ++stop;
  CHECK(stop * 0.5 == Approx(23.83).margin(0.6));
  // Gentler than an instant 4 m/s^2, never faster than the start.
  for (std::uint32_t i = 1; i < stop; ++i) {
    CHECK(t.points[i].velocity <= 12.0);
    CHECK(t.points[i].velocity >= std::sqrt(std::max(0.0, 144 - 2 * 4.0 * i * 0.5)) - 1e-9);
  }
}

TEST_CASE("profiles start at the vehicle's position on the trajectory, not at its first point") {
  msgs::Curvepoints t = straight(10.0);
  const auto at = stages::locate(t, 20.2, 0.3);  // 20.2 m along, 0.3 m aside
  CHECK(at.index == 40);
  CHECK(at.along == Approx(0.2));
  GuardProfile::cap(t, at, 10.0, 0.0, -4.0, -4.0);
  CHECK(t.points[40].velocity == Approx(10.0));  // behind the vehicle: its speed
  CHECK(t.points[41].velocity == Approx(10.0).margin(0.01));
  // 9.8 m on: the 1 s ramp to 4 m/s^2 (9.33 m, down to 8 m/s), then 0.47 m at 4 m/s^2
  CHECK(t.points[60].velocity == Approx(std::sqrt(64 - 8 * (9.8 - 28.0 / 3))).margin(0.02));
}

TEST_CASE("the acceleration profile recovers from a standstill and from braking, within its limits") {
  SECTION("from a standstill") {
    msgs::Curvepoints t = straight(8.0);
    REQUIRE(GuardProfile::cap(t, {0, 0.0}, 0.0, 0.0, 2.0, 1.0));
    CHECK(t.points[1].velocity > 0);  // it gets going
    const Motion m = motion(t, 0, 8.0);
    CHECK(m.max_a <= 1.0 * 1.03);
    CHECK(m.max_jerk <= 2.0 * 1.2);
    // back at the plan after 32 m (0.5 s of ramp, then 1 m/s^2: v^2 = 2 s), not before
    CHECK(t.points[60].velocity < 7.9);
    CHECK(t.points[66].velocity == Approx(8.0));
  }
  SECTION("while still braking, the deceleration eases off first") {
    msgs::Curvepoints t = straight(8.0);
    GuardProfile::cap(t, {0, 0.0}, 5.0, -3.0, 2.0, 1.0);
    CHECK(t.points[2].velocity < 5.0);  // still slowing at first
    const Motion m = motion(t, 0, 8.0);
    CHECK(m.min_a >= -3.0 * 1.03);
    CHECK(m.max_jerk <= 2.0 * 1.2);
  }
}

TEST_CASE("the limits stay within the vehicle's") {
  const GuardProfile::Limits l = GuardProfile::Limits{4.0, 4.0, 1.0, 2.0}.within(3.0, 0.8, 2.5);
  CHECK(l.brake_decel == 3.0);
  CHECK(l.recover_accel == 0.8);
  CHECK(l.brake_jerk == 2.5);
  CHECK(l.recover_jerk == 2.0);
  const GuardProfile::Limits none = GuardProfile::Limits{}.within(0, 0, 0);  // none given
  CHECK(none.brake_decel == 4.0);
}

namespace {
// Violates while `bad` is set.
class Flag final : public stages::ConstraintGuard {
 public:
  bool bad = false;
  void configure(runtime::Context&) override {}
  Violation check(const stages::GuardInputs&, const msgs::Curvepoints&) override {
    return bad ? Violation{"flagged"} : Violation{};
  }
};
}  // namespace

TEST_CASE("a constraint guard starts triggered, brakes on a violation or a stale trajectory, and recovers") {
  Flag g;
  g.set_profile_limits({}, std::chrono::milliseconds(250));
  g.start();
  auto plan = std::make_shared<msgs::Curvepoints>(straight(8.0));
  plan->stamp = runtime::from_seconds(10.0);
  auto state = std::make_shared<msgs::VehicleState>();
  stages::GuardInputs in;
  in.now = runtime::from_seconds(10.05);
  in.trajectory = plan;
  in.vehicle = state;
  CHECK(g.state() == GuardProfile::State::kTriggered);
  msgs::Curvepoints out = *plan;
  CHECK_FALSE(g.guard(in, out));  // no violation: recovering from a standstill
  CHECK(g.state() == GuardProfile::State::kRecovering);
  CHECK(out.points[10].velocity < 8.0);
  state->speed = 8.0;
  out = *plan;
  g.guard(in, out);
  CHECK(g.state() == GuardProfile::State::kNominal);  // at the planned speed: passed through
  CHECK(out.points[10].velocity == 8.0);

  g.bad = true;
  out = *plan;
  CHECK(g.guard(in, out));
  CHECK(g.violation() == "flagged");
  CHECK(out.points[100].velocity == 0);

  g.bad = false;
  out = *plan;
  CHECK_FALSE(g.guard(in, out));
  in.now = runtime::from_seconds(10.3);  // 0.3 s > 0.25 s: stale
  out = *plan;
  CHECK(g.guard(in, out));
  CHECK(g.violation() == stages::ConstraintGuard::kStaleTrajectory);
  CHECK(out.points[100].velocity == 0);
}

TEST_CASE("a plan that brakes harder than the vehicle can is timed at the speeds the vehicle can drive it") {
  Flag g;
  g.set_profile_limits({}, std::chrono::milliseconds(250), 6.0, 5.0);  // emergency: 6 m/s^2 at 5 m/s^3
  msgs::Curvepoints plan = straight(10.0);
  for (std::uint32_t i = 4; i < plan.num_valid; ++i) plan.points[i].velocity = 0;  // "stop within 2 m"
  stages::GuardInputs in;
  auto state = std::make_shared<msgs::VehicleState>();
  state->speed = 10.0;
  in.vehicle = state;
  msgs::Curvepoints exec;
  g.executable_speeds(in, plan, {0, 0.0}, exec);
  CHECK(exec.points[4].velocity > 9.5);    // 2 m on, the vehicle is still near 10 m/s
  // 6 m/s^2 built at 5 m/s^3 from 10 m/s: 1.2 s of ramp (10.6 m, to 6.4 m/s), then 3.4 m
  CHECK(exec.points[26].velocity > 0.0);   // 13 m on: still moving
  CHECK(exec.points[30].velocity == 0.0);  // 15 m on: stopped
  CHECK(exec.points[0].velocity == 10.0);
  // A plan braking at 2 m/s^2 from here: at first even that is more than the vehicle can
  // (its deceleration builds at 5 m/s^3), so the first metres run faster than planned; from
  // 10 m on the plan is what the vehicle can do, and it is kept.
  msgs::Curvepoints gentle = straight(10.0);
  for (std::uint32_t i = 0; i < gentle.num_valid; ++i) gentle.points[i].velocity = std::sqrt(std::max(0.0, 100 - 4.0 * i * 0.5));
  g.executable_speeds(in, gentle, {0, 0.0}, exec);
  CHECK(exec.points[4].velocity > gentle.points[4].velocity);
  for (std::uint32_t i = 0; i < gentle.num_valid; ++i) CHECK(exec.points[i].velocity >= gentle.points[i].velocity);
  for (std::uint32_t i = 20; i < gentle.num_valid; ++i) CHECK(exec.points[i].velocity == gentle.points[i].velocity);
  // The stopping distance of the normal profile decides an emergency: from 10 m/s at
  // 4 m/s^2 built at 4 m/s^3, 1 s of ramp (9.33 m, to 8 m/s), then 8 m: 17.3 m.
  in.trajectory = std::make_shared<msgs::Curvepoints>(plan);
  CHECK(g.needs_emergency(in, 15.0, 0.3));
  CHECK_FALSE(g.needs_emergency(in, 19.0, 0.3));
}
