#pragma once
// The maneuver resolver (paper Sec. II-E, Fig. 3; docs/maneuver.md): traits vote intervals
// with weights on one maneuver quantity; the intervals are cut into disjoint ones, the
// weights summed per disjoint interval, and a linear search finds the sign change.
#include <string>
#include <vector>

namespace onestack::maneuver {

// One trait's vote on a quantity: reach into [min, max] (weight > 0) or stay below it
// (weight < 0).
struct Vote {
  double min = 0, max = 0;
  double weight = 0;
  const char* trait = "";  // who voted (errors and the report name it); a name that outlives the vote
};

struct Resolution {
  struct Segment {
    double lo = 0, hi = 0;
    double weight = 0;  // sum of the covering votes' weights
  };
  double value = 0;
  bool decided = false;           // false: no vote had weight here; value is the fallback
  std::vector<Segment> segments;  // the disjoint intervals, ascending (for the report)
};

// Throws std::invalid_argument naming the trait of a vote that is not finite or has
// min >= max.
Resolution resolve(const std::vector<Vote>& votes, double fallback);
// The same into `out`, with `ends` as scratch: both keep their capacity, so a caller that
// reuses them resolves without allocating once they have grown.
void resolve(const std::vector<Vote>& votes, double fallback, Resolution& out, std::vector<double>& ends);

}  // namespace onestack::maneuver
