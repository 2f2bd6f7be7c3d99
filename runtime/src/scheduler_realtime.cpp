// Realtime scheduler: worker threads, a timer thread for periodic triggers, and
// per-component strands (a component is queued at most once and never runs twice at once).
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/resource.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <condition_variable>
#include <cstring>
#include <mutex>
#include <system_error>
#include <thread>

#include <spdlog/spdlog.h>

#include "onestack/runtime/scheduler.hpp"
#include "scheduler_internal.hpp"

namespace onestack::runtime {

std::string internal::trigger_topic(const ComponentSlot& slot) { return slot.input_topic(slot.trigger().port); }

void internal::detach_triggers(Pipeline& p) {
  for (auto* t : p.topics()) t->clear_triggers();
}

namespace {

using SteadyClock = std::chrono::steady_clock;

std::string rlimit_text(int resource) {
  rlimit l{};
  if (getrlimit(resource, &l) != 0) return "?";
  return l.rlim_cur == RLIM_INFINITY ? "unlimited" : std::to_string(l.rlim_cur);
}

}  // namespace

std::string internal::set_fifo_priority(pthread_t t, int fifo_priority, int priority_above) {
  if (fifo_priority <= 0) return "";
  sched_param sp{};
  sp.sched_priority = std::min(99, fifo_priority + priority_above);
  if (int rc = pthread_setschedparam(t, SCHED_FIFO, &sp); rc != 0)
    return "scheduler.realtime.fifo_priority: SCHED_FIFO priority " + std::to_string(sp.sched_priority) +
           " refused: " + std::strerror(rc) + " (needs CAP_SYS_NICE or an RLIMIT_RTPRIO of at least " +
           std::to_string(sp.sched_priority) + "; ulimit -r is " + rlimit_text(RLIMIT_RTPRIO) +
           "; in a container, also real-time time in its cgroup: cpu.rt_runtime_us)";
  return "";
}

namespace {

// CPU affinity and SCHED_FIFO for one of the scheduler's threads; "" or what went wrong.
std::string apply_thread_settings(pthread_t t, const SchedulerConfig& c, int priority_above = 0) {
  if (!c.cpus.empty()) {
    cpu_set_t set;
    CPU_ZERO(&set);
    for (int cpu : c.cpus) CPU_SET(cpu, &set);
    if (int rc = pthread_setaffinity_np(t, sizeof set, &set); rc != 0)
      return "scheduler.realtime.cpus: setting the CPU affinity failed: " + std::string(std::strerror(rc));
  }
  return internal::set_fifo_priority(t, c.fifo_priority, priority_above);
}

// Checks the real-time settings before anything starts: the CPUs exist for this process,
// the privilege for SCHED_FIFO is there (tried on a probe thread), memory locks.
// Returns true if memory was locked (the caller unlocks it after the run).
bool prepare_realtime(const SchedulerConfig& c) {
  if (!c.cpus.empty()) {
    cpu_set_t allowed;
    CPU_ZERO(&allowed);
    if (sched_getaffinity(0, sizeof allowed, &allowed) == 0) {
      std::string list;
      for (int i = 0; i < CPU_SETSIZE; ++i)
        if (CPU_ISSET(i, &allowed)) list += (list.empty() ? "" : ",") + std::to_string(i);
      for (int cpu : c.cpus)
        if (!CPU_ISSET(cpu, &allowed))
          throw ConfigError(c.realtime_where, "scheduler.realtime.cpus: CPU " + std::to_string(cpu) +
                                                  " is not available to this process (allowed: " + list + ")");
    }
  }
  if (c.fifo_priority > 0 || !c.cpus.empty()) {
    std::mutex m;
    std::condition_variable cv;
    bool go = false;
    std::thread probe([&] {
      std::unique_lock lock(m);
      cv.wait(lock, [&] { return go; });
    });
    const std::string error = apply_thread_settings(probe.native_handle(), c, c.fifo_priority > 0 ? 1 : 0);
    {
      std::lock_guard lock(m);
      go = true;
    }
    cv.notify_all();
    probe.join();
    if (!error.empty()) throw ConfigError(c.realtime_where, error);
  }
  if (c.lock_memory && mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
    const int e = errno;
    throw ConfigError(c.realtime_where, "scheduler.realtime.lock_memory: mlockall failed: " + std::string(std::strerror(e)) +
                                            " (needs CAP_IPC_LOCK or a large enough RLIMIT_MEMLOCK; ulimit -l is " +
                                            rlimit_text(RLIMIT_MEMLOCK) + " bytes)");
  }
  return c.lock_memory;
}

// One run's state. Workers hold it by shared_ptr: a worker stuck in a hung step is left
// behind at the end of the run and may still touch it when (if) the step returns.
class Core : public std::enable_shared_from_this<Core> {
 public:
  explicit Core(SchedulerConfig cfg) : cfg_(std::move(cfg)) {}

