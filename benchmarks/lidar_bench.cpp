// LiDAR ground + clustering: onestack's pipeline against a PCL baseline (plane RANSAC
// ground, Euclidean clustering of the rest) on the same KITTI scans, one thread, compute
// only. With labels next to a scan (../labels/NNNNNN.label) both are scored: ground F1
// (the data README's rules) and mean best instance IoU.
//   build/release/bin/onestack_bench_lidar ../shared/data/kitti/velodyne/*.bin [--runs N] [--json FILE]
#include <pcl/ModelCoefficients.h>
#include <pcl/filters/extract_indices.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>
#include <pcl/segmentation/sac_segmentation.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "kitti_data.hpp"
#include "onestack/lidar/clustering.hpp"
#include "onestack/lidar/ground.hpp"
#include "onestack/lidar/pipeline.hpp"

using namespace onestack::lidar;
using Clock = std::chrono::steady_clock;

namespace {
double ms(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); }
double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}
double mean_best_iou(const std::vector<std::uint32_t>& labels, const std::vector<std::uint32_t>& cluster) {
  std::map<std::uint32_t, std::map<std::uint32_t, int>> inter;
  std::map<std::uint32_t, int> isz, csz;
  for (std::size_t i = 0; i < labels.size(); ++i) {
    if (cluster[i]) ++csz[cluster[i]];
    if ((labels[i] >> 16) == 0) continue;
    ++isz[labels[i]];
    if (cluster[i]) ++inter[labels[i]][cluster[i]];
  }
  double sum = 0;
  int n = 0;
  for (const auto& [inst, sz] : isz) {
    if (sz < 50) continue;
    double best = 0;
    for (const auto& [c, k] : inter[inst]) best = std::max(best, double(k) / (sz + csz[c] - k));
    sum += best, ++n;
  }
  return n ? sum / n : 0;
}
}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> scans;
  int runs = 10;
  std::string json_out;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--runs" && i + 1 < argc) runs = std::max(1, std::atoi(argv[++i]));
    else if (a == "--json" && i + 1 < argc) json_out = argv[++i];
    else scans.push_back(a);
  }
  if (scans.empty()) {
    std::fprintf(stderr, "usage: onestack_bench_lidar SCAN.bin... [--runs N] [--json FILE]\n");
    return 2;
  }
  const SensorLayout layout = kitti_hdl64();
  GroundParams gp;
  gp.sensor_height = layout.height;
  nlohmann::json rows = nlohmann::json::array();
  std::printf("%-12s %8s | %9s %9s %9s %6s %6s | %9s %9s %9s %6s %6s\n", "scan", "points", "ours gnd", "clusters", "pipeline", "F1",
              "IoU", "PCL gnd", "clusters", "total", "F1", "IoU");
  for (const auto& file : scans) {
    const auto pts = read_kitti_scan(file);
    std::filesystem::path label_file = std::filesystem::path(file).parent_path().parent_path() / "labels" /
                                       std::filesystem::path(file).filename().replace_extension(".label");
    std::vector<std::uint32_t> labels;
    if (std::filesystem::exists(label_file)) labels = onestack::lidar::test::read_labels(label_file);
    // ours: range image + ground, clusters; and the whole pipeline
    GroundSegmenter ground(gp);
    Clusterer clusters;
    RangeImage img;
    std::vector<std::uint8_t> g;
    std::vector<std::uint32_t> lab;
    SensorSetup setup;
    setup.layout = layout, setup.z = layout.height, setup.ground = gp;
    LidarPipeline pipe(PipelineParams{}, {setup});
    const std::span<const Point> one(pts);
    std::vector<double> t_ground, t_clusters, t_pipe;
    for (int r = 0; r <= runs; ++r) {
      const auto t0 = Clock::now();
      img.build(layout, pts);
      ground.segment(pts, g, &img);
      const auto t1 = Clock::now();
      clusters.cluster(pts, img, layout, g, lab, ground.heights());
      const auto t2 = Clock::now();
      pipe.process(0, 0, 0, 0.1, std::span<const std::span<const Point>>(&one, 1));
      if (r == 0) continue;  // warm-up
      t_ground.push_back(ms(t0, t1)), t_clusters.push_back(ms(t1, t2)), t_pipe.push_back(pipe.times().total());
    }
    // PCL: plane RANSAC for the ground, Euclidean clustering of the rest
    pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
    for (const auto& p : pts) cloud->push_back({p.x, p.y, p.z});
    std::vector<double> p_ground, p_clusters;
    std::vector<std::uint8_t> pg(pts.size(), 0);
    std::vector<std::uint32_t> pl(pts.size(), 0);
    for (int r = 0; r <= runs; ++r) {
      const auto t0 = Clock::now();
      pcl::SACSegmentation<pcl::PointXYZ> sac;
      sac.setModelType(pcl::SACMODEL_PLANE);
      sac.setMethodType(pcl::SAC_RANSAC);
      sac.setDistanceThreshold(0.2);
      sac.setMaxIterations(100);
      sac.setInputCloud(cloud);
      pcl::PointIndices::Ptr inliers(new pcl::PointIndices);
      pcl::ModelCoefficients coeff;
      sac.segment(*inliers, coeff);
      pcl::PointCloud<pcl::PointXYZ>::Ptr rest(new pcl::PointCloud<pcl::PointXYZ>);
      pcl::ExtractIndices<pcl::PointXYZ> extract;
      extract.setInputCloud(cloud);
      extract.setIndices(inliers);
      extract.setNegative(true);
      extract.filter(*rest);
      const auto t1 = Clock::now();
      pcl::search::KdTree<pcl::PointXYZ>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZ>);
      tree->setInputCloud(rest);
      std::vector<pcl::PointIndices> found;
      pcl::EuclideanClusterExtraction<pcl::PointXYZ> ec;
      ec.setClusterTolerance(0.5);
      ec.setMinClusterSize(5);
      ec.setMaxClusterSize(40000);
      ec.setSearchMethod(tree);
      ec.setInputCloud(rest);
      ec.extract(found);
      const auto t2 = Clock::now();
      if (r == 0) {  // labels from the first run (RANSAC is seeded the same each run)
        std::vector<std::uint32_t> rest_to_input;
        std::vector<std::uint8_t> is_in(pts.size(), 0);
        for (int i : inliers->indices) is_in[static_cast<std::size_t>(i)] = 1;
        for (std::size_t i = 0; i < pts.size(); ++i)
          if (!is_in[i]) rest_to_input.push_back(static_cast<std::uint32_t>(i));
        pg = is_in;
        for (std::size_t c = 0; c < found.size(); ++c)
          for (int i : found[c].indices) pl[rest_to_input[static_cast<std::size_t>(i)]] = static_cast<std::uint32_t>(c + 1);
        continue;
      }
      p_ground.push_back(ms(t0, t1)), p_clusters.push_back(ms(t1, t2));
    }
    nlohmann::json row{{"scan", std::filesystem::path(file).filename().string()},
                       {"points", pts.size()},
                       {"runs", runs},
                       {"ours_ms", {{"ground", median(t_ground)}, {"clusters", median(t_clusters)}, {"pipeline", median(t_pipe)}}},
                       {"pcl_ms", {{"ground", median(p_ground)}, {"clusters", median(p_clusters)}}}};
    double f1 = -1, iou = -1, pf1 = -1, piou = -1;
    if (!labels.empty() && labels.size() == pts.size()) {
      f1 = onestack::lidar::test::score_ground(g, labels).f1;
      pf1 = onestack::lidar::test::score_ground(pg, labels).f1;
      iou = mean_best_iou(labels, lab);
      piou = mean_best_iou(labels, pl);
      row["ours_f1"] = f1, row["pcl_f1"] = pf1, row["ours_iou"] = iou, row["pcl_iou"] = piou;
    }
    rows.push_back(row);
    std::printf("%-12s %8zu | %9.2f %9.2f %9.2f %6.2f %6.3f | %9.2f %9.2f %9.2f %6.2f %6.3f\n", row["scan"].get<std::string>().c_str(),
                pts.size(), median(t_ground), median(t_clusters), median(t_pipe), f1, iou, median(p_ground), median(p_clusters),
                median(p_ground) + median(p_clusters), pf1, piou);
  }
  if (!json_out.empty()) std::ofstream(json_out) << rows.dump(2) << "\n";
  return 0;
}
