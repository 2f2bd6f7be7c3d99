// The LiDAR pipeline on real KITTI / SemanticKITTI scans (../shared/data/kitti): ground
// classification and clusters scored against the per-point labels, as the data README says.
#include <catch2/catch.hpp>
#include <map>

#include "kitti_data.hpp"
#include "onestack/lidar/clustering.hpp"
#include "onestack/lidar/ground.hpp"

using namespace onestack::lidar;

namespace {
struct Segmented {
  std::vector<Point> pts;
  std::vector<std::uint32_t> labels;
  std::vector<std::uint8_t> ground;
  std::vector<std::uint32_t> cluster;
};
Segmented segment(const char* id) {
  Segmented s;
  s.pts = read_kitti_scan(test::kitti_dir() / "velodyne" / (std::string(id) + ".bin"));
  s.labels = test::read_labels(test::kitti_dir() / "labels" / (std::string(id) + ".label"));
  REQUIRE(s.labels.size() == s.pts.size());
  const SensorLayout layout = kitti_hdl64();
  GroundParams gp;
  gp.sensor_height = layout.height;
  GroundSegmenter ground(gp);
  RangeImage img;
  img.build(layout, s.pts);
  ground.segment(s.pts, s.ground, &img);
  Clusterer clusters;
  clusters.cluster(s.pts, img, layout, s.ground, s.cluster, ground.heights());
  return s;
}
bool have_data() {
  if (std::filesystem::exists(test::kitti_dir() / "labels")) return true;
  WARN("skipped: " << test::kitti_dir() << " is absent");
  return false;
}
}  // namespace

TEST_CASE("ground classification on labelled KITTI scans reaches F1 >= 99.2") {
  if (!have_data()) return;
  for (const char* id : {"000000", "000001"}) {
    const auto s = segment(id);
    const auto score = test::score_ground(s.ground, s.labels);
    INFO("scan " << id << ": precision " << score.precision << " recall " << score.recall << " F1 " << score.f1);
    CHECK(score.f1 >= 99.2);
  }
}

TEST_CASE("clusters match the labelled instances of KITTI scans (mean best IoU >= 0.9, each >= 0.5)") {
  if (!have_data()) return;
  for (const char* id : {"000000", "000001"}) {
    const auto s = segment(id);
    // Point-set IoU of every instance of >= 50 points with its best cluster.
    std::map<std::uint32_t, std::map<std::uint32_t, int>> inter;
    std::map<std::uint32_t, int> inst_size, cluster_size;
    for (std::size_t i = 0; i < s.pts.size(); ++i) {
      if (s.cluster[i]) ++cluster_size[s.cluster[i]];
      if ((s.labels[i] >> 16) == 0) continue;
      ++inst_size[s.labels[i]];
      if (s.cluster[i]) ++inter[s.labels[i]][s.cluster[i]];
    }
    double sum = 0;
    int n = 0;
    for (const auto& [inst, size] : inst_size) {
      if (size < 50) continue;
      double best = 0;
      for (const auto& [c, k] : inter[inst]) best = std::max(best, double(k) / (size + cluster_size[c] - k));
      INFO("scan " << id << " instance " << (inst >> 16) << " class " << (inst & 0xFFFF) << " of " << size << " points");
      CHECK(best >= 0.5);
      sum += best;
      ++n;
    }
    INFO("scan " << id << ": " << n << " instances, mean best IoU " << sum / std::max(n, 1));
    REQUIRE(n >= 5);
    CHECK(sum / n >= 0.9);
  }
}

TEST_CASE("rings are recovered from the KITTI scan order") {
  if (!have_data()) return;
  const auto pts = read_kitti_scan(test::kitti_dir() / "velodyne" / "000000.bin");
  // 64 rings, elevation falling ring by ring (ring 0 is the HDL-64E's top beam).
  std::vector<double> sum(64), count(64);
  for (const auto& p : pts) {
    REQUIRE(p.ring < 64);
    sum[p.ring] += std::atan2(p.z, std::hypot(p.x, p.y));
    ++count[p.ring];
  }
  for (int r = 0; r < 64; ++r) {
    INFO("ring " << r);
    CHECK(count[r] > 500);
    if (r > 0) CHECK(sum[r] / count[r] < sum[r - 1] / count[r - 1]);
  }
}
