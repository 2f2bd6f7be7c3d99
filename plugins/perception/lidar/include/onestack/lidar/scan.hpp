#pragma once
// A scan as the LiDAR pipeline sees it, and where its pixels lie in the sensor's range image.
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "onestack/msgs/sensors.hpp"

namespace onestack::lidar {

using Point = msgs::PointXYZI;

// atan2 to about 1e-5 rad (a minimax polynomial on [0, 1] and octant folding): the
// pipeline's azimuths, several times faster than the library call.
inline float fast_atan2(float y, float x) {
  const float ax = x < 0 ? -x : x, ay = y < 0 ? -y : y;
  const float mx = ax > ay ? ax : ay, mn = ax > ay ? ay : ax;
  if (mx == 0) return 0;
  const float a = mn / mx, s = a * a;
  float r = ((((-0.0117212f * s + 0.05265332f) * s - 0.11643287f) * s + 0.19354346f) * s - 0.33262347f) * s + 0.99997726f;
  r *= a;
  if (ay > ax) r = 1.57079637f - r;
  if (x < 0) r = 3.14159274f - r;
  return y < 0 ? -r : r;
}

// The range image of one sensor: one row per ring, one column per azimuth step.
struct SensorLayout {
  std::string name;
  int rows = 0, cols = 0;
  double az_min = 0;    // rad, azimuth of column 0's centre in the sensor frame
  double az_step = 0;   // rad per column
  bool wraps = false;   // 360-degree sensor: the last column neighbours the first
  double height = 0;    // m, optical centre above the ground at rest
  double max_range = 0; // m
  std::vector<double> ring_elevation;  // rad per ring (row), low ring first; for the vertical spacing
  // Column of an azimuth, or -1 outside the field of view.
  int column(double azimuth) const;
};

// KITTI's Velodyne HDL-64E as mounted on the KITTI car (1.73 m).
SensorLayout kitti_hdl64();
// A named layout ("kitti-hdl64"); throws std::invalid_argument listing the known names.
SensorLayout layout_by_name(const std::string& name);
std::vector<std::string> layout_names();

// Reads a KITTI velodyne file (float32 x, y, z, remission per point). Rings are recovered
// from the scan order (each ring is one sweep of azimuth; a new ring starts where the
// azimuth wraps). Throws std::runtime_error naming the file and the problem: not a
// multiple of 16 bytes, empty, a NaN or infinite value (with its point index).
std::vector<Point> read_kitti_scan(const std::filesystem::path& file, int rings = 64);
// Ring recovery alone (for points already in memory, in scan order).
void assign_rings_from_scan_order(std::span<Point> points, int rings);

}  // namespace onestack::lidar