  RunStats run(Pipeline& pipeline, Duration duration) {
    const auto wall0 = SteadyClock::now();
    const auto& slots = pipeline.slots();
    const std::size_t n = slots.size();
    pipeline_ = &pipeline;
    queued_.assign(n, 0);
    running_.assign(n, 0);
    again_.assign(n, 0);
    last_step_.assign(n, SteadyClock::now());
    ready_.clear();
    ready_.reserve(n);
    rank_.assign(n, 0);
    const auto order = internal::priority_order(pipeline);
    for (std::size_t r = 0; r < order.size(); ++r) rank_[order[r]] = r;
    stop_ = false;

    // Checked before anything is attached or started: a refusal leaves nothing behind.
    const bool locked = prepare_realtime(cfg_);
    // The sinks live with the run's state: a step left behind may still publish.
    for (std::size_t i = 0; i < n; ++i) {
      if (slots[i]->trigger().kind != Trigger::Kind::kOnMessage) continue;
      auto s = std::make_unique<Sink>();
      s->self = this;
      s->slot = i;
      pipeline.topic(internal::trigger_topic(*slots[i]))->add_trigger(s.get());
      sinks_.push_back(std::move(s));
    }

    pipeline.start();
    std::vector<std::thread> workers;
    worker_done_.assign(static_cast<std::size_t>(cfg_.threads), 0);
    std::thread timer;
    try {
      for (int w = 0; w < cfg_.threads; ++w) {
        workers.emplace_back([core = shared_from_this(), w] {
          core->apply_settings(0);
          core->worker();
          std::lock_guard lock(core->mutex_);
          core->worker_done_[static_cast<std::size_t>(w)] = 1;
          --core->alive_;
          core->done_cv_.notify_all();
        });
        std::lock_guard lock(mutex_);
        ++alive_;
      }
      // One above the workers: a busy worker on the same CPU does not hold back the ticks.
      timer = std::thread([this, &slots, n] {
        apply_settings(1);
        timer_loop(slots, n);
      });
    } catch (const std::system_error& e) {  // e.g. thread stacks beyond a locked-memory limit
      {
        std::lock_guard lock(mutex_);
        stop_ = true;
      }
      ready_cv_.notify_all();
      for (auto& w : workers) w.join();
      pipeline.stop();
      internal::detach_triggers(pipeline);
      if (locked) munlockall();
      throw ConfigError(cfg_.realtime_where, std::string("the realtime scheduler could not start its threads: ") + e.what() +
                                                 (locked ? " (with lock_memory the thread stacks count against RLIMIT_MEMLOCK)" : ""));
    }

    const auto deadline = duration.count() > 0 ? wall0 + duration : SteadyClock::time_point::max();
    {
      std::unique_lock lock(mutex_);
      while (!pipeline.stop_requested() && SteadyClock::now() < deadline) {
        auto wake = std::min(deadline, SteadyClock::now() + std::chrono::milliseconds(20));
        done_cv_.wait_until(lock, wake);
      }
      stop_ = true;
    }
    ready_cv_.notify_all();
    timer_cv_.notify_all();
    timer.join();
    // Workers finish their current step; one still inside after the exit grace is left
    // behind (the watchdog's last resort comes a margin later).
    RunStats stats;
    {
      std::unique_lock lock(mutex_);
      done_cv_.wait_for(lock, pipeline.config().watchdog.exit_grace, [this] { return alive_ == 0; });
      for (std::size_t i = 0; i < n; ++i)
        if (running_[i]) stats.abandoned.push_back(slots[i]->name());
    }
    for (std::size_t w = 0; w < workers.size(); ++w) {
      bool done = false;
      {
        std::lock_guard lock(mutex_);
        done = worker_done_[w] != 0;
      }
      if (done) workers[w].join();
      else workers[w].detach();
    }
    pipeline.stop();
    // With a step left behind the triggers stay: it may still publish into them (the
    // sinks live as long as that worker); the pipeline is not to be run again.
    if (stats.abandoned.empty()) internal::detach_triggers(pipeline);
    if (locked) munlockall();
    stats.events = executed_.load();
    stats.missed_ticks = missed_.load();
    stats.end_time = pipeline.clock().now();
    stats.wall_seconds = std::chrono::duration<double>(SteadyClock::now() - wall0).count();
    return stats;
  }

