#include "onestack/lidar/costmap.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace onestack::lidar {

using Grid = msgs::OccupancyGrid;

RollingCostmap::RollingCostmap(CostmapParams p) : p_(p) {
  if (!(p_.resolution > 0 && p_.size >= p_.resolution && p_.inscribed_radius >= 0 &&
        p_.circumscribed_radius >= p_.inscribed_radius && p_.inflation_radius >= p_.inscribed_radius))
    throw std::invalid_argument("costmap: need resolution > 0, size >= resolution, 0 <= inscribed <= circumscribed, inflation >= inscribed");
  if (p_.size / p_.resolution > 4000)
    throw std::invalid_argument("costmap: size / resolution is " + std::to_string(p_.size / p_.resolution) +
                                " cells a side; at most 4000 (a 16M-cell grid)");
  n_ = static_cast<int>(std::ceil(p_.size / p_.resolution));
  cells_.assign(static_cast<std::size_t>(n_) * n_, Grid::kUnknown);
  // Inflation: cost by distance from a lethal cell (costmap_2d's formula), with the decay
  // chosen so the cost is 128 at the circumscribed radius.
  const double span = p_.circumscribed_radius - p_.inscribed_radius;
  const double k = span > 1e-6 ? std::log(252.0 / 128.0) / span : 10.0;
  // cost by squared distance in cells (integers: cell centres)
  const int reach = static_cast<int>(std::ceil(p_.inflation_radius / p_.resolution));
  cost_of_d2_.assign(static_cast<std::size_t>(reach) * reach + 1, 0);
  const auto cells = static_cast<std::size_t>(n_) * n_;
  // Every cell may be lethal: the list never grows in a frame (4 bytes per cell).
  lethal_.reserve(cells);
  dist_.reserve(cells), line_.reserve(static_cast<std::size_t>(n_)), env_v_.reserve(static_cast<std::size_t>(n_) + 1),
      env_z_.reserve(static_cast<std::size_t>(n_) + 2);
  for (std::size_t d2 = 1; d2 < cost_of_d2_.size(); ++d2) {
    const double d = std::sqrt(static_cast<double>(d2)) * p_.resolution;
    if (d >= p_.inflation_radius) continue;
    cost_of_d2_[d2] = d <= p_.inscribed_radius ? Grid::kInscribed
                                               : static_cast<std::uint8_t>(std::lround(252.0 * std::exp(-k * (d - p_.inscribed_radius))));
  }
}

void RollingCostmap::clear_ray(double sx, double sy, double ex, double ey, bool include_end) {
  // Clip the ray to the window (Liang-Barsky); a ray leaving it ends at the edge, all of
  // whose cells it clears.
  const double lo_x = ox_, lo_y = oy_, hi_x = ox_ + n_ * p_.resolution - 1e-6, hi_y = oy_ + n_ * p_.resolution - 1e-6;
  double t0 = 0, t1 = 1;
  const double rdx = ex - sx, rdy = ey - sy;
  const double pq[4][2] = {{-rdx, sx - lo_x}, {rdx, hi_x - sx}, {-rdy, sy - lo_y}, {rdy, hi_y - sy}};
  for (const auto& [pp, q] : pq) {
    if (pp == 0) {
      if (q < 0) return;  // parallel to and outside an edge
      continue;
    }
    const double r = q / pp;
    if (pp < 0) t0 = std::max(t0, r);
    else t1 = std::min(t1, r);
  }
  if (t0 > t1) return;
  if (t1 < 1) include_end = true, ex = sx + t1 * rdx, ey = sy + t1 * rdy;
  if (t0 > 0) sx = sx + t0 * rdx, sy = sy + t0 * rdy;
  // Walk the cells from the sensor to the end point (exclusive unless include_end).
  const double fx = (sx - ox_) / p_.resolution, fy = (sy - oy_) / p_.resolution;
  const double tx = (ex - ox_) / p_.resolution, ty = (ey - oy_) / p_.resolution;
  int cx = static_cast<int>(std::floor(fx)), cy = static_cast<int>(std::floor(fy));
  const int endx = static_cast<int>(std::floor(tx)), endy = static_cast<int>(std::floor(ty));
  const double dx = tx - fx, dy = ty - fy;
  const int stepx = dx > 0 ? 1 : -1, stepy = dy > 0 ? 1 : -1;
  const double inv_x = dx != 0 ? std::abs(1 / dx) : 1e300, inv_y = dy != 0 ? std::abs(1 / dy) : 1e300;
  double tmx = dx != 0 ? ((stepx > 0 ? std::floor(fx) + 1 - fx : fx - std::floor(fx)) * inv_x) : 1e300;
  double tmy = dy != 0 ? ((stepy > 0 ? std::floor(fy) + 1 - fy : fy - std::floor(fy)) * inv_y) : 1e300;
  for (int guard = 0; guard < 4 * n_; ++guard) {
    const bool at_end = cx == endx && cy == endy;
    if (at_end && !include_end) return;
    if (cx >= 0 && cy >= 0 && cx < n_ && cy < n_) cells_[static_cast<std::size_t>(cy) * n_ + cx] = Grid::kFree;
    if (at_end) return;
    if (tmx < tmy) tmx += inv_x, cx += stepx;
    else tmy += inv_y, cy += stepy;
    if (tmx > 1 + inv_x && tmy > 1 + inv_y) return;  // passed the end (rounding)
  }
}

