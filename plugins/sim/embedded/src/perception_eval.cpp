#include "perception_eval.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "onestack/metrics/ospa.hpp"

namespace onestack::sim::judge {

PerceptionResult evaluate_perception(const std::vector<PerceptionSample>& samples, const PerceptionParams& p) {
  PerceptionResult r;
  if (samples.empty()) return r;
  r.evaluated = true;
  r.frames = samples.size();
  struct History {
    double first_visible = -1, first_matched = -1;
    std::uint64_t last_track = 0;
    int unmatched_run = 0;
    bool lost_counted = false, matched_once = false;
  };
  std::map<std::uint64_t, History> hist;
  double ospa_sum = 0;
  std::size_t ospa_frames = 0;
  std::size_t standing_frames = 0, standing_ok = 0, false_objects = 0;
  std::vector<msgs::Point2> truth_pts, seen_pts;
  std::vector<int> matched_unjudged;
  for (const auto& s : samples) {
    truth_pts.clear();
    seen_pts.clear();
    // Greedy nearest matching inside the gate (the metric's own assignment is optimal).
    std::vector<std::pair<double, std::pair<std::size_t, std::size_t>>> pairs;
    for (std::size_t i = 0; i < s.truth.size(); ++i)
      for (std::size_t j = 0; j < s.seen.size(); ++j) {
        const double d = std::hypot(s.truth[i].x - s.seen[j].x, s.truth[i].y - s.seen[j].y);
        if (d <= p.gate) pairs.push_back({d, {i, j}});
      }
    std::sort(pairs.begin(), pairs.end());
    std::vector<int> match_of_truth(s.truth.size(), -1), used(s.seen.size(), 0);
    for (const auto& [d, ij] : pairs)
      if (match_of_truth[ij.first] < 0 && !used[ij.second]) match_of_truth[ij.first] = static_cast<int>(ij.second), used[ij.second] = 1;
    for (std::size_t j = 0; j < s.seen.size(); ++j)
      if (!used[j] && std::hypot(s.seen[j].x - s.ego_x, s.seen[j].y - s.ego_y) <= p.range) ++false_objects;
    // objects matching an actor not judged as moving now (left out of OSPA below)
    matched_unjudged.assign(s.seen.size(), 0);
    for (std::size_t i = 0; i < s.truth.size(); ++i) {
      const auto& a = s.truth[i];
      const bool judged = a.visible && std::hypot(a.x - s.ego_x, a.y - s.ego_y) <= p.range;
      if (judged && a.speed <= p.standing_speed) {
        ++standing_frames;
        standing_ok += a.in_costmap || match_of_truth[i] >= 0;
      }
      if (!judged || a.speed < p.moving_speed) {
        hist[a.id].unmatched_run = 0;  // not judged now: a gap is no loss
        if (match_of_truth[i] >= 0) matched_unjudged[static_cast<std::size_t>(match_of_truth[i])] = 1;
        continue;
      }
      truth_pts.push_back({a.x, a.y});
      auto& h = hist[a.id];
      if (h.first_visible < 0) h.first_visible = s.t;
      const int j = match_of_truth[i];
      if (j >= 0) {
        const std::uint64_t track = s.seen[static_cast<std::size_t>(j)].id;
        if (h.matched_once && track != h.last_track) {
          ++r.id_switches;
          r.events.push_back({s.t, "id_switch", a.id, a.x, a.y, 0, h.last_track, track});
        }
        if (!h.matched_once) h.first_matched = s.t;
        h.matched_once = true, h.last_track = track, h.unmatched_run = 0;
      } else if (h.matched_once && s.t - h.first_visible >= p.settle_s) {
        if (++h.unmatched_run == p.lost_frames) {
          ++r.lost_tracks;
          double nearest = -1;
          for (const auto& o : s.seen) {
            const double d = std::hypot(o.x - a.x, o.y - a.y);
            if (nearest < 0 || d < nearest) nearest = d;
          }
          r.events.push_back({s.t, "lost", a.id, a.x, a.y, nearest, h.last_track, 0});
        }
      }
    }
    // OSPA between the judged moving actors and the reported objects in range, leaving out
    // objects that match an actor not judged as moving now (a slow or standing one that
    // perception rightly reports); frames with neither do not count.
    for (std::size_t j = 0; j < s.seen.size(); ++j)
      if (!matched_unjudged[j] && std::hypot(s.seen[j].x - s.ego_x, s.seen[j].y - s.ego_y) <= p.range + p.gate)
        seen_pts.push_back({s.seen[j].x, s.seen[j].y});
    if (!truth_pts.empty() || !seen_pts.empty()) {
      const double d = metrics::ospa(truth_pts, seen_pts, p.ospa_c, p.ospa_p);
      ospa_sum += d, ++ospa_frames;
      r.ospa_max = std::max(r.ospa_max, d);
    }
  }
  r.ospa_mean = ospa_frames ? ospa_sum / static_cast<double>(ospa_frames) : 0;
  double lat_sum = 0;
  int lat_n = 0;
  const double t_end = samples.back().t;
  for (const auto& [id, h] : hist) {
    if (h.first_visible < 0) continue;
    ++r.moving_actors;
    if (h.matched_once) {
      const double l = h.first_matched - h.first_visible;
      lat_sum += l, ++lat_n, r.latency_max_s = std::max(r.latency_max_s, l);
    } else if (t_end - h.first_visible >= p.settle_s) {
      ++r.never_matched;
    }
  }
  r.latency_mean_s = lat_n ? lat_sum / lat_n : 0;
  r.standing_covered = standing_frames ? static_cast<double>(standing_ok) / standing_frames : 1;
  r.false_objects_per_frame = static_cast<double>(false_objects) / samples.size();
  return r;
}

}  // namespace onestack::sim::judge
