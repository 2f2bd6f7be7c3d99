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
  n_ = static_cast<int>(std::ceil(p_.size / p_.resolution));
  cells_.assign(static_cast<std::size_t>(n_) * n_, Grid::kUnknown);
  // Inflation kernel: cost by distance from a lethal cell (costmap_2d's formula), with the
  // decay chosen so the cost is 128 at the circumscribed radius.
  const double span = p_.circumscribed_radius - p_.inscribed_radius;
  const double k = span > 1e-6 ? std::log(252.0 / 128.0) / span : 10.0;
  const int reach = static_cast<int>(std::ceil(p_.inflation_radius / p_.resolution));
  for (int dy = -reach; dy <= reach; ++dy)
    for (int dx = -reach; dx <= reach; ++dx) {
      if (dx == 0 && dy == 0) continue;
      const double d = std::hypot(dx, dy) * p_.resolution;
      if (d >= p_.inflation_radius) continue;
      const std::uint8_t cost = d <= p_.inscribed_radius ? Grid::kInscribed
                                                         : static_cast<std::uint8_t>(std::lround(252.0 * std::exp(-k * (d - p_.inscribed_radius))));
      if (cost > 0) kernel_.push_back({dx, dy, cost});
    }
}

void RollingCostmap::clear_ray(double sx, double sy, double ex, double ey, bool include_end) {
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

void RollingCostmap::update(double ego_x, double ego_y, std::span<const SensorRays> sensors) {
  // The window snaps to whole cells so that the grid does not smear as the ego moves.
  ox_ = std::floor(ego_x / p_.resolution) * p_.resolution - n_ / 2 * p_.resolution;
  oy_ = std::floor(ego_y / p_.resolution) * p_.resolution - n_ / 2 * p_.resolution;
  std::fill(cells_.begin(), cells_.end(), Grid::kUnknown);
  lethal_.clear();
  // Clearing first (every sensor), then marking, so a lethal cell wins over a free one.
  for (const auto& s : sensors) {
    const RangeImage& img = *s.image;
    const int cols = img.cols();
    col_obstacle_.assign(static_cast<std::size_t>(cols), 1e30f);
    col_ground_.assign(static_cast<std::size_t>(cols), 0.f);
    for (std::size_t i = 0; i < s.points.size(); ++i) {
      const std::int32_t px = img.pixel_of(i);
      if (px == RangeImage::kEmpty) continue;
      const auto& p = s.points[i];
      const float r = std::sqrt(p.x * p.x + p.y * p.y);
      const int c = px % cols;
      if (s.ground[i]) col_ground_[c] = std::max(col_ground_[c], r);
      else if (p.z + s.height <= p_.max_obstacle_height) col_obstacle_[c] = std::min(col_obstacle_[c], r);
    }
    const double cy = std::cos(s.yaw), sy = std::sin(s.yaw);
    for (std::size_t i = 0; i < s.points.size(); ++i) {
      // one ray per column: through the column's nearest obstacle, else its farthest ground
      const std::int32_t px = img.pixel_of(i);
      if (px == RangeImage::kEmpty) continue;
      const int c = px % cols;
      const auto& p = s.points[i];
      const float r = std::sqrt(p.x * p.x + p.y * p.y);
      const bool obstacle = col_obstacle_[c] < 1e29f;
      const float target = obstacle ? col_obstacle_[c] : col_ground_[c];
      if (target <= 0 || r != target) continue;
      col_obstacle_[c] = col_ground_[c] = -1.f;  // this column is done
      const double wx = s.x + p.x * cy - p.y * sy, wy = s.y + p.x * sy + p.y * cy;
      clear_ray(s.x, s.y, wx, wy, !obstacle);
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

void RollingCostmap::inflate() {
  // Inflation writes on free cells only: unknown stays unknown, lethal stays lethal.
  for (const auto idx : lethal_) {
    const int x = static_cast<int>(idx % n_), y = static_cast<int>(idx / n_);
    for (const auto& k : kernel_) {
      const int gx = x + k.dx, gy = y + k.dy;
      if (gx < 0 || gy < 0 || gx >= n_ || gy >= n_) continue;
      auto& cell = cells_[static_cast<std::size_t>(gy) * n_ + gx];
      if (cell < k.cost) cell = k.cost;  // k.cost <= 253: never over lethal (254) or unknown (255)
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
