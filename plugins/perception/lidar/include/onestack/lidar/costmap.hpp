#pragma once
// The static environment as a rolling occupancy grid around the ego (costmap_2d cost
// values), rebuilt every cycle from the sensors' rays with the paper's extension: space
// behind the first obstacle return of a ray stays unknown. Per sensor and per range-image
// column, cells up to the first obstacle return become free (ground returns clear up to
// and including their cell), the obstacle's cell becomes lethal; then inflation by the
// vehicle footprint: inscribed radius -> 253, decaying to 128 at the circumscribed radius.
#include <cstdint>
#include <span>
#include <vector>

#include "onestack/lidar/range_image.hpp"
#include "onestack/msgs/environment.hpp"

namespace onestack::lidar {

struct CostmapParams {
  double resolution = 0.2;       // m per cell
  double size = 120;             // m, side of the square window (at most 4000 cells)
  double inscribed_radius = 0.9; // m (half the vehicle width)
  double circumscribed_radius = 2.5;  // m (half the diagonal)
  double inflation_radius = 3.0; // m, beyond it no inflation cost
  double max_obstacle_height = 2.5;   // m above the ground: higher returns (canopy, signs) are not marked
};

// One sensor's contribution: its scan in its own frame, its range image and ground labels,
// and where it is (world x, y, yaw of the sensor; its height is in the layout).
struct SensorRays {
  std::span<const Point> points;
  const RangeImage* image = nullptr;
  std::span<const std::uint8_t> ground;
  std::span<const std::uint8_t> skip_mark;  // optional: 1 = do not mark (a dynamic object's point)
  double x = 0, y = 0, yaw = 0, height = 0;
  double az_step = 0;  // rad between the range image's columns (0: 360 deg / columns)
};

class RollingCostmap {
 public:
  explicit RollingCostmap(CostmapParams p = {});
  const CostmapParams& params() const { return p_; }
  // Rebuild the window centred on (cx, cy) from every sensor's rays, then inflate.
  void update(double cx, double cy, std::span<const SensorRays> sensors);
  // Fill a message (cells, size, origin); reuses the message's cell buffer.
  void to_message(msgs::OccupancyGrid& out) const;
  std::uint8_t at_world(double x, double y) const;  // kUnknown outside the window
  int width() const { return n_; }
  double origin_x() const { return ox_; }
  double origin_y() const { return oy_; }
  const std::vector<std::uint8_t>& cells() const { return cells_; }
  std::size_t lethal_cells() const { return lethal_.size(); }

 private:
  void clear_ray(double sx, double sy, double ex, double ey, bool include_end);
  void inflate();
  CostmapParams p_;
  int n_ = 0;
  double ox_ = 0, oy_ = 0;
  std::vector<std::uint8_t> cells_;
  std::vector<std::uint32_t> lethal_;
  std::vector<std::uint8_t> cost_of_d2_;  // inflation cost by squared distance in cells
  std::vector<double> dist_, line_, env_z_;
  std::vector<int> env_v_;
  std::vector<float> col_obstacle_, col_ground_, col_range_, col_end_, col_ground_end_;
};

}  // namespace onestack::lidar