void RollingCostmap::update(double cx, double cy, std::span<const SensorRays> sensors) {
  // The window snaps to whole cells so that the grid does not smear as the ego moves.
  ox_ = std::floor(cx / p_.resolution) * p_.resolution - n_ / 2 * p_.resolution;
  oy_ = std::floor(cy / p_.resolution) * p_.resolution - n_ / 2 * p_.resolution;
  std::fill(cells_.begin(), cells_.end(), Grid::kUnknown);
  lethal_.clear();
  // Clearing first (every sensor), then marking, so a lethal cell wins over a free one.
  for (const auto& s : sensors) {
    const RangeImage& img = *s.image;
    const int cols = img.cols();
    // One ray per column: to the column's nearest obstacle return, else its farthest ground
    // return (in the sensor frame).
    col_obstacle_.assign(static_cast<std::size_t>(cols), 1e30f);
    col_ground_.assign(static_cast<std::size_t>(cols), 0.f);
    col_end_.assign(static_cast<std::size_t>(cols) * 2, 0.f);
    col_ground_end_.assign(static_cast<std::size_t>(cols) * 2, 0.f);
    for (std::size_t i = 0; i < s.points.size(); ++i) {
      const std::int32_t px = img.pixel_of(i);
      if (px == RangeImage::kEmpty) continue;
      const auto& p = s.points[i];
      const float r = std::sqrt(p.x * p.x + p.y * p.y);
      const auto c = static_cast<std::size_t>(px % cols);
      if (s.ground[i]) {
        if (r > col_ground_[c]) col_ground_[c] = r, col_ground_end_[2 * c] = p.x, col_ground_end_[2 * c + 1] = p.y;
      } else if (p.z + s.height <= p_.max_obstacle_height && r < col_obstacle_[c]) {
        col_obstacle_[c] = r, col_end_[2 * c] = p.x, col_end_[2 * c + 1] = p.y;
      }
    }
    col_range_.assign(static_cast<std::size_t>(cols), 0.f);
    for (std::size_t c = 0; c < static_cast<std::size_t>(cols); ++c) {
      if (col_obstacle_[c] < 1e29f) col_range_[c] = col_obstacle_[c];
      else if (col_ground_[c] > 0) col_range_[c] = col_ground_[c], col_end_[2 * c] = col_ground_end_[2 * c], col_end_[2 * c + 1] = col_ground_end_[2 * c + 1];
    }
    // Near the sensor neighbouring rays cross the same cells. A ray whose index has j
    // trailing zero bits starts where the coarser rays beside it (index +- 2^j, spaced
    // 2^(j+1) columns) stop covering every cell: at half a cell of spacing, or earlier if
    // one of them ends before that.
    const double step = std::max(1e-6, img.cols() > 0 ? 2 * 3.14159265358979 / cols : 1.0);
    const double az = s.az_step > 0 ? s.az_step : step;
    const double c0 = std::cos(s.yaw), s0 = std::sin(s.yaw);
    for (int k = 0; k < cols; ++k) {
      const float r = col_range_[static_cast<std::size_t>(k)];
      if (r <= 0) continue;
      double start = 0;
      if (k != 0) {
        const int span = k & -k;  // 2^j
        const auto side = [&](int q) -> float {
          if (q < 0 || q >= cols) {
            if (!img.wraps()) return 0.f;
            q = (q % cols + cols) % cols;
          }
          return col_range_[static_cast<std::size_t>(q)];
        };
        const double covered = 0.5 * p_.resolution / (2.0 * span * az);
        start = std::min({covered, static_cast<double>(side(k - span)), static_cast<double>(side(k + span))});
      }
      const bool obstacle = col_obstacle_[static_cast<std::size_t>(k)] < 1e29f;
      const double ex = col_end_[2 * static_cast<std::size_t>(k)], ey = col_end_[2 * static_cast<std::size_t>(k) + 1];
      if (start >= r) continue;
      const double f = start / r;
      const double wx = s.x + ex * c0 - ey * s0, wy = s.y + ex * s0 + ey * c0;
      clear_ray(s.x + f * (wx - s.x), s.y + f * (wy - s.y), wx, wy, !obstacle);
    }
  }
  for (const auto& s : sensors) {
    const double cy = std::cos(s.yaw), sy = std::sin(s.yaw);
    for (std::size_t i = 0; i < s.points.size(); ++i) {
      if (s.ground[i] || (!s.skip_mark.empty() && s.skip_mark[i])) continue;
      const auto& p = s.points[i];
      if (p.z + s.height > p_.max_obstacle_height) continue;
      const double wx = s.x + p.x * cy - p.y * sy, wy = s.y + p.x * sy + p.y * cy;
      const int gx = static_cast<int>(std::floor((wx - ox_) / p_.resolution)), gy = static_cast<int>(std::floor((wy - oy_) / p_.resolution));
      if (gx < 0 || gy < 0 || gx >= n_ || gy >= n_) continue;
      auto& cell = cells_[static_cast<std::size_t>(gy) * n_ + gx];
      if (cell != Grid::kLethal) cell = Grid::kLethal, lethal_.push_back(static_cast<std::uint32_t>(gy * n_ + gx));
    }
  }
  inflate();
}

