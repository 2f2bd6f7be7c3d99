#include "onestack/lidar/ground.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace onestack::lidar {

GroundSegmenter::GroundSegmenter(GroundParams p) : p_(p) {
  if (!(p_.min_range >= 0 && p_.max_range > p_.min_range)) throw std::invalid_argument("ground: need 0 <= min_range < max_range");
  if (p_.num_iter < 1 || p_.num_lpr < 1 || p_.min_points < 3) throw std::invalid_argument("ground: num_iter, num_lpr >= 1, min_points >= 3");
  // Zone boundaries as in Patchwork: r_min, (7 r_min + r_max)/8, (3 r_min + r_max)/4,
  // (r_min + r_max)/2, r_max; equal-width rings inside each zone.
  const double a = p_.min_range, b = p_.max_range;
  const double edges[5] = {a, (7 * a + b) / 8, (3 * a + b) / 4, (a + b) / 2, b};
  for (int z = 0; z < 4; ++z) {
    if (p_.zone_rings[z] < 1 || p_.zone_sectors[z] < 1) throw std::invalid_argument("ground: every zone needs rings and sectors");
    for (int r = 0; r < p_.zone_rings[z]; ++r) {
      ring_bounds_.push_back(edges[z] + (edges[z + 1] - edges[z]) * (r + 1) / p_.zone_rings[z]);
      ring_zone_.push_back(z);
      ring_first_bin_.push_back(bins_);
      ring_sectors_.push_back(p_.zone_sectors[z]);
      bins_ += p_.zone_sectors[z];
    }
  }
}

namespace {
// Running moments of a point set: the plane through it is the smallest eigenvector of the
// covariance at the centroid.
struct Moments {
  double n = 0, sx = 0, sy = 0, sz = 0, xx = 0, xy = 0, xz = 0, yy = 0, yz = 0, zz = 0;
  void add(const Point& p) {
    const double x = p.x, y = p.y, z = p.z;
    n += 1, sx += x, sy += y, sz += z;
    xx += x * x, xy += x * y, xz += x * z, yy += y * y, yz += y * z, zz += z * z;
  }
};
}  // namespace

GroundSegmenter::Fit GroundSegmenter::fit_segment(std::span<const std::uint32_t> idx, std::span<const Point> pts, int zone_ring, const Plane& ref,
                                                  Plane& plane) {
  // Lowest-point representative: the mean of the num_lpr lowest z. Near the car, points far
  // below the expected ground are reflections and do not count; anywhere, a handful of low
  // points that seed fewer than min_points are isolated noise and are skipped.
  zbuf_.clear();
  const float floor_z = static_cast<float>(-1.5 * p_.sensor_height);
  const bool zone0 = ring_zone_[zone_ring] == 0;
  for (auto i : idx)
    if (!zone0 || pts[i].z > floor_z) zbuf_.push_back(pts[i].z);
  const auto min_pts = static_cast<std::size_t>(p_.min_points);
  if (zbuf_.size() < min_pts) return Fit::kTooFew;
  std::size_t start = 0;
  float seed_top = 0;
  bool sorted = false;
  for (;;) {
    if (zbuf_.size() - start < min_pts) return Fit::kTooFew;
    const std::size_t k = std::min<std::size_t>(p_.num_lpr, zbuf_.size() - start);
    if (!sorted) std::nth_element(zbuf_.begin(), zbuf_.begin() + static_cast<std::ptrdiff_t>(k - 1), zbuf_.end());
    double lpr = 0;
    for (std::size_t i = start; i < start + k; ++i) lpr += zbuf_[i];
    lpr /= static_cast<double>(k);
    seed_top = static_cast<float>(lpr + p_.th_seeds);
    std::size_t below = 0;
    for (std::size_t i = start; i < zbuf_.size(); ++i) below += zbuf_[i] < seed_top;
    if (below >= min_pts) break;
    // rare: isolated low points; sort once and step past them
    if (!sorted) std::sort(zbuf_.begin(), zbuf_.end()), sorted = true;
    start += std::max<std::size_t>(below, 1);
  }
  const float seed_bottom = sorted ? zbuf_[start] : -std::numeric_limits<float>::infinity();
  Moments mo;
  for (auto i : idx)
    if (pts[i].z < seed_top && pts[i].z >= seed_bottom && (!zone0 || pts[i].z > floor_z)) mo.add(pts[i]);
  const float th = static_cast<float>(p_.th_dist);
  for (int it = 0; it < p_.num_iter; ++it) {
    if (mo.n < 3) return Fit::kTooFew;
    const Eigen::Vector3d m(mo.sx / mo.n, mo.sy / mo.n, mo.sz / mo.n);
    Eigen::Matrix3d c;
    c(0, 0) = mo.xx / mo.n - m.x() * m.x();
    c(0, 1) = c(1, 0) = mo.xy / mo.n - m.x() * m.y();
    c(0, 2) = c(2, 0) = mo.xz / mo.n - m.x() * m.z();
    c(1, 1) = mo.yy / mo.n - m.y() * m.y();
    c(1, 2) = c(2, 1) = mo.yz / mo.n - m.y() * m.z();
    c(2, 2) = mo.zz / mo.n - m.z() * m.z();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
    es.computeDirect(c);
    Eigen::Vector3d nrm = es.eigenvectors().col(0);
    if (nrm.z() < 0) nrm = -nrm;
    plane.nx = static_cast<float>(nrm.x());
    plane.ny = static_cast<float>(nrm.y());
    plane.nz = static_cast<float>(nrm.z());
    plane.d = static_cast<float>(-nrm.dot(m));
    if (it + 1 == p_.num_iter) {
      // Seeds along one scan line leave the plane's tilt undetermined.
      if (es.eigenvalues()(1) < p_.min_spread * es.eigenvalues()(2)) return Fit::kDegenerate;
      // Ground likelihood: upright, and near the car not elevated above the reference
      // ground unless flat.
      const bool upright = nrm.z() >= p_.min_normal_z;
      const bool near = zone_ring < p_.elevation_rings;
      const double above_ref = (ref.nx * m.x() + ref.ny * m.y() + ref.nz * m.z() + ref.d);
      const bool elevated = above_ref > p_.max_elevation;
      const bool flat = es.eigenvalues()(0) < p_.max_flatness;
      plane.valid = upright && (!near || !elevated || flat);
      return plane.valid ? Fit::kAccepted : Fit::kRejected;
    }
    mo = {};
    for (auto i : idx) {  // the band around the plane re-fits it
      const float h = plane.nx * pts[i].x + plane.ny * pts[i].y + plane.nz * pts[i].z + plane.d;
      if (h < th && h > -th) mo.add(pts[i]);
    }
  }
  return Fit::kTooFew;  // not reached: the last iteration returns
}

