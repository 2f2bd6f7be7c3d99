// Unit tests of the LiDAR pipeline's pieces on synthetic scans.
#include <catch2/catch.hpp>
#include <algorithm>
#include <map>
#include <numbers>
#include <random>
#include <limits>
#include <set>

#include "onestack/lidar/clustering.hpp"
#include "onestack/lidar/costmap.hpp"
#include "onestack/lidar/gmphd.hpp"
#include "onestack/lidar/ground.hpp"
#include "onestack/lidar/lshape.hpp"
#include "onestack/lidar/pipeline.hpp"
#include "onestack/metrics/ospa.hpp"
#include "synthetic.hpp"

using namespace onestack::lidar;
using test::SimBox;
using test::SimSensor;

namespace {
bool on_box(const Point& p, const SimBox& b, double h, double margin = 0.05) {
  const double c = std::cos(b.yaw), s = std::sin(b.yaw), dx = p.x - b.cx, dy = p.y - b.cy;
  const double lx = dx * c + dy * s, ly = -dx * s + dy * c;
  return std::abs(lx) <= b.length / 2 + margin && std::abs(ly) <= b.width / 2 + margin && p.z + h > 0.01;
}
GroundParams ground_for(const SimSensor& s) {
  GroundParams g;
  g.sensor_height = s.height;
  g.max_range = s.max_range;
  return g;
}
}  // namespace

TEST_CASE("ground: a 5 deg slope with noise and boxes on it") {
  SimSensor s;
  s.slope = std::tan(5 * std::numbers::pi / 180);
  s.noise = 0.02;
  const std::vector<SimBox> boxes{{12, 3, 0.3, 4.5, 1.8, 1.5}, {-8, -4, 1.0, 4.0, 1.7, 1.4}, {5, -6, 0, 0.6, 0.6, 1.8}};
  const auto pts = test::cast(s, boxes);
  RangeImage img;
  img.build(s.layout(), pts);
  GroundSegmenter seg(ground_for(s));
  std::vector<std::uint8_t> ground;
  seg.segment(pts, ground, &img);
  std::size_t gt_ground = 0, found = 0, box_high = 0, box_high_ground = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    bool box = false;
    for (const auto& b : boxes) box |= on_box(pts[i], b, s.height);
    const double above = pts[i].z + s.height - s.slope * pts[i].x;  // height above the true ground
    bool near_box = false;  // ground within 1 m of a box: the foot test may take it for the box's foot
    for (const auto& b : boxes) near_box |= on_box(pts[i], b, s.height, 1.0);
    if (!box && !near_box) ++gt_ground, found += ground[i];
    if (box && above > seg.params().th_dist + 0.1) ++box_high, box_high_ground += ground[i];
  }
  INFO("ground points " << gt_ground << ", found " << found);
  CHECK(double(found) / gt_ground > 0.99);
  REQUIRE(box_high > 100);
  CHECK(box_high_ground == 0);
}

TEST_CASE("ground: labels do not depend on the input order, reflections below the road are not ground") {
  SimSensor s;
  s.noise = 0.02;
  auto pts = test::cast(s, {{10, 0, 0, 4, 2, 1.5}});
  // three mirror points 1.5 m below the road
  for (int k = 0; k < 3; ++k) pts.push_back({static_cast<float>(6 + k), 1.f, static_cast<float>(-s.height - 1.5), 1.f, 2, 0});
  GroundSegmenter seg(ground_for(s));
  std::vector<std::uint8_t> a, b;
  seg.segment(pts, a);
  for (std::size_t k = pts.size() - 3; k < pts.size(); ++k) CHECK(a[k] == 0);
  std::vector<std::size_t> perm(pts.size());
  for (std::size_t i = 0; i < perm.size(); ++i) perm[i] = i;
  std::shuffle(perm.begin(), perm.end(), std::mt19937(7));
  std::vector<Point> shuffled;
  for (auto i : perm) shuffled.push_back(pts[i]);
  seg.segment(shuffled, b);
  std::size_t differ = 0;
  for (std::size_t k = 0; k < perm.size(); ++k) differ += a[perm[k]] != b[k];
  CHECK(differ == 0);
}

