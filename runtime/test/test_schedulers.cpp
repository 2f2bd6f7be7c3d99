#include <thread>

#include <catch2/catch.hpp>

#include "test_components.hpp"

using namespace onestack::runtime;
using test::build;

TEST_CASE("deterministic scheduler: periodic steps land exactly on simulated time") {
  auto b = build(R"(
components:
  - {name: src, component: t_source, params: {rate_hz: 10}}
  - {name: dst, component: t_sink, remap: {in: out}}
  - {name: dst2, component: t_sink, remap: {in: out}}
)");
  auto& p = *b->pipeline;
  std::vector<std::pair<Time, std::string>> seen;
  p.set_publish_observer([&](const std::string& topic, Time stamp, std::uint64_t, const std::vector<std::byte>*) {
    if (topic == "out") seen.emplace_back(stamp, topic);
  });
  test::Sink::received = 0;
  auto sched = make_scheduler(p.config().scheduler);
  RunStats st = sched->run(p, from_seconds(1.0));
  // t = 0, 0.1, ..., 1.0: 11 publications; each triggers both sinks once.
  CHECK(seen.size() == 11);
  CHECK(test::Sink::received == 22);
  CHECK(p.slot("dst")->steps() == 11);
  CHECK(st.end_time == from_seconds(1.0));
  CHECK(p.clock().now() == from_seconds(1.0));
  CHECK(seen.front().first == Time{0});
  CHECK(seen[1].first == std::chrono::milliseconds(100));
}

TEST_CASE("deterministic scheduler runs faster than real time") {
  auto b = build(R"(
components:
  - {name: src, component: t_source, params: {rate_hz: 1000}}
  - {name: dst, component: t_sink, remap: {in: out}}
)");
  auto sched = make_scheduler(b->pipeline->config().scheduler);
  RunStats st = sched->run(*b->pipeline, from_seconds(60.0));
  CHECK(b->pipeline->slot("src")->steps() == 60001);
  CHECK(st.wall_seconds < 60.0);
}

TEST_CASE("realtime scheduler: on-message components run, never re-entered") {
  auto b = build(R"(
clock: system
scheduler: {mode: realtime, threads: 2}
components:
  - {name: src, component: t_source, params: {rate_hz: 500}, priority: 5}
  - {name: slow, component: t_sink, remap: {in: out}, params: {work_us: 10000, depth: 1000}}
  - {name: fast, component: t_sink, remap: {in: out}, params: {depth: 1000}}
)");
  test::Sink::reentered = 0;
  test::Sink::received = 0;
  auto sched = make_scheduler(b->pipeline->config().scheduler);
  CHECK(sched->mode() == "realtime");
  RunStats st = sched->run(*b->pipeline, std::chrono::milliseconds(300));
  auto& p = *b->pipeline;
  CHECK(test::Sink::reentered == 0);
  const auto published = p.topic("out")->stats().published;
  CHECK(published > 50);
  // Every message reaches the fast sink; the slow one coalesces triggers but still drains its queue.
  const auto* fast_reader = p.topic("out")->readers()[1];
  CHECK(fast_reader->received() == published);
  // 10 ms per step: at most about 31 steps in 0.3 s, fewer than the messages it drained.
  CHECK(p.slot("slow")->steps() <= 32);
  CHECK(p.slot("slow")->steps() < published);
  CHECK(p.slot("slow")->steps() >= 5);
  CHECK(p.topic("out")->readers()[0]->received() == published);
  CHECK(st.wall_seconds >= 0.3);
}

TEST_CASE("realtime scheduler stops when asked from another thread") {
  auto b = build(R"(
clock: system
scheduler: {mode: realtime, threads: 1}
components:
  - {name: src, component: t_source, params: {rate_hz: 100}}
)");
  auto& p = *b->pipeline;
  std::thread stopper([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    p.request_stop();
  });
  auto sched = make_scheduler(p.config().scheduler);
  RunStats st = sched->run(p, Duration{0});
  stopper.join();
  CHECK(st.wall_seconds < 5.0);
  CHECK(p.slot("src")->state() == ComponentState::kStopped);
}