std::size_t GroundSegmenter::remove_feet(std::span<const Point> pts, const RangeImage& img, std::vector<std::uint8_t>& ground) const {
  const float slope = static_cast<float>(std::tan(p_.foot_angle_deg * std::numbers::pi / 180));
  const float min_rise = static_cast<float>(p_.foot_min_rise);
  std::size_t feet = 0;
  // a ground candidate below a steep rise to a non-ground return is a foot
  const auto foot = [&](std::size_t i, int row, int col) {
    const int up_row = row + img.up();
    if (up_row < 0 || up_row >= img.rows()) return false;
    const std::int32_t q = img.at(up_row, col);
    if (q == RangeImage::kEmpty || ground[static_cast<std::size_t>(q)]) return false;  // only a structure above makes a foot
    const Point& a = pts[i];
    const Point& b = pts[static_cast<std::size_t>(q)];
    const float rise = b.z - a.z;
    const float run = std::abs(std::sqrt(b.x * b.x + b.y * b.y) - std::sqrt(a.x * a.x + a.y * a.y));
    return rise > min_rise && rise > slope * run;
  };
  // Each column from its highest ring down, so a wall's returns turn non-ground one after
  // the other from the top (the ground in front of it does not rise steeply and stops it).
  for (int col = 0; col < img.cols(); ++col)
    for (int k = 0; k < img.rows(); ++k) {
      const int row = img.up() > 0 ? img.rows() - 1 - k : k;
      const std::int32_t i = img.at(row, col);
      if (i == RangeImage::kEmpty || !ground[static_cast<std::size_t>(i)]) continue;
      if (foot(static_cast<std::size_t>(i), row, col)) ground[static_cast<std::size_t>(i)] = 0, ++feet;
    }
  // Points sharing a pixel with a nearer one: the same test against the ring above.
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const std::int32_t px = img.pixel_of(i);
    if (!ground[i] || px == RangeImage::kEmpty || img.at(px / img.cols(), px % img.cols()) == static_cast<std::int32_t>(i)) continue;
    if (foot(i, px / img.cols(), px % img.cols())) ground[i] = 0, ++feet;
  }
  return feet;
}

