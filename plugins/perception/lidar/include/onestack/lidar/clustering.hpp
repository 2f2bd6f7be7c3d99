#pragma once
// Range-image clustering of one sensor's non-ground points, FLIC-style (Hasecke et al.
// 2021): connected components over the image by union-find. Two pixels join when their 3-D
// distance is below d_min + k * r * alpha (r the nearer range, alpha the angle between
// their beams; k_vertical across rings), over the 4-neighbourhood and over "map connections" that skip up to `skip`
// empty or ground pixels and up to `occluder_skip` pixels of a nearer occluder along a row
// or a column.
#include <cstdint>
#include <span>
#include <vector>

#include "onestack/lidar/range_image.hpp"

namespace onestack::lidar {

struct ClusterParams {
  double d_min = 0.2;      // m
  double k = 3.0;          // multiples of the beam spacing at the range, along a ring
  double k_vertical = 1.5; // the same across rings (sparse sensors have wide ring gaps)
  int skip = 2;            // empty / ground pixels a map connection may jump
  int occluder_skip = 8;   // pixels of a nearer object (a pole in front of a car) it may look past
  int min_points = 5;      // smaller clusters are no cluster (label 0)
  int max_points = 40000;  // larger ones too
  double low_height = 0.25;  // m above the ground: below it a return is "low" (see cluster())
};

struct ClusterStats {
  std::size_t clusters = 0, clustered_points = 0, unclustered = 0;
};

class Clusterer {
 public:
  explicit Clusterer(ClusterParams p = {});
  const ClusterParams& params() const { return p_; }
  // label[i]: 0 for ground or no cluster, else the cluster id 1..clusters, numbered in
  // the order of the clusters' first points. `image` was built from `points`.
  // With `heights` (the ground segmenter's), two pixels of neighbouring rings both lower
  // than low_height above the ground do not join: a kerb does not bridge to a wheel. An
  // object's low returns still join along their ring and the ring above the low band; on
  // a dense sensor several low rings of one face can stay apart as small clusters.
  // (Letting stacked low returns join, one above the other, was measured worse in the
  // closed-loop suite: shuttle slower_lead left its lane.)
  ClusterStats cluster(std::span<const Point> points, const RangeImage& image, const SensorLayout& layout,
                       std::span<const std::uint8_t> ground, std::vector<std::uint32_t>& label,
                       std::span<const float> heights = {});

 private:
  std::uint32_t find(std::uint32_t a);
  void unite(std::uint32_t a, std::uint32_t b);
  ClusterParams p_;
  std::vector<std::uint32_t> parent_, size_, id_of_root_;
  std::vector<double> row_gap_;
};

}  // namespace onestack::lidar
