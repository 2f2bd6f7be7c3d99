#include "savgol.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace onestack::sim {

namespace {
// Weights w such that sum_j w_j x_j is the deriv-th derivative, at `at`, of the
// least-squares polynomial of `order` through samples at positions `pos`:
// w = A (A^T A)^-1 e, with A the Vandermonde matrix and e the derivative row at `at`.
std::vector<double> weights(const std::vector<double>& pos, int order, int deriv, double at) {
  const int n = static_cast<int>(pos.size()), m = order + 1;
  std::vector<std::vector<double>> a(n, std::vector<double>(m));
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < m; ++k) a[i][k] = std::pow(pos[i], k);
  std::vector<double> e(m, 0.0);
  for (int k = deriv; k < m; ++k) {
    double f = 1;
    for (int q = 0; q < deriv; ++q) f *= k - q;
    e[k] = f * std::pow(at, k - deriv);
  }
  // Solve (A^T A) z = e by Gaussian elimination with partial pivoting (m <= 4 here).
  std::vector<std::vector<double>> g(m, std::vector<double>(m + 1, 0.0));
  for (int r = 0; r < m; ++r) {
    for (int c = 0; c < m; ++c)
      for (int i = 0; i < n; ++i) g[r][c] += a[i][r] * a[i][c];
    g[r][m] = e[r];
  }
  for (int c = 0; c < m; ++c) {
    int piv = c;
    for (int r = c + 1; r < m; ++r)
      if (std::abs(g[r][c]) > std::abs(g[piv][c])) piv = r;
    std::swap(g[c], g[piv]);
    if (g[c][c] == 0) throw std::invalid_argument("savgol: singular fit");
    for (int r = 0; r < m; ++r) {
      if (r == c) continue;
      const double f = g[r][c] / g[c][c];
      for (int k = c; k <= m; ++k) g[r][k] -= f * g[c][k];
    }
  }
  std::vector<double> w(n, 0.0);
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < m; ++k) w[i] += a[i][k] * g[k][m] / g[k][k];
  return w;
}

double round8(double v) { return std::round(v * 1e8) / 1e8; }
}  // namespace

std::vector<double> savgol(const std::vector<double>& x, int window, int order, int deriv, double delta) {
  const int n = static_cast<int>(x.size());
  if (n == 0) return {};
  const int w = std::min(window, n);
  if (order >= w) throw std::invalid_argument("savgol: polynomial order must be less than the window (" + std::to_string(w) + ")");
  if (deriv > order) throw std::invalid_argument("savgol: derivative order above the polynomial order");
  if (!(delta > 0)) throw std::invalid_argument("savgol: sample spacing must be positive");
  const double scale = std::pow(delta, -deriv);
  std::vector<double> y(n, 0.0);
  const int half = w / 2;
  // Interior: window positions relative to the sample; an even window is i-half+1 .. i+half
  // with the fit evaluated at +0.5 (scipy's pos = half - 0.5 for even windows).
  const bool even = w % 2 == 0;
  const int lo = even ? -half + 1 : -half;
  std::vector<double> rel;
  for (int j = 0; j < w; ++j) rel.push_back(lo + j);
  const std::vector<double> c = weights(rel, order, deriv, even ? 0.5 : 0.0);
  for (int i = half; i < n - half; ++i) {
    double acc = 0;
    for (int j = 0; j < w; ++j) acc += c[j] * x[i + lo + j];
    y[i] = acc * scale;
  }
  // Edges: fit the first (last) w samples, evaluate on the grid.
  std::vector<double> grid;
  for (int j = 0; j < w; ++j) grid.push_back(j);
  for (int i = 0; i < half && i < n; ++i) {
    const std::vector<double> ws = weights(grid, order, deriv, i);
    const std::vector<double> we = weights(grid, order, deriv, w - half + i);
    double a = 0, b = 0;
    for (int j = 0; j < w; ++j) a += ws[j] * x[j], b += we[j] * x[n - w + j];
    y[i] = a * scale;
    y[n - half + i] = b * scale;
  }
  for (auto& v : y) v = round8(v);
  return y;
}

}  // namespace onestack::sim