TEST_CASE("ground: a wall's foot is not ground (the range image's foot test)") {
  SimSensor s;  // HDL-64-like: 64 rings from -24 to +2 deg
  s.rows = 64, s.el_min = -24 * std::numbers::pi / 180, s.el_max = 2 * std::numbers::pi / 180, s.cols = 2048;
  const std::vector<SimBox> wall{{15, 0, 0, 0.3, 20, 3}};
  const auto pts = test::cast(s, wall);
  RangeImage img;
  img.build(s.layout(), pts);
  GroundSegmenter seg(ground_for(s));
  std::vector<std::uint8_t> with, without;
  seg.segment(pts, with, &img);
  seg.segment(pts, without);
  std::size_t foot_with = 0, foot_without = 0, wall_pts = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (!on_box(pts[i], wall[0], s.height)) continue;
    ++wall_pts;
    foot_with += with[i], foot_without += without[i];
  }
  REQUIRE(wall_pts > 50);
  CHECK(foot_without > 0);  // the plane alone takes the wall's lowest returns as ground
  CHECK(foot_with == 0);
}

TEST_CASE("clusters: two boxes 1 m apart are two, a box across the azimuth seam is one, a pole does not split a wall") {
  SimSensor s;
  Clusterer cl;
  GroundSegmenter seg(ground_for(s));
  const auto run = [&](const std::vector<SimBox>& boxes, std::vector<Point>& pts, std::vector<std::uint32_t>& label) {
    pts = test::cast(s, boxes);
    RangeImage img;
    img.build(s.layout(), pts);
    std::vector<std::uint8_t> ground;
    seg.segment(pts, ground, &img);
    return cl.cluster(pts, img, s.layout(), ground, label).clusters;
  };
  std::vector<Point> pts;
  std::vector<std::uint32_t> label;
  const std::vector<SimBox> two{{10, 1.5, 0, 2, 2, 1.5}, {10, -1.5, 0, 2, 2, 1.5}};  // 1 m gap
  CHECK(run(two, pts, label) == 2);
  const std::vector<SimBox> seam{{-10, 0, 0, 2, 4, 1.5}};  // straddles azimuth +-180 deg
  CHECK(run(seam, pts, label) == 1);
  const std::vector<SimBox> occluded{{12, 0, 0, 0.5, 12, 2.5}, {6, 0, 0, 0.3, 0.3, 3}};  // wall, pole in front
  CHECK(run(occluded, pts, label) == 2);
  std::set<std::uint32_t> wall_labels;
  for (std::size_t i = 0; i < pts.size(); ++i)
    if (on_box(pts[i], occluded[0], s.height) && pts[i].z + s.height > 0.3) wall_labels.insert(label[i]);
  CHECK(wall_labels.size() == 1);
  CHECK(wall_labels.count(0) == 0);
}