  // On each of the run's threads before its first step (the probe passed, so this
  // succeeds unless the limits changed meanwhile).
  void apply_settings(int priority_above) {
    if (const std::string e = apply_thread_settings(pthread_self(), cfg_, priority_above); !e.empty())
      spdlog::error("{}", e);
  }

  void notify(std::size_t i) {
    bool wake = false;
    {
      std::lock_guard lock(mutex_);
      if (running_[i]) {
        again_[i] = 1;
      } else if (!queued_[i]) {
        push_ready(i);
        wake = claim_sleeper();
      }
    }
    if (wake) ready_cv_.notify_one();
  }

 private:
  // True if a sleeping worker should be woken for one more ready component: only as
  // many wake-ups as there are sleepers not already being woken (mutex held).
  bool claim_sleeper() {
    if (sleepers_ - waking_ <= 0) return false;
    ++waking_;
    return true;
  }

  void push_ready(std::size_t i) {  // mutex held
    queued_[i] = 1;
    ready_.push_back(i);
    std::push_heap(ready_.begin(), ready_.end(), [this](std::size_t a, std::size_t b) { return rank_[a] > rank_[b]; });
    ready_count_.fetch_add(1, std::memory_order_release);
  }

  void worker() {
    std::unique_lock lock(mutex_);
    while (true) {
      if (stop_) return;
      if (ready_.empty()) {
        // Spin briefly before sleeping: a wake-up through the kernel costs more than the hop.
        lock.unlock();
        const auto spin_until = SteadyClock::now() + cfg_.spin;
        while (ready_count_.load(std::memory_order_acquire) == 0 && SteadyClock::now() < spin_until && !stop_flag())
          ;
        lock.lock();
        if (ready_.empty() && !stop_) {
          ++sleepers_;
          ready_cv_.wait(lock, [this] { return stop_ || !ready_.empty(); });
          --sleepers_;
          if (waking_ > 0) --waking_;
        }
        continue;
      }
      std::pop_heap(ready_.begin(), ready_.end(), [this](std::size_t a, std::size_t b) { return rank_[a] > rank_[b]; });
      const std::size_t i = ready_.back();
      ready_.pop_back();
      ready_count_.fetch_sub(1, std::memory_order_release);
      queued_[i] = 0;
      running_[i] = 1;
      lock.unlock();
      pipeline_->slots()[i]->execute();
      executed_.fetch_add(1, std::memory_order_relaxed);
      lock.lock();
      running_[i] = 0;
      last_step_[i] = SteadyClock::now();
      if (again_[i]) {
        again_[i] = 0;
        push_ready(i);
      }
    }
  }

  bool stop_flag() const { return stop_ || pipeline_->stop_requested(); }

