#include "onestack/lidar/pipeline.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace onestack::lidar {

namespace {
using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point& t) {
  const auto now = Clock::now();
  const double ms = std::chrono::duration<double, std::milli>(now - t).count();
  t = now;
  return ms;
}
std::uint32_t find(std::vector<std::uint32_t>& parent, std::uint32_t a) {
  while (parent[a] != a) a = parent[a] = parent[parent[a]];
  return a;
}
}  // namespace

LidarPipeline::LidarPipeline(PipelineParams p, std::vector<SensorSetup> sensors)
    : p_(p), sensors_(std::move(sensors)), tracker_(p.tracker), costmap_(p.costmap) {
  if (sensors_.empty()) throw std::invalid_argument("lidar pipeline: no sensor");
  if (!(p_.merge_distance >= 0 && p_.static_speed >= 0)) throw std::invalid_argument("lidar pipeline: merge_distance and static_speed must be >= 0");
  for (const auto& s : sensors_) {
    if (s.layout.rows < 1 || s.layout.cols < 1 || !(s.layout.az_step > 0))
      throw std::invalid_argument("lidar pipeline: sensor '" + s.layout.name + "' needs rows, columns and an azimuth step");
    per_.push_back({{}, {}, {}, {}, {}, GroundSegmenter(s.ground), Clusterer(p_.clusters), 0, 0});
  }
  // Buffers sized for the sensors' full range images up front: a frame within them never
  // allocates (larger scans grow them once).
  std::size_t total = 0;
  for (std::size_t k = 0; k < sensors_.size(); ++k) {
    const auto n = static_cast<std::size_t>(sensors_[k].layout.rows) * sensors_[k].layout.cols;
    per_[k].pts.reserve(n), per_[k].ground.reserve(n), per_[k].skip_mark.reserve(n), per_[k].label.reserve(n);
    per_[k].image.reserve(n), per_[k].segmenter.reserve(n);
    total += n;
  }
  xy_.reserve(total), merged_xy_.reserve(total);
  for (auto* v : {&cluster_parent_, &cluster_fill_, &detection_of_cluster_, &group_members_, &group_fill_}) v->reserve(4096);
  group_start_.reserve(4097);
  clusters_.reserve(4096), detections_.reserve(1024), motion_.reserve(2048), dynamic_.reserve(2048), rays_.reserve(sensors_.size());
  pose_of_scan_.reserve(sensors_.size());
}

