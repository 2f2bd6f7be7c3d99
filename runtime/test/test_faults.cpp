#include <catch2/catch.hpp>

#include <cstdlib>
#include <mutex>
#include <thread>

#include "test_components.hpp"

using namespace onestack::runtime;
using test::build;

TEST_CASE("a throwing step is caught and the component restarts with back-off") {
  test::Faulty::starts = 0;
  auto b = build(R"(
components:
  - name: f
    component: t_faulty
    params: {ok_steps: 2}
    on_error: {policy: restart, backoff_ms: 100, max_backoff_ms: 400, max_restarts: 3}
  - {name: src, component: t_source}
)");
  auto& p = *b->pipeline;
  auto sched = make_scheduler(p.config().scheduler);
  sched->run(p, from_seconds(5.0));
  auto* f = p.slot("f");
  // 3 restarts allowed, then disabled; the rest of the pipeline keeps running.
  CHECK(f->restarts() == 3);
  CHECK(f->state() == ComponentState::kDisabled);
  CHECK(f->last_error().find("boom") != std::string::npos);
  CHECK(p.slot("src")->steps() == 51);
  CHECK(test::Faulty::starts == 4);
  auto d = p.diagnostics(p.clock().now());
  bool found = false;
  for (auto& c : d.components)
    if (c.name == "f") {
      found = true;
      CHECK(c.level == Level::kError);
    }
  CHECK(found);
  CHECK(d.overall == Level::kError);
}

TEST_CASE("restart recovers a component that works after restarting") {
  test::Faulty::starts = 0;
  auto b = build(R"(
components:
  - name: f
    component: t_faulty
    params: {ok_steps: 1, recover_after_restart: true}
    on_error: {policy: restart, backoff_ms: 200}
)");
  auto& p = *b->pipeline;
  make_scheduler(p.config().scheduler)->run(p, from_seconds(2.0));
  auto* f = p.slot("f");
  CHECK(f->restarts() == 1);
  CHECK(f->faults() == 1);
  CHECK(f->state() == ComponentState::kStopped);  // ran to the end, then stopped cleanly
  // steps at 0.0 (ok), 0.1 (fault); back-off 200 ms -> restart at 0.3; then every 0.1 s to 2.0
  CHECK(f->steps() == 1 + 18);
}

TEST_CASE("disable policy disables at the first fault") {
  auto b = build(R"(
components:
  - {name: f, component: t_faulty, on_error: {policy: disable}}
  - {name: src, component: t_source}
)");
  auto& p = *b->pipeline;
  make_scheduler(p.config().scheduler)->run(p, from_seconds(1.0));
  CHECK(p.slot("f")->state() == ComponentState::kDisabled);
  CHECK(p.slot("f")->faults() == 1);
  CHECK(p.slot("src")->steps() == 11);
}

TEST_CASE("stop policy ends the run with a non-zero exit code") {
  auto b = build(R"(
components:
  - {name: f, component: t_faulty, params: {ok_steps: 3}, on_error: {policy: stop}}
  - {name: src, component: t_source}
)");
  auto& p = *b->pipeline;
  RunStats st = make_scheduler(p.config().scheduler)->run(p, from_seconds(10.0));
  CHECK(p.exit_code() == 3);
  CHECK(st.end_time == std::chrono::milliseconds(300));
}

TEST_CASE("stop policy: the faulted component is neither restarted nor stepped again") {
  // Realtime: the run ends on the main thread's next look at the stop request, while
  // the workers could still pick the component up at 500 Hz.
  test::Faulty::starts = 0;
  test::Faulty::steps = 0;
  auto b = build(R"(
clock: system
scheduler: {mode: realtime, threads: 2}
components:
  - {name: f, component: t_faulty, trigger: {periodic_hz: 500}, on_error: {policy: stop}}
  - {name: src, component: t_source, params: {rate_hz: 500}}
)");
  auto& p = *b->pipeline;
  make_scheduler(p.config().scheduler)->run(p, from_seconds(5.0));
  CHECK(p.exit_code() == 3);
  CHECK(test::Faulty::starts == 1);
  CHECK(test::Faulty::steps == 1);
  CHECK(p.slot("f")->restarts() == 0);
  CHECK(p.slot("f")->state() == ComponentState::kError);
}

TEST_CASE("a healthy run ends a row of faults: back-off and restart count start over") {
  // A transient fault every second, three restarts in a row allowed, a row ends after
  // 0.5 s without a fault: the component is still running after 20 faults.
  test::Faulty::starts = 0;
  auto b = build(R"(
components:
  - name: f
    component: t_faulty
    params: {fail_every: 10}
    on_error: {policy: restart, backoff_ms: 100, max_backoff_ms: 400, max_restarts: 3, reset_after_ms: 500}
)");
  auto& p = *b->pipeline;
  make_scheduler(p.config().scheduler)->run(p, from_seconds(22.0));
  auto* f = p.slot("f");
  CHECK(f->faults() >= 19);
  CHECK(f->restarts() == f->faults());
  CHECK(f->state() == ComponentState::kStopped);
}

