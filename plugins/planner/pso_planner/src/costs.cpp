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
  const double overshoot = std::max(0.0, e.frenet.back().s - s.stop_s);
  if (overshoot <= 0) return {};
  return s.can_stop ? Cost{overshoot, overshoot} : Cost{overshoot, 0};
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
      if (i < o.along.size() && o.s[i] > e.frenet[i].s) {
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
      // Hard unless the object is behind the body (closing from behind: braking would not help).
      const bool behind = dx * p.ch + dy * p.sh < -ego.half_length;
      if (d < margin && hard_now && !behind) c.hard += (margin - d) * e.dt;
    }
  }
  return c;
}

Cost CostmapTerm::evaluate(const Evaluated& e, const Scene& s) const {
  Cost c;
  if (!s.costmap || s.lethal_begin.empty()) return c;
  const auto& st = s.reference.stations();
  const EgoShape& ego = s.ego;
  const double ds = s.reference.ds();
  for (std::size_t i = 1; i < e.poses.size(); ++i) {
    const auto& p = e.poses[i];
    const Frenet& f = e.frenet[i];
    const auto& ref = st[f.station];
    // The footprint in the reference frame: its extent along and across at this heading.
    const double rel_c = std::abs(p.ch * std::cos(ref.heading) + p.sh * std::sin(ref.heading));
    const double rel_s = std::abs(p.sh * std::cos(ref.heading) - p.ch * std::sin(ref.heading));
    const double along = ego.half_length * rel_c + ego.half_width * rel_s;
    const double across = ego.half_length * rel_s + ego.half_width * rel_c;
    const double centre_s = f.s + ego.to_centre * rel_c;
    const auto k0 = static_cast<std::ptrdiff_t>(std::floor((centre_s - along - margin_ - st.front().s) / ds));
    const auto k1 = static_cast<std::ptrdiff_t>(std::ceil((centre_s + along + margin_ - st.front().s) / ds));
    double worst = 0;  // deepest reach into margin + soft
    for (std::ptrdiff_t k = std::max<std::ptrdiff_t>(0, k0); k <= std::min<std::ptrdiff_t>(static_cast<std::ptrdiff_t>(st.size()) - 1, k1); ++k)
      for (std::uint32_t q = s.lethal_begin[static_cast<std::size_t>(k)]; q < s.lethal_begin[static_cast<std::size_t>(k) + 1]; ++q)
        worst = std::max(worst, across + margin_ + soft_ - std::abs(static_cast<double>(s.lethal_d[q]) - f.d));
    if (worst > soft_ && p.s > grace_) c.hard += (worst - soft_) * e.dt;
    c.soft += worst * e.dt;
    // The gap to cells ahead in the lane the footprint covers.
    const double need = gap_.min_gap + gap_.time_gap * p.v, front = centre_s + along;
    const auto g1 = std::min<std::ptrdiff_t>(static_cast<std::ptrdiff_t>(st.size()) - 1,
                                             static_cast<std::ptrdiff_t>(std::ceil((front + need - st.front().s) / ds)));
    for (std::ptrdiff_t k = std::max<std::ptrdiff_t>(0, k1 + 1); k <= g1; ++k) {
      bool hit = false;
      for (std::uint32_t q = s.lethal_begin[static_cast<std::size_t>(k)]; q < s.lethal_begin[static_cast<std::size_t>(k) + 1] && !hit; ++q)
        hit = std::abs(static_cast<double>(s.lethal_d[q]) - f.d) < across + gap_.lateral_overlap;
      if (!hit) continue;
      const double short_m = need - (st[static_cast<std::size_t>(k)].s - front);
      if (short_m > 0) c.soft += gap_.gap_factor * (short_m + short_m * short_m) * e.dt;
      break;
    }
    const std::uint8_t* cell = s.costmap->cell_at(p.x + ego.to_centre * p.ch, p.y + ego.to_centre * p.sh);
    if (cell && *cell == msgs::OccupancyGrid::kUnknown) c.soft += unknown_ * e.dt;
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
    const double dd = e.frenet[i].d - s.previous[i];
    c += dd * dd * e.dt;
  }
  return {c, 0};
}

std::vector<std::unique_ptr<CostTerm>> standard_terms(const TermWeights& w, double costmap_grace) {
  std::vector<std::unique_ptr<CostTerm>> t;
  t.push_back(std::make_unique<ProgressTerm>(w.progress));
  t.push_back(std::make_unique<LaneOffsetTerm>(w.lane));
  t.push_back(std::make_unique<ComfortTerm>(w.comfort, w.comfort_accel, w.comfort_jerk, w.comfort_lateral, w.lateral_bound));
  t.push_back(std::make_unique<SpeedTerm>(w.speed, w.under_factor, w.overspeed_factor));
  t.push_back(std::make_unique<StopTerm>(w.stop));
  t.push_back(std::make_unique<ClearanceTerm>(w.clearance, w.clearance_params));
  // The costmap's gap costs what an object's gap costs: its factor rescaled to this weight.
  ClearanceParams gap = w.clearance_params;
  gap.gap_factor = w.costmap > 0 ? gap.gap_factor * w.clearance / w.costmap : 0.0;
  t.push_back(std::make_unique<CostmapTerm>(w.costmap, w.costmap_margin, w.costmap_soft, w.unknown_cost, costmap_grace, gap));
  t.push_back(std::make_unique<AreaTerm>(w.area, w.area_margin));
  t.push_back(std::make_unique<ConsistencyTerm>(w.consistency));
  return t;
}

}  // namespace onestack::pso