namespace {
constexpr double kFar = 1e12;  // "no lethal cell": larger than any squared distance in cells
// Squared distance transform of one line (Felzenszwalb & Huttenlocher's lower envelope of
// parabolas): d[q] = min_p (q - p)^2 + f[p].
void distance_1d(const double* f, int n, std::ptrdiff_t stride, double* d, int* v, double* z) {
  int k = 0;
  v[0] = 0, z[0] = -kFar, z[1] = kFar;
  for (int q = 1; q < n; ++q) {
    double s = ((f[q * stride] + double(q) * q) - (f[v[k] * stride] + double(v[k]) * v[k])) / (2.0 * q - 2.0 * v[k]);
    while (s <= z[k]) {
      --k;
      s = ((f[q * stride] + double(q) * q) - (f[v[k] * stride] + double(v[k]) * v[k])) / (2.0 * q - 2.0 * v[k]);
    }
    ++k;
    v[k] = q, z[k] = s, z[k + 1] = kFar;
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < q) ++k;
    d[q] = double(q - v[k]) * (q - v[k]) + f[v[k] * stride];
  }
}
}  // namespace

void RollingCostmap::inflate() {
  // Exact Euclidean distance (in cells) to the nearest lethal cell over the part of the
  // window that lethal cells can reach, then costmap_2d's cost by distance. Inflation writes
  // on free cells only: unknown stays unknown, lethal stays lethal.
  if (lethal_.empty()) return;
  const int reach = static_cast<int>(std::ceil(p_.inflation_radius / p_.resolution));
  int x0 = n_, y0 = n_, x1 = -1, y1 = -1;
  for (const auto idx : lethal_) {
    const int x = static_cast<int>(idx % n_), y = static_cast<int>(idx / n_);
    x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
  }
  x0 = std::max(0, x0 - reach), y0 = std::max(0, y0 - reach), x1 = std::min(n_ - 1, x1 + reach), y1 = std::min(n_ - 1, y1 + reach);
  const int w = x1 - x0 + 1, h = y1 - y0 + 1;
  dist_.resize(static_cast<std::size_t>(w) * h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      dist_[static_cast<std::size_t>(y) * w + x] = cells_[static_cast<std::size_t>(y + y0) * n_ + (x + x0)] == Grid::kLethal ? 0 : kFar;
  const int longest = std::max(w, h);
  line_.resize(static_cast<std::size_t>(longest)), env_v_.resize(static_cast<std::size_t>(longest) + 1), env_z_.resize(static_cast<std::size_t>(longest) + 2);
  for (int x = 0; x < w; ++x) {  // columns
    distance_1d(&dist_[static_cast<std::size_t>(x)], h, w, line_.data(), env_v_.data(), env_z_.data());
    for (int y = 0; y < h; ++y) dist_[static_cast<std::size_t>(y) * w + x] = line_[static_cast<std::size_t>(y)];
  }
  for (int y = 0; y < h; ++y) {  // rows
    double* row = &dist_[static_cast<std::size_t>(y) * w];
    distance_1d(row, w, 1, line_.data(), env_v_.data(), env_z_.data());
    for (int x = 0; x < w; ++x) {
      auto& cell = cells_[static_cast<std::size_t>(y + y0) * n_ + (x + x0)];
      if (cell != Grid::kFree) continue;
      const double d2 = line_[static_cast<std::size_t>(x)];
      if (d2 < static_cast<double>(cost_of_d2_.size())) cell = cost_of_d2_[static_cast<std::size_t>(d2)];
    }
  }
}

std::uint8_t RollingCostmap::at_world(double x, double y) const {
  const int gx = static_cast<int>(std::floor((x - ox_) / p_.resolution)), gy = static_cast<int>(std::floor((y - oy_) / p_.resolution));
  if (gx < 0 || gy < 0 || gx >= n_ || gy >= n_) return Grid::kUnknown;
  return cells_[static_cast<std::size_t>(gy) * n_ + gx];
}

void RollingCostmap::to_message(msgs::OccupancyGrid& out) const {
  out.resolution = p_.resolution;
  out.width = out.height = static_cast<std::uint32_t>(n_);
  out.origin = {};
  out.origin.position = {ox_, oy_, 0};
  out.cells.assign(cells_.begin(), cells_.end());
}

}  // namespace onestack::lidar
