#include "situation.hpp"

#include <algorithm>
#include <cmath>

namespace onestack::maneuver {
using msgs::Point2;

namespace {

double dist_to_line(const std::vector<Point2>& line, Point2 p) { return std::abs(map::project(line, p).d); }

}  // namespace

bool RouteModel::build(const map::RoutingGraph& g, const msgs::Route& route, const RouteModelOptions& o, std::string& error) {
  const auto& m = g.map();
  std::size_t missing = 0;
  const map::RoutePath path = map::route_path(g, route, &missing);
  samples_.clear(), line_.clear(), junctions_.clear(), crosswalks_.clear(), stop_lines_.clear();
  if (missing) {
    error = std::to_string(missing) + " route lanelets are not drivable here";
    return false;
  }
  if (path.steps.empty()) return true;
  base_ = map::driving_area(g, path, {.widen_to_neighbours = o.widen_to_neighbours});
  const std::vector<Point2> centre = map::route_centerline(g, path);
  if (centre.size() < 2) return true;
  const std::vector<double> cs = map::arc_lengths(centre);
  // Per step: its vertex, bounds and where it starts along the centre line.
  struct StepInfo {
    std::size_t v = 0;
    map::Index lanelet = 0;
    double s0 = 0, s1 = 0;
    std::vector<Point2> centre, left, right;
    // The lanelet sharing each bound: its far bound, whether it is oncoming, and whether a
    // change onto it is permitted.
    std::vector<Point2> far_left, far_right;
    bool left_oncoming = false, right_oncoming = false, left_permitted = false, right_permitted = false;
  };
  std::vector<StepInfo> steps;
  for (const auto& st : path.steps) {
    StepInfo si;
    const auto& l = m.lanelets[st.vertex.lanelet];
    si.v = *g.vertex(l.id, st.vertex.inverted);
    si.lanelet = st.vertex.lanelet;
    si.centre = l.centerline;
    if (st.vertex.inverted) std::reverse(si.centre.begin(), si.centre.end());
    const map::LineRef lb = g.left_bound(si.v), rb = g.right_bound(si.v);
    si.left = m.polyline(lb), si.right = m.polyline(rb);
    si.s0 = map::project(centre, si.centre.front()).s;
    si.s1 = si.s0 + l.length;
    // Neighbours: same direction from the graph, else a lanelet on the other side of the bound.
    for (int side = 0; side < 2; ++side) {
      const map::LineRef bound = side == 0 ? lb : rb;
      auto nb = side == 0 ? g.left(si.v) : g.right(si.v);
      const bool permitted = nb.has_value();
      if (!nb) nb = side == 0 ? g.adjacent_left(si.v) : g.adjacent_right(si.v);
      std::vector<Point2> far;
      bool oncoming = false;
      if (nb) {
        far = m.polyline(side == 0 ? g.left_bound(*nb) : g.right_bound(*nb));
      } else {
        for (std::size_t k = 0; k < m.lanelets.size() && far.empty(); ++k) {
          if (k == si.lanelet) continue;
          const auto& other = m.lanelets[k];
          if (other.subtype == "crosswalk" || other.subtype == "walkway") continue;
          if (other.left.index != bound.index && other.right.index != bound.index) continue;
          const map::LineRef other_far = other.left.index == bound.index ? other.right : other.left;
          far = m.polyline(other_far);
          oncoming = true;
        }
      }
      (side == 0 ? si.far_left : si.far_right) = std::move(far);
      (side == 0 ? si.left_oncoming : si.right_oncoming) = oncoming;
      (side == 0 ? si.left_permitted : si.right_permitted) = permitted;
    }
    steps.push_back(std::move(si));
  }
  // Samples every kStep along the centre line.
  const double total = cs.back();
  const std::size_t n = static_cast<std::size_t>(std::floor(total / kStep)) + 1;
  samples_.reserve(n), line_.reserve(n);
  std::size_t seg = 1;
  for (std::size_t i = 0; i < n; ++i) {
    const double si = static_cast<double>(i) * kStep;
    while (seg + 1 < centre.size() && cs[seg] < si) ++seg;
    const double len = std::max(1e-9, cs[seg] - cs[seg - 1]);
    const double t = std::clamp((si - cs[seg - 1]) / len, 0.0, 1.0);
    Sample smp;
    smp.p = {centre[seg - 1].x + t * (centre[seg].x - centre[seg - 1].x), centre[seg - 1].y + t * (centre[seg].y - centre[seg - 1].y)};
    smp.heading = std::atan2(centre[seg].y - centre[seg - 1].y, centre[seg].x - centre[seg - 1].x);
    // The step whose lanelet is nearest here (lane changes overlap two).
    const StepInfo* best = &steps.front();
    double best_d = INFINITY;
    for (const auto& st : steps) {
      if (si < st.s0 - 2 || si > st.s1 + 2) continue;
      const double d = dist_to_line(st.centre, smp.p);
      if (d < best_d) best_d = d, best = &st;
    }
    smp.left.edge = dist_to_line(best->left, smp.p);
    smp.right.edge = dist_to_line(best->right, smp.p);
    if (!best->far_left.empty()) smp.left.room = std::max(0.0, dist_to_line(best->far_left, smp.p) - smp.left.edge);
    if (!best->far_right.empty()) smp.right.room = std::max(0.0, dist_to_line(best->far_right, smp.p) - smp.right.edge);
    smp.left.oncoming = best->left_oncoming, smp.right.oncoming = best->right_oncoming;
    smp.left.permitted = best->left_permitted, smp.right.permitted = best->right_permitted;
    smp.left.area = base_.left.size() >= 2 ? dist_to_line(base_.left, smp.p) : smp.left.edge;
    smp.right.area = base_.right.size() >= 2 ? dist_to_line(base_.right, smp.p) : smp.right.edge;
    smp.limit = g.rules().speed_limit(m, m.lanelets[best->lanelet]);
    samples_.push_back(smp);
    line_.push_back(smp.p);
  }
  base_left_s_.clear(), base_right_s_.clear();
  for (const auto& p : base_.left) base_left_s_.push_back(project(p).s);
  for (const auto& p : base_.right) base_right_s_.push_back(project(p).s);
  stop_lines_ = map::route_stop_lines(m, path, line_);  // traffic lights
  // Junction lanelets without lights.
  for (std::size_t k = 1; k < steps.size(); ++k) {
    const auto& st = steps[k];
    const auto& conflicts = g.conflicting(st.v);
    if (conflicts.empty() || map::has_traffic_light(m, st.lanelet) || map::has_traffic_light(m, steps[k - 1].lanelet)) continue;
    JunctionEntry j;
    j.s = std::max(0.0, st.s0);
    j.at = at(j.s).p;
    j.our_role = map::approach_role(map::right_of_way_role(m, steps[k - 1].lanelet), map::right_of_way_role(m, st.lanelet));
    for (std::size_t c : conflicts) {
      const map::Index cl = g.at(c).lanelet;
      if (map::has_traffic_light(m, cl)) continue;
      JunctionEntry::Other other;
      const auto& l = m.lanelets[cl];
      other.polygon = m.polygon(g.left_bound(c), g.right_bound(c));
      std::vector<Point2> own = l.centerline;
      if (g.at(c).inverted) std::reverse(own.begin(), own.end());
      const auto& prev = g.previous(c);
      int before = 0;
      if (!prev.empty()) {
        const std::size_t pv = prev.front();
        const auto& pl = m.lanelets[g.at(pv).lanelet];
        other.approach = m.polygon(g.left_bound(pv), g.right_bound(pv));
        other.line = pl.centerline;
        if (g.at(pv).inverted) std::reverse(other.line.begin(), other.line.end());
        other.start = map::arc_lengths(other.line).back();
        before = map::right_of_way_role(m, g.at(pv).lanelet);
      }
      other.line.insert(other.line.end(), own.begin(), own.end());
      other.length = l.length;
      other.role = map::approach_role(before, map::right_of_way_role(m, cl));
      j.others.push_back(std::move(other));
    }
    if (!j.others.empty()) junctions_.push_back(std::move(j));
  }
  // Crosswalks the route crosses: the samples inside each crosswalk's polygon.
  for (const auto& l : m.lanelets) {
    if (l.subtype != "crosswalk") continue;
    Crosswalk cw;
    cw.polygon = m.polygon(l.left, l.right);
    if (cw.polygon.size() < 3) continue;
    double s0 = INFINITY, s1 = -INFINITY;
    for (std::size_t i = 0; i < samples_.size(); ++i)
      if (map::point_in_polygon(cw.polygon, samples_[i].p)) s0 = std::min(s0, i * kStep), s1 = std::max(s1, i * kStep);
    if (!std::isfinite(s0)) continue;
    cw.s0 = s0 - kStep / 2, cw.s1 = s1 + kStep / 2;
    crosswalks_.push_back(std::move(cw));
  }
  return true;
}

const Sample& RouteModel::at(double s) const {
  static const Sample kNone;
  if (samples_.empty()) return kNone;
  if (!std::isfinite(s)) s = 0;
  const double i = std::clamp(std::round(s / kStep), 0.0, static_cast<double>(samples_.size() - 1));
  return samples_[static_cast<std::size_t>(i)];
}

Point2 RouteModel::point(double s, double d) const {
  if (samples_.empty() || !std::isfinite(s)) return {NAN, NAN};
  const Sample& a = at(s);
  const double ds = s - std::clamp(std::round(s / kStep), 0.0, static_cast<double>(samples_.size() - 1)) * kStep;
  return {a.p.x + std::cos(a.heading) * ds - std::sin(a.heading) * d, a.p.y + std::sin(a.heading) * ds + std::cos(a.heading) * d};
}

void add_objects(Situation& sit, const msgs::ObjectList& objects, double behind, double standing_speed) {
  const RouteModel& r = *sit.route;
  for (const auto& o : objects.objects) {
    if (!std::isfinite(o.position.x) || !std::isfinite(o.position.y) || !std::isfinite(o.heading) || !std::isfinite(o.extent.x) ||
        !std::isfinite(o.extent.y) || o.extent.x > 100 || o.extent.y > 100)
      continue;  // not a usable box
    const auto c = r.project({o.position.x, o.position.y});
    if (c.s < sit.ego.s - behind || c.s > sit.ego.s + sit.lookahead || std::abs(c.d) > 15) continue;
    Obstacle ob;
    ob.s0 = ob.d_lo = INFINITY, ob.s1 = ob.d_hi = -INFINITY;
    const double ch = std::cos(o.heading), sh = std::sin(o.heading), hl = std::max(0.1, o.extent.x / 2), hw = std::max(0.1, o.extent.y / 2);
    // The box's corners in route coordinates, relative to its centre's projection (one
    // projection per object: the corners are near it).
    const double rh = c.heading, cr = std::cos(rh), sr = std::sin(rh);
    for (double a : {-1.0, 1.0})
      for (double b : {-1.0, 1.0}) {
        const double dx = a * hl * ch - b * hw * sh, dy = a * hl * sh + b * hw * ch;
        const double ds = dx * cr + dy * sr, dd = -dx * sr + dy * cr;
        ob.s0 = std::min(ob.s0, c.s + ds), ob.s1 = std::max(ob.s1, c.s + ds);
        ob.d_lo = std::min(ob.d_lo, c.d + dd), ob.d_hi = std::max(ob.d_hi, c.d + dd);
      }
    const double v = std::isfinite(o.velocity) ? o.velocity : 0.0;
    ob.speed = v * std::cos(o.heading - rh);
    ob.standing = std::abs(v) < standing_speed;
    ob.cls = o.classification;
    ob.id = o.id;
    sit.obstacles.push_back(ob);
  }
}

void add_costmap(Situation& sit, const msgs::OccupancyGrid& g, double behind, double inset) {
  if (!g.valid()) return;
  const RouteModel& r = *sit.route;
  const double step = std::max(0.25, g.resolution);
  // Band 0: our lane; 1: the road to the left; 2: to the right.
  struct Run {
    bool open = false;
    double s0 = 0, s1 = 0, lo = 0, hi = 0;
  } runs[3];
  const auto close = [&](Run& run) {
    if (!run.open) return;
    run.open = false;
    Obstacle ob;
    ob.s0 = run.s0 - g.resolution / 2, ob.s1 = run.s1 + g.resolution / 2;
    ob.d_lo = run.lo - g.resolution / 2, ob.d_hi = run.hi + g.resolution / 2;
    ob.standing = ob.from_costmap = true;
    sit.obstacles.push_back(ob);
  };
  const double s_from = std::max(0.0, sit.ego.s - behind), s_to = std::min(r.length(), sit.ego.s + sit.lookahead);
  for (double s = s_from; s <= s_to; s += step) {
    const Sample& smp = r.at(s);
    const Point2 on = r.point(s, 0);  // on the centre line; the lateral cells along the normal
    const double nx = -std::sin(smp.heading), ny = std::cos(smp.heading);
    const double band_lo[3] = {-smp.right.edge + inset, smp.left.edge, -smp.right.edge - smp.right.room + inset};
    const double band_hi[3] = {smp.left.edge - inset, smp.left.edge + smp.left.room - inset, -smp.right.edge};
    for (int b = 0; b < 3; ++b) {
      bool hit = false;
      double lo = 0, hi = 0;
      for (double d = band_lo[b]; d <= band_hi[b] + 1e-9; d += g.resolution) {
        const std::uint8_t* cell = g.cell_at(on.x + nx * d, on.y + ny * d);
        if (!cell || *cell != msgs::OccupancyGrid::kLethal) continue;
        if (!hit) lo = hi = d, hit = true;
        lo = std::min(lo, d), hi = std::max(hi, d);
      }
      Run& run = runs[b];
      if (hit && !run.open) run = {true, s, s, lo, hi};
      else if (hit) run.s1 = s, run.lo = std::min(run.lo, lo), run.hi = std::max(run.hi, hi);
      else close(run);
    }
  }
  for (auto& run : runs) close(run);
}

}  // namespace onestack::maneuver
