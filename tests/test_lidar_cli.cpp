// onestack lidar segment / bench on KITTI-format scans, driven like a script.
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <vector>

#include "test_support.hpp"

using namespace onestack;
using nlohmann::json;

namespace {
const std::filesystem::path kDir = std::filesystem::temp_directory_path() / "onestack_lidar_cli";

// An HDL-64-like scan in KITTI's order (ring by ring, each a sweep of azimuth) of flat
// ground 1.73 m below the sensor and a 4 x 2 x 2.5 m box (a van, taller than the sensor)
// centred 10 m ahead.
struct Synthetic {
  std::vector<float> data;
  std::vector<bool> on_box;
};
Synthetic synthetic_scan() {
  Synthetic s;
  for (int ring = 0; ring < 64; ++ring) {
    const double el = (2.0 - ring * 26.0 / 63) * std::numbers::pi / 180;
    for (int c = 0; c < 2000; ++c) {
      const double az = -std::numbers::pi + (c + 0.5) * 2 * std::numbers::pi / 2000;
      const double dx = std::cos(el) * std::cos(az), dy = std::cos(el) * std::sin(az), dz = std::sin(el);
      double t = dz < -1e-9 ? -1.73 / dz : 1e9;
      bool box = false;
      // box x 8..12, y -1..1, z -1.73..0.77 (slab test)
      double t0 = 0, t1 = 1e9;
      const double o[3] = {0, 0, 0}, d[3] = {dx, dy, dz}, lo[3] = {8, -1, -1.73}, hi[3] = {12, 1, 0.77};
      bool hit = true;
      for (int k = 0; k < 3 && hit; ++k) {
        if (std::abs(d[k]) < 1e-12) {
          hit = o[k] >= lo[k] && o[k] <= hi[k];
          continue;
        }
        double a = (lo[k] - o[k]) / d[k], b = (hi[k] - o[k]) / d[k];
        if (a > b) std::swap(a, b);
        t0 = std::max(t0, a), t1 = std::min(t1, b);
        hit = t0 <= t1;
      }
      if (hit && t0 < t) t = t0, box = true;
      if (t > 100) continue;
      s.data.insert(s.data.end(), {static_cast<float>(t * dx), static_cast<float>(t * dy), static_cast<float>(t * dz), 0.5f});
      s.on_box.push_back(box && t * dz > -1.73 + 0.3);  // above the low band (clustering's low_height, 0.25 m)
    }
  }
  return s;
}
std::string write(const std::string& name, const void* bytes, std::size_t n) {
  std::filesystem::create_directories(kDir);
  const auto f = kDir / name;
  std::ofstream(f, std::ios::binary).write(static_cast<const char*>(bytes), static_cast<std::streamsize>(n));
  return "\"" + f.string() + "\"";
}
std::vector<std::uint32_t> read_labels(const std::filesystem::path& f) {
  std::ifstream in(f, std::ios::binary | std::ios::ate);
  std::vector<std::uint32_t> v(static_cast<std::size_t>(in.tellg()) / 4);
  in.seekg(0);
  in.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(v.size() * 4));
  return v;
}
}  // namespace

TEST_CASE("lidar segment labels every point: ground, the box's one cluster, counts in --json") {
  const auto s = synthetic_scan();
  const auto scan = write("box.bin", s.data.data(), s.data.size() * 4);
  const auto out = kDir / "box.labels";
  auto r = test::run_onestack("lidar segment " + scan + " --out \"" + out.string() + "\" --json");
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const json j = json::parse(r.out);
  const auto labels = read_labels(out);
  REQUIRE(labels.size() == s.on_box.size());
  CHECK(j["points"] == labels.size());
  std::size_t ground = 0, box_points = 0;
  std::set<std::uint32_t> box_ids, ids;
  for (std::size_t i = 0; i < labels.size(); ++i) {
    ground += labels[i] == 0xFFFFFFFFu;
    if (labels[i] != 0xFFFFFFFFu && labels[i] != 0) ids.insert(labels[i]);
    if (s.on_box[i]) ++box_points, box_ids.insert(labels[i]);
  }
  CHECK(j["ground"] == ground);
  CHECK(j["clusters"] == ids.size());
  REQUIRE(box_points > 100);
  CHECK(box_ids.size() == 1);               // the box is one cluster
  CHECK(box_ids.count(0xFFFFFFFFu) == 0);   // none of it is ground
  CHECK(box_ids.count(0) == 0);
  CHECK(ground + box_points <= labels.size());
  CHECK(ground > labels.size() / 2);
  CHECK(j["ms"]["ground"].get<double>() > 0);
}

TEST_CASE("lidar bench times each stage of real KITTI scans") {
  const auto scan = test::shared_data_dir() / "kitti" / "velodyne" / "000003.bin";
  if (!std::filesystem::exists(scan)) {
    WARN("skipped: " << scan << " is absent");
    return;
  }
  auto r = test::run_onestack("lidar bench \"" + scan.string() + "\" --runs 3 --json");
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const json j = json::parse(r.out);
  REQUIRE(j["scans"].size() == 1);
  CHECK(j["scans"][0]["points"].get<int>() > 100000);
  for (const char* k : {"range_image", "ground", "clusters", "total"}) CHECK(j["scans"][0]["median_ms"][k].get<double>() > 0);
}

TEST_CASE("lidar segment refuses bad scans with a clear error") {
  const char three[3] = {1, 2, 3};
  auto r = test::run_onestack("lidar segment " + write("short.bin", three, 3) + " --out \"" + (kDir / "x").string() + "\"");
  CHECK(r.exit_code == 2);
  CHECK(r.err.find("short.bin: 3 bytes is not a multiple of 16") != std::string::npos);
  r = test::run_onestack("lidar segment " + write("empty.bin", three, 0) + " --out \"" + (kDir / "x").string() + "\"");
  CHECK(r.exit_code == 2);
  CHECK(r.err.find("empty.bin: empty scan") != std::string::npos);
  const float nan_pts[8] = {1, 2, 3, 0, 1, std::nanf(""), 1, 0};
  r = test::run_onestack("lidar segment " + write("nan.bin", nan_pts, sizeof nan_pts) + " --out \"" + (kDir / "x").string() + "\"");
  CHECK(r.exit_code == 2);
  CHECK(r.err.find("nan.bin: point 1 has a non-finite value") != std::string::npos);
  r = test::run_onestack("lidar segment " + write("ok.bin", nan_pts, 16) + " --sensor vlp99 --out \"" + (kDir / "x").string() + "\"");
  CHECK(r.exit_code == 2);
  CHECK(r.err.find("unknown sensor 'vlp99' (known: kitti-hdl64)") != std::string::npos);
  r = test::run_onestack("lidar segment " + write("ok.bin", nan_pts, 16));
  CHECK(r.exit_code == 2);
  CHECK(r.err.find("--out") != std::string::npos);
}
