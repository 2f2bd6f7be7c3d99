#include "lidar_commands.hpp"

#include "commands.hpp"

#include <algorithm>
#include <chrono>
#include <fstream>
#include <iomanip>
#include <ostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "onestack/lidar/clustering.hpp"
#include "onestack/lidar/ground.hpp"
#include "onestack/lidar/pipeline.hpp"

namespace onestack::cli {

using nlohmann::json;
namespace l = onestack::lidar;

namespace {

const char* kLidarUsage =
    "usage: onestack lidar segment SCAN.bin --out FILE [--sensor NAME] [--json]\n"
    "       onestack lidar bench SCAN.bin... [--sensor NAME] [--runs N] [--json]\n"
    "  SCAN.bin: KITTI format (float32 x, y, z, intensity per point, in scan order)\n"
    "  segment writes one little-endian uint32 per input point: 0xFFFFFFFF ground,\n"
    "  0 non-ground in no cluster, else the cluster id\n";

struct Frame {
  std::vector<std::uint8_t> ground;
  std::vector<std::uint32_t> cluster;
  l::GroundStats gs;
  l::ClusterStats cs;
  double image_ms = 0, ground_ms = 0, cluster_ms = 0;
};

struct Segmenter {
  explicit Segmenter(const l::SensorLayout& layout) : layout(layout), ground(params(layout)) {}
  static l::GroundParams params(const l::SensorLayout& layout) {
    l::GroundParams p;
    p.sensor_height = layout.height;
    return p;
  }
  void run(const std::vector<l::Point>& pts, Frame& f) {
    using C = std::chrono::steady_clock;
    const auto ms = [](C::time_point a, C::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); };
    const auto t0 = C::now();
    image.build(layout, pts);
    const auto t1 = C::now();
    f.gs = ground.segment(pts, f.ground, &image);
    const auto t2 = C::now();
    f.cs = clusters.cluster(pts, image, layout, f.ground, f.cluster, ground.heights());
    const auto t3 = C::now();
    f.image_ms = ms(t0, t1), f.ground_ms = ms(t1, t2), f.cluster_ms = ms(t2, t3);
  }
  l::SensorLayout layout;
  l::RangeImage image;
  l::GroundSegmenter ground;
  l::Clusterer clusters;
};

int segment(const std::vector<std::string>& scans, const std::string& out_file, const l::SensorLayout& layout, bool as_json,
            std::ostream& out) {
  if (scans.size() != 1) throw std::invalid_argument("segment takes one scan");
  if (out_file.empty()) throw std::invalid_argument("segment needs --out FILE");
  const auto pts = l::read_kitti_scan(scans[0], layout.rows);
  Segmenter s(layout);
  Frame f;
  s.run(pts, f);
  std::vector<std::uint32_t> labels(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) labels[i] = f.ground[i] ? 0xFFFFFFFFu : f.cluster[i];
  std::ofstream o(out_file, std::ios::binary);
  // the host is little-endian (x86-64, aarch64): the words go out as they are
  o.write(reinterpret_cast<const char*>(labels.data()), static_cast<std::streamsize>(labels.size() * 4));
  if (!o) throw std::runtime_error(out_file + ": cannot write");
  const json j{{"scan", scans[0]},
               {"out", out_file},
               {"sensor", layout.name},
               {"points", pts.size()},
               {"ground", f.gs.ground},
               {"non_ground", f.gs.non_ground},
               {"clusters", f.cs.clusters},
               {"clustered_points", f.cs.clustered_points},
               {"ms", {{"range_image", f.image_ms}, {"ground", f.ground_ms}, {"clusters", f.cluster_ms}}}};
  if (as_json) {
    out << j.dump(2) << "\n";
  } else {
    out << scans[0] << ": " << pts.size() << " points, " << f.gs.ground << " ground, " << f.cs.clusters << " clusters ("
        << f.cs.clustered_points << " points), " << f.gs.non_ground - f.cs.clustered_points << " in no cluster\n"
        << std::fixed << std::setprecision(2) << "  range image " << f.image_ms << " ms, ground " << f.ground_ms << " ms, clusters "
        << f.cluster_ms << " ms\n  labels written to " << out_file << "\n";
  }
  return 0;
}

int bench(const std::vector<std::string>& scans, const l::SensorLayout& layout, int runs, bool as_json, std::ostream& out) {
  if (scans.empty()) throw std::invalid_argument("bench needs at least one scan");
  json rows = json::array();
  Segmenter s(layout);
  Frame f;
  for (const auto& file : scans) {
    const auto pts = l::read_kitti_scan(file, layout.rows);
    s.run(pts, f);  // warm-up: buffers grow once
    std::vector<double> img, gr, cl;
    for (int r = 0; r < runs; ++r) {
      s.run(pts, f);
      img.push_back(f.image_ms), gr.push_back(f.ground_ms), cl.push_back(f.cluster_ms);
    }
    const auto median = [](std::vector<double> v) {
      std::sort(v.begin(), v.end());
      return v[v.size() / 2];
    };
    std::vector<double> total(img.size());
    for (std::size_t i = 0; i < img.size(); ++i) total[i] = img[i] + gr[i] + cl[i];
    // The whole pipeline of the perception plugin (ground, clusters, boxes, tracks, an 80 m
    // costmap) on the same scan as one sensor mounted at its height, frame after frame.
    l::SensorSetup setup;
    setup.layout = layout;
    setup.z = layout.height;
    setup.ground = Segmenter::params(layout);
    l::LidarPipeline pipe(l::PipelineParams{}, {setup});
    const std::span<const l::Point> one(pts);
    pipe.process(0, 0, 0, 0.1, std::span<const std::span<const l::Point>>(&one, 1));  // warm-up
    std::vector<double> full, boxes, tracks, costmap;
    for (int r = 0; r < runs; ++r) {
      pipe.process(0, 0, 0, 0.1, std::span<const std::span<const l::Point>>(&one, 1));
      const auto& t = pipe.times();
      full.push_back(t.total()), boxes.push_back(t.objects), tracks.push_back(t.tracks), costmap.push_back(t.costmap);
    }
    rows.push_back({{"scan", file},
                    {"points", pts.size()},
                    {"runs", runs},
                    {"median_ms", {{"range_image", median(img)}, {"ground", median(gr)}, {"clusters", median(cl)}, {"total", median(total)}}},
                    {"pipeline_median_ms", {{"boxes", median(boxes)}, {"tracks", median(tracks)}, {"costmap", median(costmap)}, {"total", median(full)}}},
                    {"detections", pipe.detections().size()}});
  }
  if (as_json) {
    out << json{{"sensor", layout.name}, {"scans", rows}}.dump(2) << "\n";
    return 0;
  }
  out << "median over " << runs << " runs, one thread, " << layout.name << "\n";
  out << std::left << std::setw(40) << "scan" << std::right << std::setw(9) << "points" << std::setw(12) << "image ms" << std::setw(12)
      << "ground ms" << std::setw(13) << "clusters ms" << std::setw(11) << "total ms" << std::setw(14) << "pipeline ms" << "\n";
  for (const auto& r : rows) {
    const auto& m = r["median_ms"];
    out << std::left << std::setw(40) << r["scan"].get<std::string>() << std::right << std::setw(9) << r["points"].get<std::size_t>()
        << std::fixed << std::setprecision(2) << std::setw(12) << m["range_image"].get<double>() << std::setw(12) << m["ground"].get<double>()
        << std::setw(13) << m["clusters"].get<double>() << std::setw(11) << m["total"].get<double>() << std::setw(14)
        << r["pipeline_median_ms"]["total"].get<double>() << "\n";
  }
  return 0;
}

}  // namespace

