#include "onestack/lidar/scan.hpp"

#include <cmath>
#include <cstring>
#include <fstream>
#include <numbers>
#include <stdexcept>

namespace onestack::lidar {

int SensorLayout::column(double azimuth) const {
  const double a = (azimuth - az_min) / az_step;
  if (wraps) {
    long c = std::lround(a) % cols;  // azimuths come in [-pi, pi]: at most one turn off
    if (c < 0) c += cols;
    return static_cast<int>(c);
  }
  const long c = std::lround(a);
  return c < 0 || c >= cols ? -1 : static_cast<int>(c);
}

SensorLayout kitti_hdl64() {
  SensorLayout l;
  l.name = "kitti-hdl64";
  l.rows = 64;
  l.cols = 2048;  // about 0.18 deg, the HDL-64E's step at 10 Hz
  l.az_step = 2 * std::numbers::pi / l.cols;
  l.az_min = -std::numbers::pi + l.az_step / 2;
  l.wraps = true;
  l.height = 1.73;  // KITTI setup: the Velodyne 1.73 m above the road
  l.max_range = 120;
  // Nominal beam elevations (datasheet): upper block +2 .. -8.33 deg, lower block
  // -8.83 .. -24.33 deg, 32 beams each. KITTI's ring 0 is the highest beam.
  for (int r = 0; r < 64; ++r) {
    const double deg = r < 32 ? 2.0 - r * (10.33 / 31) : -8.83 - (r - 32) * (15.5 / 31);
    l.ring_elevation.push_back(deg * std::numbers::pi / 180);
  }
  return l;
}

std::vector<std::string> layout_names() { return {"kitti-hdl64"}; }

SensorLayout layout_by_name(const std::string& name) {
  if (name == "kitti-hdl64") return kitti_hdl64();
  std::string known;
  for (const auto& n : layout_names()) known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown sensor '" + name + "' (known: " + known + ")");
}

void assign_rings_from_scan_order(std::span<Point> points, int rings) {
  // Within a ring the azimuth moves one way; a jump of more than pi against that way is
  // the start of the next ring. The direction is the sign most small steps take.
  long forward = 0;
  double prev = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const double a = std::atan2(points[i].y, points[i].x);
    if (i > 0) {
      const double d = a - prev;
      if (std::abs(d) < 0.1) forward += d > 0 ? 1 : -1;
    }
    prev = a;
  }
  // Noise at the seam can flip the azimuth back and forth: a ring holds at least an eighth
  // of the average ring's points before the next one may start.
  const double dir = forward >= 0 ? 1.0 : -1.0;
  const std::size_t min_ring = points.size() / static_cast<std::size_t>(std::max(1, rings)) / 8;
  int ring = 0;
  std::size_t ring_start = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const double a = std::atan2(points[i].y, points[i].x);
    if (i > 0 && dir * (a - prev) < -std::numbers::pi && ring + 1 < rings && i - ring_start >= min_ring) ++ring, ring_start = i;
    prev = a;
    points[i].ring = static_cast<std::uint16_t>(ring);
  }
}

std::vector<Point> read_kitti_scan(const std::filesystem::path& file, int rings) {
  std::ifstream in(file, std::ios::binary | std::ios::ate);
  if (!in) throw std::runtime_error(file.string() + ": cannot open");
  const auto end = in.tellg();
  if (end < 0 || !std::filesystem::is_regular_file(file)) throw std::runtime_error(file.string() + ": not a regular file");
  const auto size = static_cast<std::size_t>(end);
  if (size == 0) throw std::runtime_error(file.string() + ": empty scan");
  if (size % 16 != 0)
    throw std::runtime_error(file.string() + ": " + std::to_string(size) +
                             " bytes is not a multiple of 16 (float32 x, y, z, intensity per point)");
  std::vector<float> raw(size / 4);
  in.seekg(0);
  in.read(reinterpret_cast<char*>(raw.data()), static_cast<std::streamsize>(size));
  if (!in) throw std::runtime_error(file.string() + ": read failed");
  std::vector<Point> pts(size / 16);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const float* v = &raw[4 * i];
    for (int k = 0; k < 4; ++k)
      if (!std::isfinite(v[k]))
        throw std::runtime_error(file.string() + ": point " + std::to_string(i) + " has a non-finite value");
    pts[i] = {v[0], v[1], v[2], v[3], 0, 0};
  }
  assign_rings_from_scan_order(pts, rings);
  return pts;
}

}  // namespace onestack::lidar
