#pragma once
// Time and duration types of the runtime. Time is nanoseconds since the epoch of the
// injected clock (the Unix epoch for the system clock, scenario start for simulation).
#include <chrono>
#include <cstdint>

namespace onestack::runtime {

using Duration = std::chrono::nanoseconds;
using Time = std::chrono::nanoseconds;

constexpr Duration from_seconds(double s) {
  return Duration(static_cast<std::int64_t>(s * 1e9));
}
constexpr double to_seconds(Duration d) { return static_cast<double>(d.count()) * 1e-9; }
constexpr Duration period_from_hz(double hz) { return from_seconds(1.0 / hz); }

}  // namespace onestack::runtime
