#include <catch2/catch.hpp>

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