TEST_CASE("L-shape: two sides of a 4.5 x 1.8 box at 30 deg with 2 cm noise") {
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0, 0.02);
  const double yaw = 30 * std::numbers::pi / 180, c = std::cos(yaw), s = std::sin(yaw), cx = 7, cy = -2;
  std::vector<Vec2> pts;
  for (int i = 0; i <= 45; ++i) {  // the long side at -w/2 and the short side at -l/2
    const double lx = -2.25 + 4.5 * i / 45, ly = -0.9;
    pts.push_back({cx + lx * c - ly * s + n(rng), cy + lx * s + ly * c + n(rng)});
  }
  for (int i = 0; i <= 18; ++i) {
    const double lx = -2.25, ly = -0.9 + 1.8 * i / 18;
    pts.push_back({cx + lx * c - ly * s + n(rng), cy + lx * s + ly * c + n(rng)});
  }
  const Box b = fit_box(pts);
  CHECK(std::abs(std::remainder(b.yaw - yaw, std::numbers::pi / 2)) < 1.01 * std::numbers::pi / 180);
  CHECK(std::max(b.length, b.width) == Approx(4.5).margin(0.08));
  CHECK(std::min(b.length, b.width) == Approx(1.8).margin(0.08));
  CHECK(std::hypot(b.cx - cx, b.cy - cy) < 0.05);
  CHECK(classify_box({b.cx, b.cy, b.yaw, b.length, b.width, 0, 1.5, 0}) == onestack::msgs::ObjectClass::kCar);
  // axis-aligned: 0, not 89 deg; an I-shape does not fail
  std::vector<Vec2> axis{{0, 0}, {1, 0}, {2, 0}, {3, 0}, {0, 0.5}, {0, 1}};
  CHECK(fit_box(axis).yaw == Approx(0).margin(1e-9));
  std::vector<Vec2> line{{0, 0}, {1, 1}, {2, 2}, {3, 3}};
  const Box l = fit_box(line);
  CHECK(std::min(l.length, l.width) == Approx(0.1));
  CHECK(std::max(l.length, l.width) == Approx(std::sqrt(18.0)).margin(1e-6));
}

TEST_CASE("OSPA: zero on equal sets, c against an empty set, a known value") {
  using onestack::metrics::ospa;
  using P = onestack::msgs::Point2;
  const std::vector<P> x{{0, 0}, {10, 0}}, y{{0, 1}, {10, 0}, {50, 50}}, none;
  CHECK(ospa(x, x, 5, 1) == Approx(0));
  CHECK(ospa(none, x, 5, 1) == 5);
  CHECK(ospa(none, none, 5, 1) == 0);
  CHECK(ospa(x, y, 5, 1) == Approx((1 + 0 + 5) / 3.0));  // optimal pairing + one missed at c
  const std::vector<P> swapped{{10, 0.5}, {0, 0.5}};
  CHECK(ospa(x, swapped, 5, 2) == Approx(0.5));
}

TEST_CASE("GM-PHD: two crossing targets are tracked with their labels, a target that leaves is dropped") {
  TrackerParams tp;
  GmPhdTracker tr(tp);
  const double dt = 0.1;
  std::map<int, std::uint64_t> label_of;
  int switches = 0, confirmed_steps = 0;
  for (int k = 0; k < 80; ++k) {
    const double t = k * dt;
    // A drives east at 8 m/s, B north-east at 6 m/s; their paths cross at (20, 0), B
    // passes there 0.5 s after A (4 m apart at the closest).
    std::vector<Detection> z(2);
    z[0].x = 8 * t, z[0].y = 0;
    z[1].x = 20 + 6 * (t - 3.0) * 0.7071, z[1].y = 6 * (t - 3.0) * 0.7071;
    for (auto& d : z) d.box.length = 4.5, d.box.width = 1.8, d.box.z_max = 1.5;
    if (k == 40) z.pop_back();  // one missed detection
    tr.step(dt, z);
    for (int i = 0; i < 2; ++i) {
      const double tx = i == 0 ? 8 * t : 20 + 6 * (t - 3.0) * 0.7071, ty = i == 0 ? 0 : 6 * (t - 3.0) * 0.7071;
      const Track* best = nullptr;
      for (const auto& trk : tr.tracks())
        if (trk.confirmed && std::hypot(trk.x[0] - tx, trk.x[1] - ty) < 1.5) best = &trk;
      if (!best) continue;
      ++confirmed_steps;
      if (label_of.count(i) && label_of[i] != best->label) ++switches;
      label_of[i] = best->label;
    }
  }
  CHECK(label_of.size() == 2);
  CHECK(label_of[0] != label_of[1]);
  CHECK(switches == 0);
  CHECK(confirmed_steps >= 2 * 75);
  for (const auto& t : tr.tracks())
    if (t.confirmed) CHECK(t.speed() == Approx(t.label == label_of[0] ? 8.0 : 6.0).margin(0.5));
  // nothing seen any more: every track is gone after max_misses cycles
  for (int k = 0; k <= tp.max_misses; ++k) tr.step(dt, {});
  CHECK(tr.tracks().empty());
  CHECK(tr.expected_count() < 1e-3);
}