TEST_CASE("realtime scheduler: CPU affinity and SCHED_FIFO from the pipeline file") {
  test::Probe::cpus_seen = 0;
  test::Probe::policy = -1;
  cpu_set_t allowed;
  CPU_ZERO(&allowed);
  REQUIRE(sched_getaffinity(0, sizeof allowed, &allowed) == 0);
  int cpu = 0;
  while (cpu < 63 && !CPU_ISSET(cpu, &allowed)) ++cpu;
  REQUIRE(CPU_ISSET(cpu, &allowed));
  auto b = test::build(R"(
clock: system
scheduler:
  mode: realtime
  threads: 2
  realtime: {cpus: [)" + std::to_string(cpu) + R"(], fifo_priority: 5}
components:
  - {name: probe, component: t_probe}
)");
  auto& p = *b->pipeline;
  try {
    make_scheduler(p.config().scheduler)->run(p, from_seconds(0.3));
  } catch (const ConfigError& e) {
    // Without the privilege the run refuses to start and says why (tests/test_cli.cpp
    // checks that path with the capability dropped).
    CHECK(std::string(e.what()).find("CAP_SYS_NICE") != std::string::npos);
    CHECK(p.slot("probe")->steps() == 0);
    return;
  }
  CHECK(p.slot("probe")->steps() > 10);
  CHECK(test::Probe::cpus_seen.load() == (std::uint64_t{1} << cpu));  // that CPU only
  CHECK(test::Probe::policy.load() == SCHED_FIFO);
  CHECK(test::Probe::priority.load() == 5);
}

TEST_CASE("realtime scheduler: a CPU this process may not use is refused before anything starts") {
  auto b = test::build(R"(
clock: system
scheduler: {mode: realtime, realtime: {cpus: [1000]}}
components:
  - {name: probe, component: t_probe}
)");
  auto& p = *b->pipeline;
  CHECK_THROWS_WITH(make_scheduler(p.config().scheduler)->run(p, from_seconds(0.1)),
                    Catch::Contains("test.yaml:3:39: scheduler.realtime.cpus: CPU 1000 is not available to this process"));
  CHECK(p.slot("probe")->steps() == 0);
}

TEST_CASE("an on-message trigger with a timeout steps once its input falls silent, and only then") {
  // src publishes at 10 Hz until its injected silence at 0.5 s (steps at 0 .. 0.4).
  const std::string base = R"(
components:
  - {name: src, component: t_source, params: {rate_hz: 10}, inject_fault: {after_ms: 450, mode: silence}}
)";
  SECTION("deterministic") {
    auto b = build(base + "  - {name: dst, component: t_sink, remap: {in: out}, trigger: {on_message: in, timeout_ms: 150}}\n");
    auto& p = *b->pipeline;
    CHECK(p.slot("dst")->trigger().str() == "on message 'in' or after 150 ms without");
    make_scheduler(p.config().scheduler)->run(p, from_seconds(1.0));
    CHECK(p.slot("src")->steps() == 5);
    // 5 on messages (a timeout never fires while they come every 0.1 s), then at 0.55,
    // 0.70, 0.85 and 1.0 s.
    CHECK(p.slot("dst")->steps() == 9);
  }
  SECTION("deterministic, without a timeout") {
    auto b = build(base + "  - {name: dst, component: t_sink, remap: {in: out}}\n");
    make_scheduler(b->pipeline->config().scheduler)->run(*b->pipeline, from_seconds(1.0));
    CHECK(b->pipeline->slot("dst")->steps() == 5);
  }
  SECTION("realtime") {
    // (inject_fault is for simulated runs: here the source stops after 5 messages itself)
    auto b = build(R"(
clock: system
scheduler: {mode: realtime, threads: 2}
components:
  - {name: src, component: t_source, params: {rate_hz: 10, max_messages: 5}}
  - {name: dst, component: t_sink, remap: {in: out}, trigger: {on_message: in, timeout_ms: 150}}
)");
    auto& p = *b->pipeline;
    make_scheduler(p.config().scheduler)->run(p, std::chrono::milliseconds(1000));
    // 5 on messages (0 .. 0.4 s), then one step per 150 ms of the remaining ~0.6 s (none in
    // between the messages); the last one may fall just past the end.
    CHECK(p.slot("dst")->steps() >= 5 + 3);
    CHECK(p.slot("dst")->steps() <= 5 + 4);
  }
}

TEST_CASE("inject_fault: throw makes every step from then on a fault under the component's policy") {
  auto b = build(R"(
components:
  - {name: src, component: t_source, params: {rate_hz: 10}, inject_fault: {after_ms: 300, mode: throw}, on_error: {policy: disable}}
)");
  auto& p = *b->pipeline;
  make_scheduler(p.config().scheduler)->run(p, from_seconds(1.0));
  CHECK(p.slot("src")->steps() == 3);
  CHECK(p.slot("src")->state() == ComponentState::kDisabled);
  CHECK(p.slot("src")->last_error().find("injected fault") != std::string::npos);
}
