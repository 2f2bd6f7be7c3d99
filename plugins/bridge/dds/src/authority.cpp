#include "authority.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace onestack::plugins::dds_bridge {

namespace {
std::string seconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g s", s);
  return buf;
}
}  // namespace

CommandAuthority::CommandAuthority(std::vector<std::string> allowed, double max_age_s)
    : allowed_(std::move(allowed)), last_(allowed_.size(), 0), max_age_(max_age_s) {
  if (!(max_age_s > 0) || !std::isfinite(max_age_s)) throw std::invalid_argument("max command age must be > 0");
}

std::string CommandAuthority::admit(const std::string& source, std::uint64_t sequence, std::optional<double> age_s,
                                    bool is_stop, std::uint64_t now_ns) {
  const auto it = std::find(allowed_.begin(), allowed_.end(), source);
  if (it == allowed_.end())
    return allowed_.empty() ? "source '" + source + "' refused: command_sources is empty (nobody may command)"
                            : "source '" + source + "' is not in command_sources";
  std::uint64_t& last = last_[static_cast<std::size_t>(it - allowed_.begin())];
  const auto max_age_ns = static_cast<std::uint64_t>(max_age_ * 1e9);
  const bool beyond_now = sequence > now_ns + max_age_ns;
  if (is_stop) {  // obeyed whatever its number or age; it only advances the count when in order
    if (sequence > last && !beyond_now) last = sequence;
    return "";
  }
  if (sequence == 0) return "sequence_number 0: a sender numbers its commands from 1";
  if (beyond_now)
    return "sequence_number " + std::to_string(sequence) +
           " is beyond the present in ns since the epoch (numbers count up from 1 or are send times)";
  if (sequence <= last)
    return "stale: sequence_number " + std::to_string(sequence) + " is not newer than " + std::to_string(last) +
           ", the last accepted from '" + source + "'";
  if (!age_s) return "no send time (DDS source timestamp): its age cannot be checked";
  if (*age_s > max_age_) return "stale: sent " + seconds(*age_s) + " ago (max_command_age " + seconds(max_age_) + ")";
  if (*age_s < -max_age_)
    return "stamped " + seconds(-*age_s) + " in the future (clocks apart by more than max_command_age)";
  last = sequence;
  return "";
}

}  // namespace onestack::plugins::dds_bridge