TEST_CASE("GM-PHD: the mixture never exceeds J_max and clutter-free birth needs confirm_hits detections") {
  TrackerParams tp;
  tp.max_components = 10;
  GmPhdTracker tr(tp);
  std::vector<Detection> z(30);
  for (int i = 0; i < 30; ++i) z[i].x = 5.0 * i, z[i].y = 3;
  for (int k = 0; k < 5; ++k) {
    tr.step(0.1, z);
    CHECK(tr.components() <= 10);
  }
  GmPhdTracker one(TrackerParams{});
  std::vector<Detection> d(1);
  for (int k = 1; k <= 3; ++k) {
    one.step(0.1, d);
    bool confirmed = false;
    for (const auto& t : one.tracks()) confirmed |= t.confirmed;
    CHECK(confirmed == (k >= TrackerParams{}.confirm_hits));
  }
}

TEST_CASE("costmap: a wall clears the space before it and leaves the space behind it unknown") {
  using G = onestack::msgs::OccupancyGrid;
  SimSensor s;
  s.height = 1.0;
  const std::vector<SimBox> wall{{10, 0, 0, 0.4, 6, 2.0}};  // x 9.8..10.2, y -3..3
  const auto pts = test::cast(s, wall);
  RangeImage img;
  img.build(s.layout(), pts);
  GroundSegmenter seg(ground_for(s));
  std::vector<std::uint8_t> ground;
  seg.segment(pts, ground, &img);
  CostmapParams cp;
  cp.resolution = 0.2, cp.size = 60, cp.inscribed_radius = 0.4, cp.circumscribed_radius = 1.0, cp.inflation_radius = 1.2;
  RollingCostmap map(cp);
  SensorRays rays;
  rays.points = pts, rays.image = &img, rays.ground = ground, rays.height = s.height;
  map.update(0, 0, std::span<const SensorRays>(&rays, 1));
  // On the axis: free up to the wall's inflation, lethal at the wall, unknown behind it.
  CHECK(map.at_world(5.1, 0.1) == G::kFree);
  CHECK(map.at_world(9.9, 0.1) == G::kLethal);
  for (double x = 11.0; x < 25; x += 1.0) CHECK(map.at_world(x, 0.1) == G::kUnknown);
  // The shadow follows the rays: at 20 m the wall (half-width 3 m at 9.8 m) hides |y| < 6.1.
  CHECK(map.at_world(20.1, 5.5) == G::kUnknown);
  CHECK(map.at_world(20.1, -5.5) == G::kUnknown);
  // Outside the shadow the ground returns clear the space; nothing was marked there.
  CHECK(map.at_world(5.1, 8.1) == G::kFree);
  std::size_t cleared_beside = 0;
  for (double y = 7.1; y < 10; y += 0.2) cleared_beside += map.at_world(20.1, y) == G::kFree;
  CHECK(cleared_beside > 0);
  // Inflation: inscribed next to the wall, decaying further away, none beyond the radius.
  CHECK(map.at_world(9.5, 0.1) == G::kInscribed);
  const auto mid = map.at_world(9.1, 0.1);
  CHECK((mid > 0 && mid < G::kInscribed));
  CHECK(map.at_world(8.3, 0.1) == G::kFree);
  // Points of a dynamic object block the view but are not marked.
  std::vector<std::uint8_t> skip(pts.size(), 1);
  rays.skip_mark = skip;
  map.update(0, 0, std::span<const SensorRays>(&rays, 1));
  CHECK(map.lethal_cells() == 0);
  CHECK(map.at_world(15, 0.1) == G::kUnknown);
}

