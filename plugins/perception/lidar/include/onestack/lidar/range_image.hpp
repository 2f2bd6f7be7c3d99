#pragma once
// The range image of one sensor's scan: row = ring, column = azimuth step. Each pixel
// keeps the nearest point that falls in it; every point knows its pixel.
#include <cstdint>
#include <span>
#include <vector>

#include "onestack/lidar/scan.hpp"

namespace onestack::lidar {

class RangeImage {
 public:
  static constexpr std::int32_t kEmpty = -1;
  // Points in the sensor frame. Rings at or beyond layout.rows and azimuths outside the field
  // of view get no pixel (pixel_of = kEmpty). Buffers are kept across calls.
  void build(const SensorLayout& layout, std::span<const Point> points);
  void reserve(std::size_t points) { pixel_.reserve(points), range_.reserve(points); }
  int rows() const { return rows_; }
  int cols() const { return cols_; }
  bool wraps() const { return wraps_; }
  // +1 if ring r+1 looks higher than ring r (elevation grows with the ring), else -1.
  int up() const { return up_; }
  std::int32_t at(int row, int col) const { return img_[static_cast<std::size_t>(row) * cols_ + col]; }
  std::int32_t pixel_of(std::size_t point) const { return pixel_[point]; }
  float range(std::size_t point) const { return range_[point]; }  // 3-D range from the sensor

 private:
  int rows_ = 0, cols_ = 0, up_ = 1;
  bool wraps_ = false;
  std::vector<std::int32_t> img_, pixel_;
  std::vector<float> range_;
};

}  // namespace onestack::lidar
