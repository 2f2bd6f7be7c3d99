#pragma once
// OSPA distance (Schuhmacher, Vo & Vo, IEEE TSP 2008) between two sets of 2-D points, with
// cut-off c and order p, over an optimal assignment (Hungarian method with potentials).
// Used by the tracker's tests and by the simulator's perception evaluation.
#include <algorithm>
#include <cmath>
#include <limits>
#include <span>
#include <vector>

#include "onestack/msgs/geometry.hpp"

namespace onestack::metrics {

// Minimum total cost of assigning each of n rows to a distinct one of m >= n columns
// (cost row-major n x m).
inline double assignment_cost(const std::vector<double>& cost, std::size_t n, std::size_t m) {
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> u(n + 1, 0), v(m + 1, 0), minv(m + 1);
  std::vector<std::size_t> match(m + 1, 0), way(m + 1, 0);
  std::vector<char> done(m + 1);
  for (std::size_t i = 1; i <= n; ++i) {
    match[0] = i;
    std::size_t j0 = 0;
    std::fill(minv.begin(), minv.end(), inf);
    std::fill(done.begin(), done.end(), 0);
    do {
      done[j0] = 1;
      const std::size_t i0 = match[j0];
      double delta = inf;
      std::size_t j1 = 0;
      for (std::size_t j = 1; j <= m; ++j) {
        if (done[j]) continue;
        const double cur = cost[(i0 - 1) * m + (j - 1)] - u[i0] - v[j];
        if (cur < minv[j]) minv[j] = cur, way[j] = j0;
        if (minv[j] < delta) delta = minv[j], j1 = j;
      }
      for (std::size_t j = 0; j <= m; ++j) {
        if (done[j]) u[match[j]] += delta, v[j] -= delta;
        else minv[j] -= delta;
      }
      j0 = j1;
    } while (match[j0] != 0);
    do {
      const std::size_t j1 = way[j0];
      match[j0] = match[j1];
      j0 = j1;
    } while (j0);
  }
  double total = 0;
  for (std::size_t j = 1; j <= m; ++j)
    if (match[j]) total += cost[(match[j] - 1) * m + (j - 1)];
  return total;
}

// 0 for two empty sets, c when exactly one is empty.
inline double ospa(std::span<const msgs::Point2> a, std::span<const msgs::Point2> b, double c, double p) {
  if (a.empty() && b.empty()) return 0;
  if (a.empty() || b.empty()) return c;
  if (a.size() > b.size()) std::swap(a, b);
  const std::size_t n = a.size(), m = b.size();
  std::vector<double> cost(n * m);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < m; ++j) cost[i * m + j] = std::pow(std::min(c, std::hypot(a[i].x - b[j].x, a[i].y - b[j].y)), p);
  const double total = assignment_cost(cost, n, m) + std::pow(c, p) * static_cast<double>(m - n);
  return std::pow(total / static_cast<double>(m), 1 / p);
}

}  // namespace onestack::metrics
