#include "onestack/lidar/range_image.hpp"

#include <cmath>

namespace onestack::lidar {

void RangeImage::build(const SensorLayout& layout, std::span<const Point> pts) {
  rows_ = layout.rows;
  cols_ = layout.cols;
  wraps_ = layout.wraps;
  up_ = layout.ring_elevation.size() >= 2 && layout.ring_elevation[1] < layout.ring_elevation[0] ? -1 : 1;
  img_.assign(static_cast<std::size_t>(rows_) * cols_, kEmpty);
  pixel_.resize(pts.size());
  range_.resize(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const auto& p = pts[i];
    const float r = std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z);
    range_[i] = r;
    pixel_[i] = kEmpty;
    if (p.ring >= rows_ || r < 0.01f) continue;
    const int c = layout.column(fast_atan2(p.y, p.x));
    if (c < 0) continue;
    const std::int32_t px = static_cast<std::int32_t>(p.ring) * cols_ + c;
    pixel_[i] = px;
    auto& slot = img_[static_cast<std::size_t>(px)];
    if (slot == kEmpty || r < range_[static_cast<std::size_t>(slot)]) slot = static_cast<std::int32_t>(i);
  }
}

}  // namespace onestack::lidar