void LidarPipeline::process(double ego_x, double ego_y, double ego_yaw, double dt, std::span<const std::span<const Point>> scans,
                            std::span<const ScanPose> scan_poses) {
  if (scans.size() != sensors_.size()) throw std::invalid_argument("lidar pipeline: one scan (or an empty one) per sensor");
  if (!scan_poses.empty() && scan_poses.size() != sensors_.size()) throw std::invalid_argument("lidar pipeline: one scan pose per sensor");
  auto t = Clock::now();
  times_ = {};
  const double ce = std::cos(ego_yaw), se = std::sin(ego_yaw);
  pose_of_scan_.assign(sensors_.size(), ScanPose{ego_x, ego_y, ego_yaw});
  for (std::size_t k = 0; k < scan_poses.size(); ++k) pose_of_scan_[k] = scan_poses[k];
  // Per sensor: cut out the ego, range image, ground.
  for (std::size_t k = 0; k < sensors_.size(); ++k) {
    const auto& m = sensors_[k];
    auto& s = per_[k];
    s.pts.clear();
    s.pts.reserve(scans[k].size());
    const double cm = std::cos(m.yaw), sm = std::sin(m.yaw);
    const double hl = p_.ego_length / 2 + p_.ego_margin, hw = p_.ego_width / 2 + p_.ego_margin;
    for (const auto& p : scans[k]) {
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
        ++bad_points_;
        continue;
      }
      const double vx = m.x + p.x * cm - p.y * sm - p_.ego_center_x, vy = m.y + p.x * sm + p.y * cm;
      if (p_.ego_length > 0 && std::abs(vx) < hl && std::abs(vy) < hw) continue;
      s.pts.push_back(p);
    }
    s.image.build(m.layout, s.pts);
    s.segmenter.segment(s.pts, s.ground, &s.image);
  }
  times_.ground = ms_since(t);
  // Per sensor: clusters; then their points to the odometry frame.
  clusters_.clear();
  xy_.clear();
  std::size_t total = 0;
  for (const auto& s : per_) total += s.pts.size();
  xy_.reserve(total), merged_xy_.reserve(total);
  for (std::size_t k = 0; k < sensors_.size(); ++k) {
    const auto& m = sensors_[k];
    auto& s = per_[k];
    const auto st = s.clusterer.cluster(s.pts, s.image, m.layout, s.ground, s.label, s.segmenter.heights());
    s.first_cluster = clusters_.size();
    s.clusters = st.clusters;
    for (std::size_t c = 0; c < st.clusters; ++c) clusters_.push_back(Cluster{k});
    // points grouped by cluster: counts, offsets, fill
    for (std::size_t i = 0; i < s.pts.size(); ++i)
      if (s.label[i]) ++clusters_[s.first_cluster + s.label[i] - 1].count;
    std::uint32_t off = static_cast<std::uint32_t>(xy_.size());
    for (std::size_t c = 0; c < st.clusters; ++c) clusters_[s.first_cluster + c].offset = off, off += clusters_[s.first_cluster + c].count;
    xy_.resize(off);
    cluster_fill_.assign(st.clusters, 0);
    const double cm = std::cos(m.yaw), sm = std::sin(m.yaw);
    // the vehicle where this scan was taken
    const ScanPose& at = pose_of_scan_[k];
    const double cs = std::cos(at.yaw), ss = std::sin(at.yaw);
    for (std::size_t i = 0; i < s.pts.size(); ++i) {
      if (!s.label[i]) continue;
      const auto& p = s.pts[i];
      const double vx = m.x + p.x * cm - p.y * sm, vy = m.y + p.x * sm + p.y * cm;
      const double wx = at.x + vx * cs - vy * ss, wy = at.y + vx * ss + vy * cs, wz = m.z + p.z;
      Cluster& c = clusters_[s.first_cluster + s.label[i] - 1];
      xy_[c.offset + cluster_fill_[s.label[i] - 1]++] = {wx, wy};
      c.min_x = std::min(c.min_x, wx), c.max_x = std::max(c.max_x, wx);
      c.min_y = std::min(c.min_y, wy), c.max_y = std::max(c.max_y, wy);
      c.z_min = std::min(c.z_min, wz), c.z_max = std::max(c.z_max, wz);
    }
  }
  times_.clusters = ms_since(t);
  // Merge clusters of different sensors whose closest points are within merge_distance.
  const std::size_t nc = clusters_.size();
  cluster_parent_.resize(nc);
  for (std::uint32_t i = 0; i < nc; ++i) cluster_parent_[i] = i;
  const double md = p_.merge_distance, md2 = md * md;
  for (std::size_t a = 0; a < nc; ++a)
    for (std::size_t b = a + 1; b < nc; ++b) {
      const Cluster &A = clusters_[a], &B = clusters_[b];
      if (A.sensor == B.sensor) continue;
      if (A.min_x - md > B.max_x || B.min_x - md > A.max_x || A.min_y - md > B.max_y || B.min_y - md > A.max_y) continue;
      if (find(cluster_parent_, static_cast<std::uint32_t>(a)) == find(cluster_parent_, static_cast<std::uint32_t>(b))) continue;
      bool near = false;
      const std::uint32_t sa = std::max<std::uint32_t>(1, A.count / 64), sb = std::max<std::uint32_t>(1, B.count / 64);
      for (std::uint32_t i = 0; i < A.count && !near; i += sa)
        for (std::uint32_t j = 0; j < B.count; j += sb) {
          const double dx = xy_[A.offset + i].x - xy_[B.offset + j].x, dy = xy_[A.offset + i].y - xy_[B.offset + j].y;
          if (dx * dx + dy * dy < md2) {
            near = true;
            break;
          }
        }
      if (near) cluster_parent_[find(cluster_parent_, static_cast<std::uint32_t>(b))] = find(cluster_parent_, static_cast<std::uint32_t>(a));
    }
  // One detection per merged group that looks like an object: clusters ordered by their
  // group (counting sort on the root), each group boxed once.
  detections_.clear();
  detection_of_cluster_.assign(nc, ~0u);
  group_start_.assign(nc + 1, 0);
  for (std::size_t c = 0; c < nc; ++c) ++group_start_[find(cluster_parent_, static_cast<std::uint32_t>(c)) + 1];
  for (std::size_t r = 1; r <= nc; ++r) group_start_[r] += group_start_[r - 1];
  group_members_.resize(nc);
  group_fill_.assign(group_start_.begin(), group_start_.end() - 1);
  for (std::size_t c = 0; c < nc; ++c) group_members_[group_fill_[find(cluster_parent_, static_cast<std::uint32_t>(c))]++] = static_cast<std::uint32_t>(c);
  for (std::size_t root = 0; root < nc; ++root) {
    const std::uint32_t first = group_start_[root], last = group_start_[root + 1];
    if (first == last) continue;
    merged_xy_.clear();
    double z_min = 1e300, z_max = -1e300;
    for (std::uint32_t g = first; g < last; ++g) {
      const Cluster& C = clusters_[group_members_[g]];
      merged_xy_.insert(merged_xy_.end(), xy_.begin() + C.offset, xy_.begin() + C.offset + C.count);
      z_min = std::min(z_min, C.z_min), z_max = std::max(z_max, C.z_max);
    }
    if (z_max - z_min < p_.min_object_height) continue;
    Box b = fit_box(merged_xy_, p_.boxes);
    b.z_min = z_min, b.z_max = z_max;
    if (std::max(b.length, b.width) > p_.max_object_length) continue;
    Detection d;
    d.x = b.cx, d.y = b.cy, d.z = (z_min + z_max) / 2, d.box = b;
    d.cls = classify_box(b, &d.class_confidence);
    for (std::uint32_t g = first; g < last; ++g) detection_of_cluster_[group_members_[g]] = static_cast<std::uint32_t>(detections_.size());
    detections_.push_back(d);
  }
  anchor_to_tracks(ego_x, ego_y);
  times_.objects = ms_since(t);
  tracker_.step(dt, detections_);
  classify_motion();
  times_.tracks = ms_since(t);
  // Costmap: every sensor's rays; points of dynamic objects block rays but are not marked.
  rays_.clear();
  const auto& labels = tracker_.detection_labels();
  for (std::size_t k = 0; k < sensors_.size(); ++k) {
    auto& s = per_[k];
    s.skip_mark.assign(s.pts.size(), 0);
    for (std::size_t i = 0; i < s.pts.size(); ++i) {
      if (!s.label[i]) continue;
      const std::uint32_t d = detection_of_cluster_[s.first_cluster + s.label[i] - 1];
      if (d == ~0u || d >= labels.size()) continue;
      for (const Track* tr : dynamic_)
        if (tr->label == labels[d]) s.skip_mark[i] = 1;
    }
    const auto& m = sensors_[k];
    SensorRays r;
    r.points = s.pts;
    r.image = &s.image;
    r.ground = s.ground;
    r.skip_mark = s.skip_mark;
    const ScanPose& at = pose_of_scan_[k];
    r.x = at.x + m.x * std::cos(at.yaw) - m.y * std::sin(at.yaw);
    r.y = at.y + m.x * std::sin(at.yaw) + m.y * std::cos(at.yaw);
    r.yaw = at.yaw + m.yaw;
    r.height = m.z;
    r.az_step = m.layout.az_step;
    rays_.push_back(r);
  }
  // The window reaches further ahead than behind: its centre leads the ego by costmap_ahead.
  costmap_.update(ego_x + p_.costmap_ahead * ce, ego_y + p_.costmap_ahead * se, rays_);
  times_.costmap = ms_since(t);
}

