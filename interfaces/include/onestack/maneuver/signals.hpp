#pragma once
// Stopping for a traffic light by its V2X SPaT phase (paper Sec. II-H): the one rule the
// maneuver stages share.
#include <algorithm>
#include <cstdint>

#include "onestack/msgs/v2x.hpp"

namespace onestack::maneuver {

// Must the vehicle stop at the stop line `d` m ahead for signal group `group`? Red and
// red-amber: yes; amber: when stopping there needs no more than `amber_decel` at speed `v`;
// any other phase, or no SPaT or no such group: no.
inline bool stop_for_signal(const msgs::V2xSpat* spat, std::uint32_t group, double v, double d, double amber_decel) {
  if (!spat) return false;
  for (const auto& s : spat->signals) {
    if (s.signal_group != group) continue;
    using P = msgs::SignalState::Phase;
    if (s.phase == P::kRed || s.phase == P::kRedAmber) return true;
    if (s.phase == P::kAmber) return v * v / (2 * std::max(0.1, d)) <= amber_decel;
    return false;
  }
  return false;
}

}  // namespace onestack::maneuver