TEST_CASE("faults closer together than reset_after still disable after max_restarts") {
  auto b = build(R"(
components:
  - name: f
    component: t_faulty
    params: {fail_every: 2}
    on_error: {policy: restart, backoff_ms: 100, max_backoff_ms: 100, max_restarts: 3, reset_after_ms: 1000}
)");
  auto& p = *b->pipeline;
  make_scheduler(p.config().scheduler)->run(p, from_seconds(10.0));
  CHECK(p.slot("f")->restarts() == 3);
  CHECK(p.slot("f")->state() == ComponentState::kDisabled);
}

namespace {
const DiagnosticStatus* component_status(const DiagnosticSummary& d, const std::string& name) {
  for (const auto& c : d.components)
    if (c.name == name) return &c;
  return nullptr;
}
const TopicHealth* topic_health(const DiagnosticSummary& d, const std::string& name) {
  for (const auto& t : d.topics)
    if (t.topic == name) return &t;
  return nullptr;
}
// Sanitizer builds run several times slower: $ONESTACK_TEST_SLOWDOWN stretches wall-time bounds.
double slowdown() {
  const char* s = std::getenv("ONESTACK_TEST_SLOWDOWN");
  const double f = s ? std::atof(s) : 1.0;
  return f >= 1.0 ? f : 1.0;
}
// Joins on every way out of the test (a failed REQUIRE must not leave a joinable thread).
struct Joined {
  std::thread t;
  ~Joined() {
    if (t.joinable()) t.join();
  }
};
// Waits (wall time) until `done` or the timeout.
template <class F>
bool wait_for(F done, double seconds) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (!done()) {
    if (std::chrono::steady_clock::now() > until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}
}  // namespace

TEST_CASE("watchdog: a hung step is an ERROR, its outputs STALE, and restart applies once it returns") {
  test::Hang::returned = 0;
  auto b = build(R"(
clock: system
scheduler: {mode: realtime, threads: 2}
watchdog: {check_ms: 10}
components:
  - name: h
    component: t_hang
    params: {hang_at: 3, hang_ms: 1200}
    hung_ms: 300
    remap: {out: h/out}
    on_error: {policy: restart, backoff_ms: 50}
  - {name: src, component: t_source}
)");
  auto& p = *b->pipeline;
  RunStats stats;
  Joined run{std::thread([&] { stats = make_scheduler(p.config().scheduler)->run(p, from_seconds(2.5)); })};
  auto* h = p.slot("h");
  // Third step at 0.2 s, declared hung 0.3 s later.
  REQUIRE(wait_for([&] { return h->hung(); }, 2.0));
  auto d = p.diagnostics(p.clock().now());
  const auto* hs = component_status(d, "h");
  REQUIRE(hs);
  CHECK(hs->level == Level::kError);
  CHECK(hs->message.find("hung") != std::string::npos);
  const auto* out = topic_health(d, "h/out");
  REQUIRE(out);
  CHECK(out->level == Level::kStale);
  CHECK(out->message.find("hung") != std::string::npos);
  CHECK(p.slot("src")->state() == ComponentState::kRunning);  // the rest keeps running
  run.t.join();
  CHECK(test::Hang::returned == 1);
  CHECK(h->faults() == 1);
  CHECK(h->restarts() == 1);
  CHECK(h->steps() > 5);  // stepping again after the restart
  CHECK(h->state() == ComponentState::kStopped);
  CHECK(stats.abandoned.empty());
}

TEST_CASE("watchdog: a step over its deadline is an overrun, reported as WARN") {
  auto b = build(R"(
clock: system
scheduler: {mode: realtime, threads: 2}
components:
  - {name: h, component: t_hang, params: {hang_at: 100000, busy_ms: 15}, deadline_ms: 5}
  - {name: quick, component: t_hang, params: {hang_at: 100000}, remap: {out: quick/out}}
)");
  auto& p = *b->pipeline;
  make_scheduler(p.config().scheduler)->run(p, from_seconds(0.6));
  CHECK(p.slot("h")->overruns() >= 4);
  CHECK(p.slot("quick")->overruns() == 0);
  CHECK(p.slot("quick")->deadline() == std::chrono::milliseconds(100));  // its period
  auto d = p.diagnostics(p.clock().now() + from_seconds(1));
  const auto* hs = component_status(d, "h");
  REQUIRE(hs);
  CHECK(hs->level == Level::kWarn);
  CHECK(hs->message.find("overran its deadline") != std::string::npos);
  CHECK(component_status(d, "quick")->level == Level::kOk);
}

TEST_CASE("watchdog: no overruns are measured in simulated time") {
  auto b = build(R"(
components:
  - {name: h, component: t_hang, params: {hang_at: 100000, busy_ms: 3}, deadline_ms: 1}
)");
  auto& p = *b->pipeline;
  make_scheduler(p.config().scheduler)->run(p, from_seconds(0.5));
  CHECK(p.slot("h")->steps() == 6);
  CHECK(p.slot("h")->overruns() == 0);
}

TEST_CASE("watchdog: a stop request ends a realtime run within the exit grace despite a hung step") {
  test::Hang::returned = 0;
  auto b = build(R"(
clock: system
scheduler: {mode: realtime, threads: 2}
watchdog: {exit_grace_ms: 600, check_ms: 10}
components:
  - {name: h, component: t_hang, params: {hang_at: 2, hang_ms: 3000}, hung_ms: 200, remap: {out: h/out}, on_error: {policy: disable}}
  - {name: src, component: t_source}
)");
  auto& p = *b->pipeline;
  auto* h = p.slot("h");
  RunStats stats;
  Joined run{std::thread([&] { stats = make_scheduler(p.config().scheduler)->run(p, Duration{0}); })};
  const bool hung = wait_for([&] { return h->hung(); }, 2.0);
  if (!hung) p.request_stop(0);
  REQUIRE(hung);
  CHECK(h->state() == ComponentState::kDisabled);
  const auto t0 = std::chrono::steady_clock::now();
  p.request_stop(0);
  run.t.join();
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  CHECK(took >= 0.55);  // the scheduler waits the grace for its workers
  CHECK(took < 1.0 * slowdown());  // then leaves the hung one behind and stops the others
  REQUIRE(stats.abandoned.size() == 1);
  CHECK(stats.abandoned[0] == "h");
  CHECK(p.slot("src")->state() == ComponentState::kStopped);
  // The abandoned step returns later on its own thread; only then may the test tear down.
  REQUIRE(wait_for([&] { return test::Hang::returned == 1 && !h->busy(); }, 5.0));
}

TEST_CASE("watchdog: the hang handler is called when a stop cannot end a deterministic run") {
  // In simulated time a hang raises no fault (wall time must not change a simulation's
  // outputs); the exit path still ends the run: exit grace + the watchdog's 0.3 s margin.
  test::Hang::returned = 0;
  auto b = build(R"(
watchdog: {exit_grace_ms: 300, check_ms: 10}
components:
  - {name: h, component: t_hang, params: {hang_at: 2, hang_ms: 2000}, hung_ms: 100}
)");
  auto& p = *b->pipeline;
  std::atomic<int> calls{0};
  std::string why;
  std::mutex m;
  p.set_hang_handler([&](const std::string& w) {
    std::lock_guard lock(m);
    why = w;
    calls.fetch_add(1);
  });
  Joined run{std::thread([&] { make_scheduler(p.config().scheduler)->run(p, from_seconds(10)); })};
  const bool inside = wait_for([&] { return p.slot("h")->in_step(); }, 2.0);
  if (!inside) p.request_stop(0);
  REQUIRE(inside);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  CHECK_FALSE(p.slot("h")->hung());  // no fault, no STALE in simulated time
  CHECK(p.slot("h")->faults() == 0);
  const auto t0 = std::chrono::steady_clock::now();
  p.request_stop(0);
  REQUIRE(wait_for([&] { return calls.load() > 0; }, 2.0 * slowdown()));
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  CHECK(took >= 0.55);
  CHECK(took < 1.0 * slowdown());
  {
    std::lock_guard lock(m);
    CHECK(why.find("still inside a component") != std::string::npos);
    CHECK(why.find("h") != std::string::npos);
  }
  run.t.join();  // the step returns after 1.5 s and the run ends
  CHECK(calls.load() == 1);
  CHECK(test::Hang::returned == 1);
}

TEST_CASE("fault bookkeeping is read from another thread while the step's thread writes it") {
  // For the tsan preset: a component faulting on every step, restarted at once, while
  // this thread (as a monitoring tool would) reads its last error and the diagnostics.
  // (Between two components the realtime scheduler's own mutex orders the accesses.)
  auto b = build(R"(
clock: system
scheduler: {mode: realtime, threads: 2}
components:
  - name: f
    component: t_faulty
    trigger: {periodic_hz: 1000}
    on_error: {policy: restart, backoff_ms: 0, max_restarts: 100000}
)");
  auto& p = *b->pipeline;
  Joined run{std::thread([&] { make_scheduler(p.config().scheduler)->run(p, from_seconds(0.5)); })};
  std::size_t seen = 0;
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (p.slot("f")->faults() < 200 && std::chrono::steady_clock::now() < until) {
    seen += p.slot("f")->last_error().size();
    seen += p.diagnostics(p.clock().now()).components.size();
  }
  run.t.join();
  CHECK(seen > 0);
  CHECK(p.slot("f")->last_error().find("boom") != std::string::npos);
}