// Static or dynamic with hysteresis: a box's centre jitters as the view changes, so a
// track turns dynamic only after moving_frames frames at or above static_speed, and static
// again after static_frames frames below it. A pedestrian (a confident class) turns
// dynamic sooner (moving_frames_pedestrian) and, once it has walked, stays an object while
// it stands: it may step out at any moment. (A standing pedestrian never seen walking is a
// costmap obstacle: small upright things, like the pieces of a fence, look the same.)
void LidarPipeline::classify_motion() {
  std::erase_if(motion_, [&](const Motion& m) {
    for (const auto& tr : tracker_.tracks())
      if (tr.label == m.label) return false;
    return true;
  });
  dynamic_.clear();
  for (const auto& tr : tracker_.tracks()) {
    Motion* m = nullptr;
    for (auto& x : motion_)
      if (x.label == tr.label) m = &x;
    if (!m) m = &motion_.emplace_back(Motion{tr.label});
    if (tr.misses > 0) {  // coasting: keep the state; a moving object stays reported a few frames
      if (tr.confirmed && m->dynamic && tr.misses <= p_.coast_frames) dynamic_.push_back(&tr);
      continue;
    }
    if (tr.speed() >= p_.static_speed) ++m->fast, m->slow = 0;
    else ++m->slow, m->fast = 0;
    const bool pedestrian = tr.cls == msgs::ObjectClass::kPedestrian && tr.class_confidence >= 0.5;
    if (!m->dynamic && m->fast >= (pedestrian ? p_.moving_frames_pedestrian : p_.moving_frames)) m->dynamic = m->moved = true;
    if (m->dynamic && m->slow >= p_.static_frames) m->dynamic = false;
    if (tr.confirmed && (m->dynamic || (pedestrian && m->moved))) dynamic_.push_back(&tr);
  }
}

