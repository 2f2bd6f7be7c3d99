#include "onestack/maneuver/resolver.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace onestack::maneuver {

Resolution resolve(const std::vector<Vote>& votes, double fallback) {
  Resolution r;
  std::vector<double> ends;
  resolve(votes, fallback, r, ends);
  return r;
}

void resolve(const std::vector<Vote>& votes, double fallback, Resolution& r, std::vector<double>& ends) {
  ends.clear();
  for (const auto& v : votes) {
    if (!std::isfinite(v.min) || !std::isfinite(v.max) || !std::isfinite(v.weight))
      throw std::invalid_argument(std::string("trait '") + v.trait + "': its vote is not finite");
    if (!(v.min < v.max))
      throw std::invalid_argument(std::string("trait '") + v.trait + "': its vote's min (" + std::to_string(v.min) +
                                  ") is not below its max (" + std::to_string(v.max) + ")");
    ends.push_back(v.min);
    ends.push_back(v.max);
  }
  std::sort(ends.begin(), ends.end());
  ends.erase(std::unique(ends.begin(), ends.end()), ends.end());
  r.segments.clear();
  r.decided = false;
  r.value = fallback;
  // 1 and 2: the disjoint intervals between consecutive endpoints, each with the summed
  // weight of the votes covering it.
  for (std::size_t i = 0; i + 1 < ends.size(); ++i) {
    Resolution::Segment s{ends[i], ends[i + 1], 0.0};
    for (const auto& v : votes)
      if (v.min <= s.lo && v.max >= s.hi) s.weight += v.weight;
    r.segments.push_back(s);
  }
  // 3: the sign change, searched upwards.
  const Resolution::Segment* last_positive = nullptr;
  for (const auto& s : r.segments) {
    if (s.weight > 0) {
      last_positive = &s;
    } else if (s.weight < 0) {
      r.decided = true;
      r.value = last_positive ? last_positive->hi : r.segments.front().lo;
      return;
    }
  }
  if (last_positive) {
    r.decided = true;
    r.value = last_positive->hi;
  }
}

}  // namespace onestack::maneuver
