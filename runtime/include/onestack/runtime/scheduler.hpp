#pragma once
// Schedulers run a built pipeline. Both honour the same contract: a component's steps
// never overlap, periodic triggers follow the pipeline's clock, an on-message trigger
// runs the component after a publication on its trigger topic (coalesced: one pending
// run per component, the step drains its readers).
//  - deterministic: a discrete-event loop on simulated time; events ordered by
//    (time, sequence); same inputs and seed give bit-identical outputs; as fast as the CPU.
//  - realtime: worker threads, system clock, ready components ordered by priority.
#include <memory>
#include <string>
#include <vector>

#include "onestack/runtime/pipeline.hpp"

namespace onestack::runtime {

struct RunStats {
  std::uint64_t events = 0;         // steps executed
  std::uint64_t missed_ticks = 0;   // realtime: periodic deadlines skipped on overrun
  Time end_time{0};
  double wall_seconds = 0.0;
  // realtime: components whose step had not returned when the run ended (hung). Their
  // threads are left behind: end the process rather than destroying the pipeline.
  std::vector<std::string> abandoned;
};

class Scheduler {
 public:
  virtual ~Scheduler() = default;
  // Starts the pipeline, runs for `duration` of pipeline time (or until stop is
  // requested when duration <= 0), stops the pipeline.
  virtual RunStats run(Pipeline& pipeline, Duration duration) = 0;
  virtual std::string mode() const = 0;
};

std::unique_ptr<Scheduler> make_scheduler(const SchedulerConfig& config);

}  // namespace onestack::runtime