GroundStats GroundSegmenter::segment(std::span<const Point> pts, std::vector<std::uint8_t>& ground, const RangeImage* image) {
  GroundStats st;
  const std::size_t n = pts.size();
  ground.assign(n, 0);
  height_.assign(n, 1e3f);  // out of every segment (too near or far): unknown, taken as high
  zbuf_.reserve(n);  // a segment holds at most every point
  bin_of_.resize(n);
  bin_start_.assign(static_cast<std::size_t>(bins_) + 2, 0);
  const auto none = static_cast<std::uint32_t>(bins_);
  const double two_pi = 2 * std::numbers::pi;
  for (std::size_t i = 0; i < n; ++i) {
    const double r = std::sqrt(static_cast<double>(pts[i].x) * pts[i].x + static_cast<double>(pts[i].y) * pts[i].y);
    std::uint32_t b = none;
    if (r >= p_.min_range && r < p_.max_range) {
      const auto ring = static_cast<int>(std::upper_bound(ring_bounds_.begin(), ring_bounds_.end(), r) - ring_bounds_.begin());
      if (ring < static_cast<int>(ring_bounds_.size())) {
        double th = fast_atan2(pts[i].y, pts[i].x);
        if (th < 0) th += two_pi;
        const int sectors = ring_sectors_[ring];
        const int s = std::min(sectors - 1, static_cast<int>(th / two_pi * sectors));
        b = static_cast<std::uint32_t>(ring_first_bin_[ring] + s);
      }
    }
    bin_of_[i] = b;
    ++bin_start_[b + 1];
  }
  for (std::size_t b = 1; b < bin_start_.size(); ++b) bin_start_[b] += bin_start_[b - 1];
  order_.resize(n);
  {
    // counting sort of the point indices by segment (stable: input order inside a segment)
    std::vector<std::uint32_t>& fill = seeds_;
    fill.assign(bin_start_.begin(), bin_start_.end() - 1);
    for (std::size_t i = 0; i < n; ++i) order_[fill[bin_of_[i]]++] = static_cast<std::uint32_t>(i);
  }
  planes_.assign(static_cast<std::size_t>(bins_), Plane{});
  // Rings outward: each segment's reference is the ground of the segment inward at the same
  // angle (the flat ground at -sensor_height for the first ring), so that elevation is
  // judged against the ground nearer the sensor, and segments with too few points or a
  // degenerate spread (one scan line) are classified against it.
  const Plane flat{0, 0, 1, static_cast<float>(p_.sensor_height), true};
  const auto classify = [&](std::span<const std::uint32_t> idx, const Plane& pl) {
    for (auto i : idx) {
      const float h = pl.nx * pts[i].x + pl.ny * pts[i].y + pl.nz * pts[i].z + pl.d;
      ground[i] = h < p_.th_dist && h > -p_.mirror_margin;
      height_[i] = h;
    }
  };
  const auto measure = [&](std::span<const std::uint32_t> idx, const Plane& pl) {
    for (auto i : idx) height_[i] = pl.nx * pts[i].x + pl.ny * pts[i].y + pl.nz * pts[i].z + pl.d;
  };
  for (int ring = 0; ring < static_cast<int>(ring_bounds_.size()); ++ring) {
    for (int s = 0; s < ring_sectors_[ring]; ++s) {
      const int b = ring_first_bin_[ring] + s;
      const Plane& ref = ring == 0 ? flat
                                   : planes_[ring_first_bin_[ring - 1] +
                                             std::min(ring_sectors_[ring - 1] - 1, (2 * s + 1) * ring_sectors_[ring - 1] / (2 * ring_sectors_[ring]))];
      const std::span<const std::uint32_t> idx(order_.data() + bin_start_[b], bin_start_[b + 1] - bin_start_[b]);
      Plane& pl = planes_[b];
      pl = ref;
      if (idx.size() < static_cast<std::size_t>(p_.min_points)) {
        classify(idx, ref);
        continue;
      }
      Plane fit;
      const Fit f = fit_segment(idx, pts, ring, ref, fit);
      if (f == Fit::kAccepted) {
        ++st.segments_fitted;
        pl = fit;
        classify(idx, fit);
      } else if (f == Fit::kRejected) {
        ++st.segments_rejected;  // an object's segment: non-ground; the ground beyond keeps the reference
        measure(idx, ref);
      } else {
        classify(idx, ref);
      }
    }
  }
  // Nearer than min_range (no segment there): against the level ground at -sensor_height.
  for (std::size_t i = 0; i < n; ++i) {
    if (bin_of_[i] != none) continue;
    const double r = std::sqrt(static_cast<double>(pts[i].x) * pts[i].x + static_cast<double>(pts[i].y) * pts[i].y);
    if (r >= p_.min_range) continue;  // beyond max_range: non-ground (Patchwork's convention)
    const float h = pts[i].z + static_cast<float>(p_.sensor_height);
    height_[i] = h;
    ground[i] = h < p_.th_dist && h > -p_.mirror_margin;
  }
  if (image) st.feet = remove_feet(pts, *image, ground);
  for (std::size_t i = 0; i < n; ++i) st.ground += ground[i];
  st.non_ground = n - st.ground;
  return st;
}

}  // namespace onestack::lidar