  void timer_loop(const std::vector<std::unique_ptr<ComponentSlot>>& slots, std::size_t n) {
    struct Timer {
      SteadyClock::time_point next;
      SteadyClock::duration period;
      std::size_t slot;
    };
    std::vector<Timer> timers;
    const auto t0 = SteadyClock::now();
    for (std::size_t i = 0; i < n; ++i)
      if (slots[i]->trigger().kind == Trigger::Kind::kPeriodic)
        timers.push_back({t0, std::chrono::duration_cast<SteadyClock::duration>(period_from_hz(slots[i]->trigger().rate_hz)), i});
    // On-message triggers with a timeout: queued once `timeout` has passed since their last
    // step ended while no message queued them.
    std::vector<std::pair<std::size_t, SteadyClock::duration>> timeouts;
    for (std::size_t i = 0; i < n; ++i) {
      const Trigger& t = slots[i]->trigger();
      if (t.kind == Trigger::Kind::kOnMessage && t.timeout.count() > 0)
        timeouts.emplace_back(i, std::chrono::duration_cast<SteadyClock::duration>(t.timeout));
    }
    std::unique_lock lock(mutex_);
    while (!stop_) {
      auto now = SteadyClock::now();
      auto next = SteadyClock::time_point::max();
      for (const auto& [i, timeout] : timeouts) {
        if (queued_[i] || running_[i]) continue;  // a step is coming; its end re-arms the timeout
        if (last_step_[i] + timeout <= now) {
          last_step_[i] = now;
          push_ready(i);
          if (claim_sleeper()) ready_cv_.notify_one();
        }
        next = std::min(next, last_step_[i] + timeout);
      }
      for (auto& t : timers) {
        if (t.next <= now) {
          if (running_[t.slot]) again_[t.slot] = 1;
          else if (!queued_[t.slot]) push_ready(t.slot);
          t.next += t.period;
          if (t.next <= now) {  // overrun: skip the missed ticks
            const auto missed = (now - t.next) / t.period + 1;
            missed_.fetch_add(static_cast<std::uint64_t>(missed));
            t.next += t.period * missed;
          }
          if (claim_sleeper()) ready_cv_.notify_one();
        }
        next = std::min(next, t.next);
      }
      timer_cv_.wait_until(lock, std::min(next, SteadyClock::now() + std::chrono::milliseconds(50)));
    }
  }

  SchedulerConfig cfg_;
  Pipeline* pipeline_ = nullptr;
  std::mutex mutex_;
  std::condition_variable ready_cv_, timer_cv_, done_cv_;
  std::vector<std::size_t> ready_;
  std::vector<std::size_t> rank_;
  std::vector<char> queued_, running_, again_;
  std::vector<SteadyClock::time_point> last_step_;  // when each slot's last step ended (timeouts)
  std::atomic<std::size_t> ready_count_{0};
  std::vector<char> worker_done_;
  int alive_ = 0;
  struct Sink final : TriggerSink {
    Core* self;
    std::size_t slot;
    void on_message() override { self->notify(slot); }
  };
  std::vector<std::unique_ptr<Sink>> sinks_;
  int sleepers_ = 0;
  int waking_ = 0;  // notified sleepers that have not woken yet
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> executed_{0}, missed_{0};
};

class RealtimeScheduler final : public Scheduler {
 public:
  explicit RealtimeScheduler(SchedulerConfig cfg) : cfg_(std::move(cfg)) {}
  std::string mode() const override { return "realtime"; }
  RunStats run(Pipeline& pipeline, Duration duration) override {
    return std::make_shared<Core>(cfg_)->run(pipeline, duration);
  }

 private:
  SchedulerConfig cfg_;
};

}  // namespace

std::unique_ptr<Scheduler> internal::make_realtime(const SchedulerConfig& c) {
  return std::make_unique<RealtimeScheduler>(c);
}

std::unique_ptr<Scheduler> make_scheduler(const SchedulerConfig& c) {
  if (c.mode == "deterministic") return internal::make_deterministic();
  if (c.mode == "realtime") return internal::make_realtime(c);
  throw ConfigError({}, "unknown scheduler mode '" + c.mode + "'");
}

}  // namespace onestack::runtime
