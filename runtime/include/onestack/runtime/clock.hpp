#pragma once
// The injected clock. Components read time only through Clock::now(); the scheduler
// owns the clock, so simulation and replay are exact and repeatable.
#include <atomic>
#include <memory>
#include <string>

#include "onestack/runtime/time.hpp"

namespace onestack::runtime {

class Clock {
 public:
  virtual ~Clock() = default;
  virtual Time now() const = 0;
  virtual bool is_simulated() const = 0;
  virtual std::string kind() const = 0;
};

// Wall time (CLOCK_REALTIME) for vehicles: stamps match the sensors' drivers.
class SystemClock final : public Clock {
 public:
  Time now() const override;
  bool is_simulated() const override { return false; }
  std::string kind() const override { return "system"; }
};

// Simulated time, advanced only by the scheduler that owns it.
class SimulatedClock final : public Clock {
 public:
  explicit SimulatedClock(Time start = Time{0}) : now_(start.count()) {}
  Time now() const override { return Time{now_.load(std::memory_order_acquire)}; }
  bool is_simulated() const override { return true; }
  std::string kind() const override { return "simulated"; }
  void set(Time t) { now_.store(t.count(), std::memory_order_release); }

 private:
  std::atomic<std::int64_t> now_;
};

std::unique_ptr<Clock> make_clock(const std::string& kind);  // "system" | "simulated"

}  // namespace onestack::runtime
