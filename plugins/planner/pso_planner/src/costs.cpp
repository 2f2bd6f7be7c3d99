#include "costs.hpp"

#include <algorithm>
#include <cmath>

namespace onestack::pso {
namespace {

msgs::Point2 body_centre(const PoseSample& p, const EgoShape& e) {
  return {p.x + e.to_centre * p.ch, p.y + e.to_centre * p.sh};
}

}  // namespace

Cost ProgressTerm::evaluate(const Evaluated& e, const Scene&) const {
  return {-(e.frenet.back().s - e.frenet.front().s), 0};
}

Cost LaneOffsetTerm::evaluate(const Evaluated& e, const Scene&) const {
  double c = 0;
  for (std::size_t i = 1; i < e.frenet.size(); ++i) c += e.frenet[i].d * e.frenet[i].d * e.dt;
  return {c, 0};
}

Cost ComfortTerm::evaluate(const Evaluated& e, const Scene&) const {
  Cost c;
  for (std::size_t i = 1; i < e.poses.size(); ++i) {
    const auto& p = e.poses[i];
    const double jerk = (p.a - e.poses[i - 1].a) / e.dt, lat = p.v * p.v * p.kappa;
    c.soft += (fa_ * p.a * p.a + fj_ * jerk * jerk + fl_ * lat * lat) * e.dt;
    if (std::abs(lat) > lat_bound_) c.hard += (std::abs(lat) - lat_bound_) * e.dt;
  }
  return c;
}

Cost SpeedTerm::evaluate(const Evaluated& e, const Scene& s) const {
  const auto& st = s.reference.stations();
  double c = 0;
  for (std::size_t i = 1; i < e.poses.size(); ++i) {
    const auto& ref = st[e.frenet[i].station];
    const double v = e.poses[i].v, dv = v - ref.v_ref, over = std::max(0.0, v - ref.limit);
    c += ((dv > 0 ? dv * dv : under_ * dv * dv) + over_ * over * over) * e.dt;
  }
  return {c, 0};
}

Cost StopTerm::evaluate(const Evaluated& e, const Scene& s) const {
  if (!s.has_stop) return {};
  const double s0 = e.frenet.front().s, v0 = e.poses.front().v;
  const double overshoot = std::max(0.0, e.frenet.back().s - s.stop_s);
  if (overshoot <= 0) return {};
  const bool can_stop = s.stop_s - s0 >= v0 * v0 / (2 * d_max_);
  return can_stop ? Cost{overshoot, overshoot} : Cost{overshoot, 0};
}

Cost ClearanceTerm::evaluate(const Evaluated& e, const Scene& s) const {
  Cost c;
  const EgoShape& ego = s.ego;
  for (std::size_t i = 1; i < e.poses.size(); ++i) {
    const auto& p = e.poses[i];
    const msgs::Point2 ce = body_centre(p, ego);
    const bool hard_now = p.t <= p_.hard_horizon;
    const double front = ego.to_centre + ego.half_length;
    const double gap_need = p_.min_gap + p_.time_gap * p.v;
    for (std::size_t k = 0; k < s.obstacle_count; ++k) {
      const auto& o = s.obstacles[k];
      const msgs::Point2 co = o.centre[std::min(i, o.centre.size() - 1)];
      const double oh = o.heading[std::min(i, o.heading.size() - 1)];
      const double dx = co.x - ce.x, dy = co.y - ce.y;
      const double margin = p_.collision_margin + (o.vulnerable ? p_.vru_margin : 0);
      const double reach = margin + p_.soft_clearance;
      // The time gap to an object ahead along the reference, when the rollout is beside it
      // (within the overlap band) where it reaches the object: a plan that steers round a
      // standing car owes it no gap, one that stays in the lane does.
      if (i < o.s.size() && o.s[i] > e.frenet[i].s) {
        const double o_long = o.along[i], o_lat = o.across[i];
        const double reach_s = o.s[i] - o_long - front;
        const auto it = std::partition_point(e.frenet.begin() + static_cast<std::ptrdiff_t>(i), e.frenet.end() - 1,
                                             [reach_s](const Frenet& f) { return f.s < reach_s; });
        const std::size_t j = static_cast<std::size_t>(it - e.frenet.begin());
        if (std::abs(e.frenet[j].d - o.d[i]) < ego.half_width + o_lat + p_.lateral_overlap) {
          const double gap = o.s[i] - o_long - (e.frenet[i].s + front);
          // Linear and quadratic: the first metre into the gap already outweighs progress.
          const double short_m = gap_need - gap;
          if (short_m > 0) c.soft += p_.gap_factor * o.probability * (short_m + short_m * short_m) * e.dt;
        }
      }
      const double centre = std::hypot(dx, dy);
      if (centre > ego.radius + o.radius + reach) continue;
      const double d = box_distance(ce, p.heading, ego.half_length, ego.half_width, co, oh, o.half_length, o.half_width);
      if (d < reach) c.soft += o.probability * (reach - d) * (reach - d) * e.dt;
      if (d < margin && hard_now) c.hard += (margin - d) * e.dt;
    }
  }
  return c;
}

Cost CostmapTerm::evaluate(const Evaluated& e, const Scene& s) const {
  Cost c;
  if (!s.costmap) return c;
  const auto& g = *s.costmap;
  const EgoShape& ego = s.ego;
  const double reach = std::max(0.0, ego.half_length - ego.half_width);
  const int n = std::max(1, static_cast<int>(std::ceil(2 * reach / std::max(0.1, ego.half_width)))) + 1;
  for (std::size_t i = 1; i < e.poses.size(); ++i) {
    const auto& p = e.poses[i];
    const double ch = p.ch, sh = p.sh;
    for (int j = 0; j < n; ++j) {
      const double off = ego.to_centre - reach + (n > 1 ? 2 * reach * j / (n - 1) : 0.0);
      const std::uint8_t* cell = g.cell_at(p.x + off * ch, p.y + off * sh);
      if (!cell) continue;
      if (*cell == msgs::OccupancyGrid::kUnknown) c.soft += unknown_ * e.dt;
      else if (*cell >= msgs::OccupancyGrid::kInscribed) {
        c.soft += e.dt;
        if (p.s > grace_) c.hard += e.dt;
      } else c.soft += (*cell / 253.0) * e.dt;
    }
  }
  return c;
}

double area_violation(const PoseSample& p, const Frenet& f, const Scene& s) {
  const auto& st = s.reference.stations()[f.station];
  const double nx = st.nx, ny = st.ny, ch = p.ch, sh = p.sh;
  const EgoShape& e = s.ego;
  double worst = -1e9;
  for (double lx : {e.to_centre + e.half_length, e.to_centre - e.half_length})
    for (double ly : {e.half_width, -e.half_width}) {
      const double cx = lx * ch - ly * sh, cy = lx * sh + ly * ch;
      const double d = f.d + cx * nx + cy * ny;
      worst = std::max({worst, d - st.left, -d - st.right});
    }
  return worst;
}

Cost AreaTerm::evaluate(const Evaluated& e, const Scene& s) const {
  Cost c;
  for (std::size_t i = 1; i < e.poses.size(); ++i) {
    const double v = area_violation(e.poses[i], e.frenet[i], s);
    if (v > -margin_) c.soft += (v + margin_) * (v + margin_) * e.dt;
    if (v > std::max(0.0, s.start_area_violation) + 0.05) c.hard += v * e.dt;
  }
  return c;
}

Cost ConsistencyTerm::evaluate(const Evaluated& e, const Scene& s) const {
  double c = 0;
  const std::size_t n = std::min(s.previous_count, e.poses.size());
  for (std::size_t i = 1; i < n; ++i) {
    const double dx = e.poses[i].x - s.previous[i].x, dy = e.poses[i].y - s.previous[i].y;
    c += (dx * dx + dy * dy) * e.dt;
  }
  return {c, 0};
}

std::vector<std::unique_ptr<CostTerm>> standard_terms(const TermWeights& w, double max_decel, double costmap_grace) {
  std::vector<std::unique_ptr<CostTerm>> t;
  t.push_back(std::make_unique<ProgressTerm>(w.progress));
  t.push_back(std::make_unique<LaneOffsetTerm>(w.lane));
  t.push_back(std::make_unique<ComfortTerm>(w.comfort, w.comfort_accel, w.comfort_jerk, w.comfort_lateral, w.lateral_bound));
  t.push_back(std::make_unique<SpeedTerm>(w.speed, w.under_factor, w.overspeed_factor));
  t.push_back(std::make_unique<StopTerm>(w.stop, max_decel));
  t.push_back(std::make_unique<ClearanceTerm>(w.clearance, w.clearance_params));
  t.push_back(std::make_unique<CostmapTerm>(w.costmap, w.unknown_cost, costmap_grace));
  t.push_back(std::make_unique<AreaTerm>(w.area, w.area_margin));
  t.push_back(std::make_unique<ConsistencyTerm>(w.consistency));
  return t;
}

}  // namespace onestack::pso