int lidar_main(int argc, char** argv, std::ostream& out, std::ostream& err) {
  if (argc < 3) {
    err << kLidarUsage;
    return 2;
  }
  const std::string sub = argv[2];
  std::vector<std::string> scans;
  std::string out_file, sensor = "kitti-hdl64";
  bool as_json = false;
  int runs = 20;
  try {
    for (int i = 3; i < argc; ++i) {
      const std::string a = argv[i];
      auto value = [&]() -> std::string {
        if (i + 1 >= argc) throw std::invalid_argument(a + " needs a value");
        return argv[++i];
      };
      if (a == "--json") as_json = true;
      else if (a == "--out" || a == "-o") out_file = value();
      else if (a == "--sensor") sensor = value();
      else if (a == "--runs") runs = static_cast<int>(parse_number(a, value(), 1, 100000));
      else if (a.rfind("--", 0) == 0) throw std::invalid_argument("unknown option " + a);
      else scans.push_back(a);
    }
    if (sub != "segment" && sub != "bench") throw std::invalid_argument("unknown lidar command '" + sub + "'");
    const l::SensorLayout layout = l::layout_by_name(sensor);
    return sub == "segment" ? segment(scans, out_file, layout, as_json, out) : bench(scans, layout, runs, as_json, out);
  } catch (const std::invalid_argument& e) {
    err << "error: " << e.what() << "\n" << kLidarUsage;
    return 2;
  } catch (const std::exception& e) {
    err << "error: " << e.what() << "\n";
    if (as_json) out << json{{"ok", false}, {"error", e.what()}}.dump(2) << "\n";
    return 2;
  }
}

}  // namespace onestack::cli
