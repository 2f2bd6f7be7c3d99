#include "onestack/lidar/clustering.hpp"

#include <cmath>
#include <stdexcept>

namespace onestack::lidar {

Clusterer::Clusterer(ClusterParams p) : p_(p) {
  if (!(p_.d_min > 0) || !(p_.k >= 0) || !(p_.k_vertical >= 0) || p_.skip < 0 || p_.min_points < 1 || p_.max_points < p_.min_points)
    throw std::invalid_argument("clustering: need d_min > 0, k >= 0, skip >= 0, 1 <= min_points <= max_points");
}

std::uint32_t Clusterer::find(std::uint32_t a) {
  while (parent_[a] != a) a = parent_[a] = parent_[parent_[a]];  // path halving
  return a;
}

void Clusterer::unite(std::uint32_t a, std::uint32_t b) {
  a = find(a), b = find(b);
  if (a == b) return;
  if (size_[a] < size_[b]) std::swap(a, b);
  parent_[b] = a;
  size_[a] += size_[b];
}

ClusterStats Clusterer::cluster(std::span<const Point> pts, const RangeImage& img, const SensorLayout& layout,
                                std::span<const std::uint8_t> ground, std::vector<std::uint32_t>& label,
                                std::span<const float> heights) {
  const int rows = img.rows(), cols = img.cols();
  const std::size_t n_px = static_cast<std::size_t>(rows) * cols;
  parent_.resize(n_px);
  size_.assign(n_px, 1);
  for (std::uint32_t i = 0; i < n_px; ++i) parent_[i] = i;
  // Angle between neighbouring rows (from the layout, else a uniform guess).
  row_gap_.assign(static_cast<std::size_t>(std::max(rows, 1)), 0.0);
  for (int r = 0; r + 1 < rows; ++r)
    row_gap_[r] = r + 1 < static_cast<int>(layout.ring_elevation.size())
                      ? std::abs(layout.ring_elevation[r + 1] - layout.ring_elevation[r])
                      : 0.02;
  const auto valid = [&](int r, int c) -> std::int32_t {
    const std::int32_t q = img.at(r, c);
    return q != RangeImage::kEmpty && !ground[static_cast<std::size_t>(q)] ? q : RangeImage::kEmpty;
  };
  const float low = static_cast<float>(p_.low_height);
  // 1: connected; 0: not; -1: b is an occluder well in front of a (a map connection may
  // look past it).
  // alpha: the angle between the beams of a and b outside occluders; hidden: the angle an
  // occluder covers between them, which widens the gate by the surface's own spacing only.
  const auto close = [&](std::int32_t a, std::int32_t b, double alpha, double hidden, double k, bool across) {
    const Point& p = pts[static_cast<std::size_t>(a)];
    const Point& q = pts[static_cast<std::size_t>(b)];
    const double ra = img.range(static_cast<std::size_t>(a)), rb = img.range(static_cast<std::size_t>(b));
    const double thr = p_.d_min + std::min(ra, rb) * (k * alpha + hidden);
    const double dx = p.x - q.x, dy = p.y - q.y, dz = p.z - q.z;
    // Low returns of neighbouring rings do not join: a kerb does not bridge to a wheel.
    if (across && !heights.empty() && heights[static_cast<std::size_t>(a)] < low && heights[static_cast<std::size_t>(b)] < low) return 0;
    if (dx * dx + dy * dy + dz * dz < thr * thr) return 1;
    return rb < ra - thr ? -1 : 0;
  };
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const std::int32_t a = valid(r, c);
      if (a == RangeImage::kEmpty) continue;
      const std::uint32_t pa = static_cast<std::uint32_t>(r * cols + c);
      // along the row: the next valid pixel within skip + 1 columns
      for (int s = 1, gaps = 0, occluders = 0; gaps <= p_.skip && occluders <= p_.occluder_skip && s < cols; ++s) {
        int cc = c + s;
        if (cc >= cols) {
          if (!img.wraps()) break;
          cc -= cols;
        }
        const std::int32_t b = valid(r, cc);
        if (b == RangeImage::kEmpty) {
          ++gaps;
          continue;
        }
        const int k = close(a, b, (1 + gaps) * layout.az_step, occluders * layout.az_step, p_.k, false);
        if (k < 0) {
          ++occluders;
          continue;
        }
        if (k > 0) unite(pa, static_cast<std::uint32_t>(r * cols + cc));
        break;
      }
      // along the column: the next valid pixel within skip + 1 rows
      double alpha = 0, hidden = 0;
      for (int s = 1, gaps = 0, occluders = 0; gaps <= p_.skip && occluders <= p_.occluder_skip && r + s < rows; ++s) {
        const std::int32_t b = valid(r + s, c);
        if (b == RangeImage::kEmpty) {
          alpha += row_gap_[r + s - 1];
          ++gaps;
          continue;
        }
        const int k = close(a, b, alpha + row_gap_[r + s - 1], hidden, p_.k_vertical, true);
        if (k < 0) {
          hidden += row_gap_[r + s - 1];
          ++occluders;
          continue;
        }
        if (k > 0) unite(pa, static_cast<std::uint32_t>((r + s) * cols + c));
        break;
      }
    }
  }
  // Points take their pixel's component; components are numbered by first point.
  ClusterStats st;
  label.assign(pts.size(), 0);
  id_of_root_.assign(n_px, 0);
  std::uint32_t next = 0;
  // sizes in points (a pixel may hold several points)
  std::vector<std::uint32_t>& count = size_;
  count.assign(n_px, 0);
  for (std::size_t i = 0; i < pts.size(); ++i)
    if (!ground[i] && img.pixel_of(i) != RangeImage::kEmpty) ++count[find(static_cast<std::uint32_t>(img.pixel_of(i)))];
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (ground[i]) continue;
    const std::int32_t px = img.pixel_of(i);
    if (px == RangeImage::kEmpty || valid(px / cols, px % cols) == RangeImage::kEmpty) {
      ++st.unclustered;
      continue;
    }
    const std::uint32_t root = find(static_cast<std::uint32_t>(px));
    if (count[root] < static_cast<std::uint32_t>(p_.min_points) || count[root] > static_cast<std::uint32_t>(p_.max_points)) {
      ++st.unclustered;
      continue;
    }
    if (id_of_root_[root] == 0) id_of_root_[root] = ++next;
    label[i] = id_of_root_[root];
    ++st.clustered_points;
  }
  st.clusters = next;
  return st;
}

}  // namespace onestack::lidar
