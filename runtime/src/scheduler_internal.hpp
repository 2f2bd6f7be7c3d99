#pragma once
// Pieces shared by the two schedulers (private to the runtime library).
#include <pthread.h>

#include <algorithm>
#include <memory>
#include <numeric>
#include <vector>

#include "onestack/runtime/scheduler.hpp"

namespace onestack::runtime::internal {

// Slots sorted by priority (higher first), config order within a priority.
inline std::vector<std::size_t> priority_order(const Pipeline& p) {
  std::vector<std::size_t> order(p.slots().size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return p.slots()[a]->priority() > p.slots()[b]->priority(); });
  return order;
}

// The topic a slot's on-message trigger listens to.
std::string trigger_topic(const ComponentSlot& slot);
// Removes the schedulers' trigger sinks from every topic after a run.
void detach_triggers(Pipeline& p);
// SCHED_FIFO at min(99, fifo_priority + priority_above) for thread `t` (nothing when
// fifo_priority is 0); "" or what went wrong, naming the key and the limits.
std::string set_fifo_priority(pthread_t t, int fifo_priority, int priority_above);

std::unique_ptr<Scheduler> make_deterministic();
std::unique_ptr<Scheduler> make_realtime(const SchedulerConfig& config);

}  // namespace onestack::runtime::internal