// A box from the visible sides is biased: its centre moves as more of the object comes
// into view (a parked car's centre "drives" forward as the ego passes it). The corner of the
// box nearest the sensor is a fixed point of the object, so a detection near a track with a
// larger extent is re-centred from that corner with the track's extent.
void LidarPipeline::anchor_to_tracks(double ego_x, double ego_y) {
  for (auto& d : detections_) {
    const Track* best = nullptr;
    double best_d = p_.anchor_distance;
    for (const auto& tr : tracker_.tracks()) {
      const double dist = std::hypot(tr.x[0] - d.x, tr.x[1] - d.y);
      if (tr.hits > 0 && dist < best_d) best_d = dist, best = &tr;
    }
    if (!best || !best->heading_known) continue;  // which side is the length is still a guess
    const Box& b = d.box;
    // the box's axes: e1 along yaw, e2 across; which one is the track's length axis
    const double c = std::cos(b.yaw), s = std::sin(b.yaw);
    const bool len_on_e1 = std::abs(std::cos(best->heading - b.yaw)) >= std::abs(std::sin(best->heading - b.yaw));
    const double known1 = len_on_e1 ? best->length : best->width, known2 = len_on_e1 ? best->width : best->length;
    const double full1 = std::max(b.length, known1), full2 = std::max(b.width, known2);
    // nearest corner to the ego
    double cx = 0, cy = 0, best_r = 1e300;
    int s1 = 0, s2 = 0;
    for (int i : {-1, 1})
      for (int j : {-1, 1}) {
        const double x = b.cx + i * b.length / 2 * c - j * b.width / 2 * s, y = b.cy + i * b.length / 2 * s + j * b.width / 2 * c;
        const double r = std::hypot(x - ego_x, y - ego_y);
        if (r < best_r) best_r = r, cx = x, cy = y, s1 = i, s2 = j;
      }
    // from that corner into the box by the full extent
    const double h1 = -s1 * full1 / 2, h2 = -s2 * full2 / 2;
    d.x = cx + h1 * c - h2 * s;
    d.y = cy + h1 * s + h2 * c;
    d.box.cx = d.x, d.box.cy = d.y, d.box.length = full1, d.box.width = full2;
    // More of the object came into view: its centre moves by half the growth, away from the
    // corner. That is not motion; the track moves with it.
    const double g1 = -s1 * (full1 - known1) / 2, g2 = -s2 * (full2 - known2) / 2;
    if (best->hits > 1 && (std::abs(g1) > 1e-6 || std::abs(g2) > 1e-6)) tracker_.shift(best->label, g1 * c - g2 * s, g1 * s + g2 * c);
  }
}

void LidarPipeline::fill_objects(msgs::ObjectList& out) const {
  out.objects.clear();
  out.objects.reserve(std::max<std::size_t>(dynamic_.size(), 256));  // once per loaned list (about 80 kB)
  for (const Track* t : dynamic_) {
    msgs::Object o;
    o.id = t->label;
    o.classification = t->cls;
    o.class_confidence = t->class_confidence;
    o.position = {t->x[0], t->x[1], t->z};
    o.extent = {t->length, t->width, t->height};
    o.heading = t->heading;
    const double c = std::cos(t->heading), s = std::sin(t->heading);
    o.velocity = t->x[2] * c + t->x[3] * s;
    // covariance over x, y, heading, v, yaw rate (row-major 5 x 5)
    o.covariance[0] = t->P(0, 0), o.covariance[1] = t->P(0, 1);
    o.covariance[5] = t->P(1, 0), o.covariance[6] = t->P(1, 1);
    const double vv = c * c * t->P(2, 2) + 2 * c * s * t->P(2, 3) + s * s * t->P(3, 3);
    const double speed = std::max(t->speed(), 0.5);
    o.covariance[12] = (s * s * t->P(2, 2) - 2 * c * s * t->P(2, 3) + c * c * t->P(3, 3)) / (speed * speed);  // heading from velocity
    o.covariance[18] = vv;
    o.covariance[24] = 0.1;  // yaw rate is not estimated by the CV model
    out.objects.push_back(o);
  }
}

}  // namespace onestack::lidar
