// Discrete-event scheduler on simulated time: events ordered by (time, sequence).
#include <chrono>
#include <queue>

#include "onestack/runtime/scheduler.hpp"
#include "scheduler_internal.hpp"

namespace onestack::runtime {

namespace {

enum class EventKind : std::uint8_t { kPeriodic, kMessage, kTimeout };

struct Event {
  Time time;
  std::uint64_t seq;
  std::size_t slot;
  EventKind kind;
  std::int64_t tick;  // periodic: index of this tick
  bool operator>(const Event& o) const { return time != o.time ? time > o.time : seq > o.seq; }
};

class DeterministicScheduler final : public Scheduler {
 public:
  std::string mode() const override { return "deterministic"; }

  RunStats run(Pipeline& pipeline, Duration duration) override {
    SimulatedClock* clock = pipeline.simulated_clock();
    if (!clock) throw ConfigError({}, "the deterministic scheduler needs a simulated clock");
    const auto wall0 = std::chrono::steady_clock::now();
    const auto& slots = pipeline.slots();
    const std::vector<std::size_t> order = internal::priority_order(pipeline);
    std::vector<Event> storage;
    storage.reserve(3 * slots.size() + 16);  // per slot at most a periodic, a message and a timeout event
    std::priority_queue<Event, std::vector<Event>, std::greater<>> events(std::greater<>{}, std::move(storage));
    std::vector<char> pending(slots.size(), 0);
    std::uint64_t seq = 0;
    const Time t0 = clock->now();
    const Time end = duration.count() > 0 ? t0 + duration : Time::max();

    // On-message triggers push an event at the current simulated time (coalesced).
    struct Sink final : TriggerSink {
      std::function<void()> fn;
      void on_message() override { fn(); }
    };
    std::vector<std::unique_ptr<Sink>> sinks;
    for (std::size_t i = 0; i < slots.size(); ++i) {
      const Trigger& t = slots[i]->trigger();
      if (t.kind != Trigger::Kind::kOnMessage) continue;
      auto sink = std::make_unique<Sink>();
      sink->fn = [&, i]() {
        if (pending[i]) return;
        pending[i] = 1;
        events.push(Event{clock->now(), seq++, i, EventKind::kMessage, 0});
      };
      pipeline.topic(internal::trigger_topic(*slots[i]))->add_trigger(sink.get());
      sinks.push_back(std::move(sink));
    }
    for (std::size_t i : order)
      if (slots[i]->trigger().kind == Trigger::Kind::kPeriodic) events.push(Event{t0, seq++, i, EventKind::kPeriodic, 0});
    // On-message triggers with a timeout: at most one timeout event per component, due
    // `timeout` after its last step (or the start). When it comes due and the component has
    // stepped since, it is moved to the new due time; with a message pending it is dropped
    // (that step re-arms it); otherwise it steps the component.
    std::vector<Time> last_step(slots.size(), t0);
    std::vector<char> timeout_armed(slots.size(), 0);
    const auto arm_timeout = [&](std::size_t i) {
      const Trigger& t = slots[i]->trigger();
      if (t.kind != Trigger::Kind::kOnMessage || t.timeout.count() <= 0 || timeout_armed[i]) return;
      timeout_armed[i] = 1;
      events.push(Event{last_step[i] + t.timeout, seq++, i, EventKind::kTimeout, 0});
    };
    for (std::size_t i : order) arm_timeout(i);

    pipeline.start();
    RunStats stats;
    while (!events.empty() && !pipeline.stop_requested()) {
      Event e = events.top();
      if (e.time > end) break;
      events.pop();
      clock->set(e.time);
      ComponentSlot& s = *slots[e.slot];
      if (e.kind == EventKind::kTimeout) {
        timeout_armed[e.slot] = 0;
        if (pending[e.slot]) continue;  // a message steps it now
        if (last_step[e.slot] + s.trigger().timeout > e.time) {  // stepped meanwhile: due later
          arm_timeout(e.slot);
          continue;
        }
      }
      if (e.kind == EventKind::kPeriodic) {
        const Duration period = period_from_hz(s.trigger().rate_hz);
        events.push(Event{t0 + period * (e.tick + 1), seq++, e.slot, EventKind::kPeriodic, e.tick + 1});
      } else if (e.kind == EventKind::kMessage) {
        pending[e.slot] = 0;
      }
      s.execute();
      last_step[e.slot] = e.time;
      arm_timeout(e.slot);
      ++stats.events;
    }
    if (duration.count() > 0 && !pipeline.stop_requested()) clock->set(end);
    pipeline.stop();
    internal::detach_triggers(pipeline);
    stats.end_time = clock->now();
    stats.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    return stats;
  }
};

}  // namespace

std::unique_ptr<Scheduler> internal::make_deterministic() { return std::make_unique<DeterministicScheduler>(); }

}  // namespace onestack::runtime