TEST_CASE("costmap: inflation follows costmap_2d's cost by distance (to +-1)") {
  using G = onestack::msgs::OccupancyGrid;
  // One obstacle return straight ahead at 10 m, sensor at the origin: the ray clears the
  // cells before it, the hit is lethal, and the cleared cells take the inflation cost.
  std::vector<Point> pts{{10.1f, 0.1f, 0.f, 1.f, 0, 0}};
  SensorLayout l;
  l.rows = 1, l.cols = 360, l.az_step = std::numbers::pi / 180, l.az_min = -std::numbers::pi + l.az_step / 2, l.wraps = true;
  RangeImage img;
  img.build(l, pts);
  const std::vector<std::uint8_t> ground(1, 0);
  CostmapParams cp;
  cp.resolution = 0.2, cp.size = 40, cp.inscribed_radius = 0.5, cp.circumscribed_radius = 1.5, cp.inflation_radius = 2.0;
  RollingCostmap map(cp);
  SensorRays rays;
  rays.points = pts, rays.image = &img, rays.ground = ground, rays.height = 1.0;
  map.update(0, 0, std::span<const SensorRays>(&rays, 1));
  REQUIRE(map.at_world(10.1, 0.1) == G::kLethal);
  const double k = std::log(252.0 / 128.0) / (cp.circumscribed_radius - cp.inscribed_radius);
  for (int cells = 1; cells <= 12; ++cells) {
    const double d = cells * cp.resolution;  // centre to centre
    const int expect = d <= cp.inscribed_radius ? 253 : d >= cp.inflation_radius ? 0 : static_cast<int>(std::lround(252 * std::exp(-k * (d - cp.inscribed_radius))));
    INFO("distance " << d << " m");
    CHECK(std::abs(static_cast<int>(map.at_world(10.1 - d, 0.1)) - expect) <= 1);
  }
  // the decay is chosen so that the cost is 128 at the circumscribed radius (1.5 m, between
  // the cell centres at 1.4 and 1.6 m)
  CHECK(static_cast<int>(map.at_world(10.1 - 1.4, 0.1)) > 128);
  CHECK(static_cast<int>(map.at_world(10.1 - 1.6, 0.1)) < 128);
}

TEST_CASE("pipeline: non-finite points and rings beyond the layout are dropped, not a crash") {
  test::SimSensor s;
  SensorSetup setup;
  setup.layout = s.layout(), setup.z = s.height, setup.ground.sensor_height = s.height;
  LidarPipeline pipe(PipelineParams{}, {setup});
  auto pts = test::cast(s, {{10, 0, 0, 4.5, 1.8, 1.5}});
  const std::size_t good = pts.size();
  pts.push_back({std::nanf(""), 1, 1, 1, 0, 0});
  pts.push_back({1, std::numeric_limits<float>::infinity(), 1, 1, 0, 0});
  pts.push_back({5, 5, 0, 1, 999, 0});  // a ring the sensor does not have
  const std::span<const Point> one(pts);
  for (int f = 0; f < 5; ++f) pipe.process(0, 0, 0, 0.1, std::span<const std::span<const Point>>(&one, 1));
  CHECK(pipe.bad_points() == 2 * 5);
  CHECK(good > 100);
  CHECK(!pipe.detections().empty());
  // a scan pose moves the scan: the box seen from 2 m further along x is 2 m further along x
  const ScanPose moved{2, 0, 0};
  const double before = pipe.detections().front().x;
  pipe.process(0, 0, 0, 0.1, std::span<const std::span<const Point>>(&one, 1), std::span<const ScanPose>(&moved, 1));
  CHECK(pipe.detections().front().x == Approx(before + 2).margin(0.05));
}
