#pragma once
// Ground classification per sensor: Zermas et al. 2017's ground-plane fitting (GPF: seeds
// from the lowest-point representative, plane from the covariance's smallest eigenvector,
// N_iter re-fits) run per segment of the scan. Segments are a concentric zone model over
// range and azimuth (the zone layout of Lim et al.'s Patchwork, 2021), so slopes and
// kerbs are fitted locally.
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "onestack/lidar/range_image.hpp"
#include "onestack/lidar/scan.hpp"

namespace onestack::lidar {

struct GroundParams {
  double sensor_height = 1.73;  // m, sensor above the ground (from the vehicle file)
  double min_range = 2.7, max_range = 80;  // m; nearer points are judged against the level ground, farther ones are non-ground
  std::array<int, 4> zone_rings{2, 4, 4, 4};
  std::array<int, 4> zone_sectors{16, 32, 54, 32};
  int num_iter = 3;        // GPF re-fits per segment
  int num_lpr = 20;        // points averaged into the lowest-point representative
  double th_seeds = 0.125; // m above the LPR that still seeds
  double th_dist = 0.125;  // m above the plane that is still ground
  int min_points = 10;     // fewer points in a segment: no plane fitted there
  double min_normal_z = 0.707;  // uprightness: a plane steeper than 45 deg is not ground
  // A near segment (the first `elevation_rings` rings) whose centroid is more than
  // max_elevation above its reference ground (the segment inward, or -sensor_height for the
  // first ring) is not ground, unless it is flat (smallest eigenvalue below max_flatness, m^2).
  int elevation_rings = 4;
  double max_elevation = 0.5;
  double max_flatness = 0.0005;
  // Seeds whose middle eigenvalue is below this fraction of the largest lie along one scan
  // line: the segment is classified against its reference ground instead.
  double min_spread = 0.01;
  // Points farther than this below a segment's plane are reflections (mirror points).
  double mirror_margin = 0.8;
  // With a range image: a ground candidate whose neighbour one ring up (same column) rises
  // steeper than this above it is the foot of a wall, a car side or a pole: non-ground.
  double foot_angle_deg = 45;  // the same 45 deg as min_normal_z
  double foot_min_rise = 0.02;  // m: smaller rises are ground noise
};

struct GroundStats {
  std::size_t ground = 0, non_ground = 0;
  std::size_t segments_fitted = 0, segments_rejected = 0, feet = 0;
};

class GroundSegmenter {
 public:
  explicit GroundSegmenter(GroundParams p = {});
  const GroundParams& params() const { return p_; }
  void reserve(std::size_t points) { bin_of_.reserve(points), order_.reserve(points), zbuf_.reserve(points), height_.reserve(points); }
  // After segment(): each point's height above its segment's ground plane (m).
  std::span<const float> heights() const { return height_; }
  // ground[i] = 1 where points[i] is ground. Points are in a gravity-aligned sensor frame
  // (z up, origin at the sensor). Buffers are kept: no allocation once warm.
  // With `image` (built from the same points), feet of vertical structures are non-ground.
  GroundStats segment(std::span<const Point> points, std::vector<std::uint8_t>& ground, const RangeImage* image = nullptr);

 private:
  struct Plane {
    float nx = 0, ny = 0, nz = 1, d = 0;
    bool valid = false;
  };
  enum class Fit { kAccepted, kRejected, kTooFew, kDegenerate };
  Fit fit_segment(std::span<const std::uint32_t> idx, std::span<const Point> pts, int zone_ring, const Plane& ref, Plane& plane);
  std::size_t remove_feet(std::span<const Point> pts, const RangeImage& img, std::vector<std::uint8_t>& ground) const;
  GroundParams p_;
  std::vector<double> ring_bounds_;  // per ring of all zones: outer radius
  std::vector<int> ring_zone_, ring_first_bin_, ring_sectors_;
  int bins_ = 0;
  std::vector<std::uint32_t> bin_of_, bin_start_, order_;
  std::vector<float> zbuf_, height_;
  std::vector<std::uint32_t> seeds_;
  std::vector<Plane> planes_;
};

}  // namespace onestack::lidar
