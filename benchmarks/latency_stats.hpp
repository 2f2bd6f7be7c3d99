#pragma once
// Median / p99 / max of a set of latencies (the benchmarks' one summary).
#include <algorithm>
#include <cstddef>
#include <vector>

namespace onestack::bench {

struct LatencyStats {
  double median = 0, p99 = 0, max = 0;
  std::size_t n = 0;
};

inline LatencyStats latency_stats(std::vector<double> v) {
  LatencyStats s;
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  s.n = v.size();
  s.median = v[v.size() / 2];
  s.p99 = v[std::min(v.size() - 1, v.size() * 99 / 100)];
  s.max = v.back();
  return s;
}

}  // namespace onestack::bench
