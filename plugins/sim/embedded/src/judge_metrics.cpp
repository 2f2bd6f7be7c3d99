// nuPlan's closed-loop metrics over a recorded run (docs/judge.md has the definitions and
// where this judge departs from the devkit).
#include "judge_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>
#include <iomanip>

#include "onestack/map/map_queries.hpp"
#include "savgol.hpp"
#include "sim_common.hpp"

namespace onestack::sim::judge {

namespace {

std::string fmt(double v, int prec) {
  std::ostringstream os;
  os << std::fixed << std::setprecision(prec) << v;
  return os.str();
}

bool segments_cross(Point2 a, Point2 b, Point2 c, Point2 d) {
  auto cr = [](Point2 o, Point2 p, Point2 q) { return (p.x - o.x) * (q.y - o.y) - (p.y - o.y) * (q.x - o.x); };
  const double d1 = cr(c, d, a), d2 = cr(c, d, b), d3 = cr(a, b, c), d4 = cr(a, b, d);
  return ((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0));
}

// Does segment a-b touch the convex box?
bool segment_meets_box(Point2 a, Point2 b, const Box& q) {
  if (map::point_in_polygon({q.begin(), q.end()}, a) || map::point_in_polygon({q.begin(), q.end()}, b)) return true;
  for (int i = 0; i < 4; ++i)
    if (segments_cross(a, b, q[i], q[(i + 1) % 4])) return true;
  return false;
}


// Projection onto a polyline restricted to arc lengths near `near_s` (a route can pass the
// same place twice; the ego's progress is continuous).
double project_near(const std::vector<Point2>& line, const std::vector<double>& cum, Point2 p, double near_s, double back,
                    double ahead) {
  double best = INFINITY, best_s = near_s;
  for (std::size_t i = 0; i + 1 < line.size(); ++i) {
    if (cum[i + 1] < near_s - back || cum[i] > near_s + ahead) continue;
    const double dx = line[i + 1].x - line[i].x, dy = line[i + 1].y - line[i].y, l2 = dx * dx + dy * dy;
    const double u = l2 > 0 ? std::clamp(((p.x - line[i].x) * dx + (p.y - line[i].y) * dy) / l2, 0.0, 1.0) : 0.0;
    const double d = std::hypot(line[i].x + u * dx - p.x, line[i].y + u * dy - p.y);
    if (d < best) best = d, best_s = cum[i] + u * (cum[i + 1] - cum[i]);
  }
  return best_s;
}

std::vector<double> cumulative(const std::vector<Point2>& line) { return map::arc_lengths(line); }

}  // namespace

Box box(double x, double y, double yaw, double l, double w) {
  const double c = std::cos(yaw), s = std::sin(yaw), hl = l / 2, hw = w / 2;
  auto at = [&](double a, double b) { return Point2{x + a * c - b * s, y + a * s + b * c}; };
  return {at(hl, hw), at(hl, -hw), at(-hl, -hw), at(-hl, hw)};
}

bool boxes_overlap(const Box& a, const Box& b) {
  for (const auto* poly : {&a, &b})
    for (int i = 0; i < 4; ++i) {
      const Point2 p = (*poly)[i], q = (*poly)[(i + 1) % 4];
      const double nx = q.y - p.y, ny = p.x - q.x;
      double amin = INFINITY, amax = -INFINITY, bmin = INFINITY, bmax = -INFINITY;
      for (const auto& v : a) amin = std::min(amin, nx * v.x + ny * v.y), amax = std::max(amax, nx * v.x + ny * v.y);
      for (const auto& v : b) bmin = std::min(bmin, nx * v.x + ny * v.y), bmax = std::max(bmax, nx * v.x + ny * v.y);
      if (amax < bmin || bmax < amin) return false;
    }
  return true;
}

JudgeMap::JudgeMap(const map::LaneletMap& m, const std::string& rules)
    : map_(m), graph_(m, map::TrafficRules(rules, map::Participant::kVehicle)) {
  polygons_.resize(graph_.size());
  baselines_.resize(graph_.size());
  for (std::size_t v = 0; v < graph_.size(); ++v) {
    const auto& l = m.lanelets[graph_.at(v).lanelet];
    polygons_[v] = m.polygon(l.left, l.right);
    polygons_[v].push_back(polygons_[v].front());
    baselines_[v] = l.centerline;
    if (graph_.at(v).inverted) std::reverse(baselines_[v].begin(), baselines_[v].end());
  }
  std::vector<bool> seen(m.lanelets.size(), false);
  for (std::size_t v = 0; v < graph_.size(); ++v)
    if (!seen[graph_.at(v).lanelet]) seen[graph_.at(v).lanelet] = true, drivable_.push_back(polygons_[v]);
  for (const auto& a : m.areas)
    if (a.subtype == "parking" && a.outer_polygon.size() >= 3) {
      drivable_.push_back(a.outer_polygon);
      drivable_.back().push_back(a.outer_polygon.front());
    }
  for (const auto& r : m.regulatory)
    if (r.kind == map::RegulatoryKind::kTrafficLight)
      if (auto sl = m.stop_line(r)) stop_lines_.push_back({r.id, sl->first, sl->second});
}

std::vector<std::size_t> JudgeMap::associate(Point2 p, double yaw, std::optional<std::size_t> prefer) const {
  // The previous frame's object first, then its successors (nuPlan's association order);
  // among equals, the object whose baseline runs closest to the heading (Lanelet2 maps let
  // junction lanelets overlap, where nuPlan's connectors would be tried in no order).
  auto rank = [&](std::size_t v) {
    if (!prefer) return 2;
    if (v == *prefer) return 0;
    const auto& f = graph_.following(*prefer);
    return std::find(f.begin(), f.end(), v) != f.end() ? 1 : 2;
  };
  struct Candidate {
    int rank;
    double heading_error;
    std::size_t vertex;
  };
  std::vector<Candidate> found;
  for (std::size_t v = 0; v < polygons_.size(); ++v)
    if (map::point_in_polygon(polygons_[v], p))
      found.push_back({rank(v), std::abs(wrap_angle(yaw - map::project(baselines_[v], p).heading)), v});
  // A two-way lanelet has a vertex per direction (both hold p): keep the one the participant drives.
  auto twin_closer = [&](const Candidate& c) {
    for (const auto& o : found)
      if (o.vertex != c.vertex && graph_.at(o.vertex).lanelet == graph_.at(c.vertex).lanelet && o.heading_error < c.heading_error)
        return true;
    return false;
  };
  std::vector<Candidate> kept;
  for (const auto& c : found)
    if (!twin_closer(c)) kept.push_back(c);
  std::stable_sort(kept.begin(), kept.end(),
                   [](const Candidate& a, const Candidate& b) { return std::pair(a.rank, a.heading_error) < std::pair(b.rank, b.heading_error); });
  std::vector<std::size_t> out;
  for (const auto& c : kept) out.push_back(c.vertex);
  return out;
}

double JudgeMap::distance_to_drivable(Point2 p) const {
  double d = INFINITY;
  for (const auto& poly : drivable_) {
    if (map::point_in_polygon(poly, p)) return 0;
    d = std::min(d, std::abs(map::project(poly, p).d));
  }
  return d;
}

double JudgeMap::speed_limit(std::size_t v) const {
  return graph_.rules().speed_limit(map_, map_.lanelets[graph_.at(v).lanelet]);
}

bool JudgeMap::successor_or_same(std::size_t a, std::size_t b) const {
  if (a == b) return true;
  const auto& fa = graph_.following(a);
  const auto& fb = graph_.following(b);
  return std::find(fa.begin(), fa.end(), b) != fa.end() || std::find(fb.begin(), fb.end(), a) != fb.end();
}

namespace {

struct Ctx {
  const std::vector<Frame>& f;
  const JudgeMap& jm;
  const scenario::Scenario& sc;
  const vehicles::VehicleDescription& veh;
  Result& r;
  double dt = 0.1;
  std::vector<Box> ego_boxes;
  std::vector<bool> in_lane;  // nuPlan's IC(t): the corners lie in one lane or consecutive ones
  std::vector<Point2> centres;
};

// IC(t): every corner in a route object, and the corners in the same or consecutive ones.
bool corners_consistent(const Ctx& c, const Box& b, double yaw) {
  std::array<std::vector<std::size_t>, 4> sets;  // FL, FR, RR, RL
  for (int i = 0; i < 4; ++i) {
    sets[i] = c.jm.associate(b[i], yaw);
    if (sets[i].empty()) return false;
  }
  auto compatible = [&](int i, int j) {
    for (auto a : sets[i])
      for (auto bb : sets[j])
        if (c.jm.successor_or_same(a, bb)) return true;
    return false;
  };
  for (auto a : sets[0])  // one object holds all four
    if (std::all_of(sets.begin() + 1, sets.end(), [&](const auto& s) { return std::find(s.begin(), s.end(), a) != s.end(); }))
      return true;
  return compatible(3, 2) && compatible(0, 2) && compatible(1, 3);
}

// Angle between the ego heading and the vector from the reference point to the track.
double bearing(const Frame& e, const Track& t) { return std::abs(wrap_angle(std::atan2(t.y - e.y, t.x - e.x) - e.yaw)); }

bool track_stopped(const Track& t) { return !t.agent || std::abs(t.v) <= 0.05; }

void collisions(Ctx& c, std::vector<double>& at_fault_time) {
  std::map<std::uint64_t, std::size_t> first_hit;
  int n_vehicle = 0, n_vru = 0, n_object = 0;
  for (std::size_t i = 0; i < c.f.size(); ++i) {
    const Frame& e = c.f[i];
    for (const auto& t : e.tracks) {
      if (first_hit.count(t.id)) continue;
      const Box tb = box(t.x, t.y, t.yaw, t.length, t.width);
      if (!boxes_overlap(c.ego_boxes[i], tb)) continue;
      first_hit[t.id] = i;
      ++c.r.collisions;
      std::string type;
      bool fault = false;
      if (e.v <= 0.05) type = "stopped ego";
      else if (track_stopped(t)) type = "stopped track", fault = true;
      else if (bearing(e, t) > 150 * M_PI / 180) type = "rear";
      else if (segment_meets_box(c.ego_boxes[i][0], c.ego_boxes[i][1], tb)) type = "front", fault = true;
      else type = "lateral", fault = !c.in_lane[i];
      const char* cls = t.cls == TrackClass::kVru ? "VRU" : t.cls == TrackClass::kObject ? "object" : "vehicle";
      if (fault) {
        ++c.r.at_fault_collisions;
        (t.cls == TrackClass::kVru ? n_vru : t.cls == TrackClass::kObject ? n_object : n_vehicle) += 1;
        at_fault_time.push_back(e.t);
      }
      c.r.infractions.push_back({e.t, e.x, e.y, fault ? "at_fault_collision" : "collision",
                                 std::string(type) + " collision with " + cls + " " + std::to_string(t.id) + " at " + fmt(e.v, 2) +
                                     " m/s"});
    }
  }
  // nuPlan: prod over classes of max(0, 1 - n / (allowance + 1)); objects allow one.
  c.r.no_at_fault_collisions = std::max(0.0, 1.0 - n_vehicle) * std::max(0.0, 1.0 - n_vru) * std::max(0.0, 1.0 - n_object / 2.0);
  // Tracks hit at or before each frame (TTC ignores them).
  c.r.min_ttc_s = INFINITY;
  for (std::size_t i = 0; i < c.f.size(); ++i) {
    const Frame& e = c.f[i];
    double ttc = INFINITY;
    if (std::find(at_fault_time.begin(), at_fault_time.end(), e.t) != at_fault_time.end()) ttc = 0;
    else if (e.v > 0.005) {
      const double off = c.veh.reference_to_center();
      const double cx = e.x + off * std::cos(e.yaw), cy = e.y + off * std::sin(e.yaw);
      const bool junction = [&] {
        for (auto v : c.jm.associate({e.x, e.y}, e.yaw))
          if (c.jm.in_intersection(v)) return true;
        return false;
      }();
      std::vector<const Track*> cand;
      for (const auto& t : e.tracks) {
        if (auto h = first_hit.find(t.id); h != first_hit.end() && h->second <= i) continue;
        const double th = bearing(e, t);
        const bool ahead = th < 30 * M_PI / 180, behind = th > 150 * M_PI / 180;
        if (ahead || (!behind && (!c.in_lane[i] || junction))) cand.push_back(&t);
      }
      for (int k = 1; k <= 29 && !std::isfinite(ttc); ++k) {
        const double s = 0.1 * k;
        const Box eb = box(cx + e.v * s * std::cos(e.yaw), cy + e.v * s * std::sin(e.yaw), e.yaw, c.veh.length, c.veh.width);
        for (const Track* t : cand) {
          const double tv = t->agent ? std::abs(t->v) : 0.0;
          if (boxes_overlap(eb, box(t->x + tv * s * std::cos(t->yaw), t->y + tv * s * std::sin(t->yaw), t->yaw, t->length, t->width))) {
            ttc = s;
            break;
          }
        }
      }
    }
    if (ttc < c.r.min_ttc_s) {
      if (ttc <= 0.95 && c.r.min_ttc_s > 0.95) c.r.infractions.push_back({e.t, e.x, e.y, "ttc", "time to collision " + fmt(ttc, 1) + " s"});
      c.r.min_ttc_s = ttc;
    }
  }
  c.r.ttc = c.r.min_ttc_s > 0.95 ? 1 : 0;
}

void drivable(Ctx& c) {
  bool reported = false;
  for (std::size_t i = 0; i < c.f.size(); ++i)
    for (const auto& p : c.ego_boxes[i]) {
      const double d = c.jm.distance_to_drivable(p);
      c.r.max_outside_m = std::max(c.r.max_outside_m, d);
      if (d >= 0.3 && !reported) {
        reported = true;
        c.r.infractions.push_back({c.f[i].t, p.x, p.y, "drivable_area", "corner " + fmt(d, 2) + " m outside the drivable area"});
      }
    }
  c.r.drivable_area_compliance = c.r.max_outside_m >= 0.3 ? 0 : 1;
}

void direction(Ctx& c) {
  std::optional<std::size_t> obj;
  double stored = 0;
  std::vector<double> delta(c.f.size(), 0.0);
  for (std::size_t i = 0; i < c.f.size(); ++i) {
    const auto objs = c.jm.associate(c.centres[i], c.f[i].yaw, obj);
    if (objs.empty()) continue;  // off-lane: 0, the stored projection stays
    const double s = map::project(c.jm.baseline(objs.front()), c.centres[i]).s;
    if (obj && *obj == objs.front()) delta[i] = s - stored;
    obj = objs.front();
    stored = s;
  }
  const std::size_t n = static_cast<std::size_t>(std::lround(1.0 / c.dt));
  double worst = 0, window = 0;
  for (std::size_t i = 0; i < delta.size(); ++i) {
    window += delta[i];
    if (i > n) window -= delta[i - n - 1];
    if (window < worst) {
      if (worst > -2 && window <= -2)
        c.r.infractions.push_back({c.f[i].t, c.f[i].x, c.f[i].y, "wrong_way", fmt(-window, 1) + " m against the lane within 1 s"});
      worst = window;
    }
  }
  c.r.max_wrong_way_m = -worst;
  c.r.driving_direction_compliance = c.r.max_wrong_way_m < 2 ? 1 : c.r.max_wrong_way_m < 6 ? 0.5 : 0;
}

void progress(Ctx& c) {
  const auto& g = c.jm.graph();
  auto start = map::nearest_lanelets(g, {c.sc.ego_start.x, c.sc.ego_start.y}, c.sc.ego_start.yaw,
                                     {.max_distance = 5, .heading_weight = 2, .max_results = 1});
  // The judged route: ego.goals, then the goals of each append the scenario expects the stack
  // to accept (a new mission or a cancel in ego.missions does not move it).
  std::vector<msgs::Point2> goals = c.sc.goals;
  for (const auto& e : c.sc.missions)
    if (e.kind == "append" && e.expect == "accepted") goals.insert(goals.end(), e.goals.begin(), e.goals.end());
  std::vector<std::size_t> stops;
  for (const auto& goal : goals) {
    auto m = map::nearest_lanelets(g, goal, 0, {.max_distance = 5, .heading_weight = 0, .max_results = 1});
    if (m.empty()) break;
    stops.push_back(m.front().vertex);
  }
  std::optional<map::RoutePath> path;
  if (!start.empty() && !stops.empty() && stops.size() == goals.size())
    path = g.shortest_path(start.front().vertex, stops.back(), std::vector<std::size_t>(stops.begin(), stops.end() - 1));
  if (!path) {
    c.r.infractions.push_back({c.f.front().t, c.sc.ego_start.x, c.sc.ego_start.y, "no_route", "no route from the ego's start to its goals"});
    c.r.progress = 0;
    c.r.making_progress = 0;
    return;
  }
  c.r.route_found = true;
  c.r.route_line = map::route_centerline(g, *path);
  const auto cum = cumulative(c.r.route_line);
  const double s_goal = map::project(c.r.route_line, goals.back()).s;
  // Ego progress: arc length along the route from where the ego started.
  double s = project_near(c.r.route_line, cum, {c.f.front().x, c.f.front().y}, 0, 0, 1e9);
  const double s0 = s;
  for (const auto& e : c.f) s = project_near(c.r.route_line, cum, {e.x, e.y}, s, 20, 50);
  c.r.ego_progress_m = s - s0;
  c.r.route_length_m = std::max(0.0, s_goal - s0);
  c.r.route_completion = c.r.route_length_m > 0 ? std::clamp(c.r.ego_progress_m / c.r.route_length_m, 0.0, 1.0) : 1.0;
  // Reference: the scenario's value, else the route length reachable at the speed limits
  // within the run's duration, up to the goal.
  if (c.sc.reference_progress_m > 0) {
    c.r.reference_progress_m = c.sc.reference_progress_m;
  } else {
    double t = 0, ref = 0;
    const double T = c.r.duration_s;
    std::optional<std::size_t> prev;
    for (double u = s0; u < s_goal && t < T; u += 1.0) {
      // Point at arc length u on the route, and the limit of the route lanelet there.
      const auto it = std::upper_bound(cum.begin(), cum.end(), u);
      const std::size_t k = std::min<std::size_t>(std::max<std::ptrdiff_t>(1, it - cum.begin()), cum.size() - 1);
      const double seg = cum[k] - cum[k - 1], w = seg > 0 ? (u - cum[k - 1]) / seg : 0;
      const Point2 p{c.r.route_line[k - 1].x + w * (c.r.route_line[k].x - c.r.route_line[k - 1].x),
                     c.r.route_line[k - 1].y + w * (c.r.route_line[k].y - c.r.route_line[k - 1].y)};
      double limit = 0;
      for (auto v : c.jm.associate(p, std::atan2(c.r.route_line[k].y - c.r.route_line[k - 1].y, c.r.route_line[k].x - c.r.route_line[k - 1].x), prev))
        limit = std::max(limit, c.jm.speed_limit(v));
      if (limit <= 0) limit = 1;  // outside every lanelet (a lane change's crossing): never reached
      const double step = std::min(1.0, s_goal - u);
      const double dt = step / limit;
      if (t + dt > T) {
        ref += (T - t) * limit;
        break;
      }
      t += dt;
      ref += step;
    }
    c.r.reference_progress_m = ref;
  }
  const double pe = c.r.ego_progress_m, px = c.r.reference_progress_m;
  c.r.progress = pe < -2 ? 0 : std::min(1.0, std::max(pe, 2.0) / std::max(px, 2.0));
  c.r.making_progress = c.r.progress >= 0.2 ? 1 : 0;
  if (!c.r.making_progress)
    c.r.infractions.push_back({c.f.back().t, c.f.back().x, c.f.back().y, "no_progress",
                               fmt(pe, 1) + " m of " + fmt(px, 1) + " m reference progress"});
}

void speed_limit(Ctx& c) {
  double integral = 0;
  bool reported = false;
  std::optional<std::size_t> prev;
  for (std::size_t i = 0; i < c.f.size(); ++i) {
    const auto objs = c.jm.associate(c.centres[i], c.f[i].yaw, prev);
    if (objs.empty()) continue;
    prev = objs.front();
    double limit = 0;
    for (auto v : objs) limit = std::max(limit, c.jm.speed_limit(v));
    if (limit <= 0) continue;
    const double over = std::max(0.0, c.f[i].v - limit);
    if (over > 0 && !reported) {
      reported = true;
      c.r.infractions.push_back({c.f[i].t, c.f[i].x, c.f[i].y, "speed_limit", fmt(c.f[i].v * 3.6, 1) + " km/h in " + fmt(limit * 3.6, 0)});
    }
    integral += over * c.dt;
  }
  c.r.overspeed_integral = integral;
  c.r.speed_limit_compliance = integral > 0 && c.r.duration_s > 0 ? std::max(0.0, 1 - integral / (2.23 * c.r.duration_s)) : 1;
}

void comfort(Ctx& c) {
  const std::size_t n = c.f.size();
  c.r.lon_accel.assign(n, 0);
  c.r.lon_jerk.assign(n, 0);
  if (n < 4) return;  // too short to differentiate (the yaw filters need 4 samples)
  const double d = c.veh.reference_to_center();
  std::vector<double> ax(n), ay(n), norm(n), yaw(n), alpha(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t a = i ? i - 1 : 0, b = std::min(n - 1, i + 1);
    alpha[i] = b > a ? (c.f[b].yaw_rate - c.f[a].yaw_rate) / (c.f[b].t - c.f[a].t) : 0;
  }
  double unwrap = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Frame& e = c.f[i];
    const double ary = e.v * e.yaw_rate;  // the reference point slips not: a_y = v * yaw rate
    ax[i] = e.a + d * (e.yaw_rate * e.yaw_rate + alpha[i]);  // the devkit's centre acceleration, reproduced
    ay[i] = ary;
    norm[i] = std::hypot(e.a, ary);
    if (i) unwrap -= 2 * M_PI * std::round((e.yaw - c.f[i - 1].yaw) / (2 * M_PI));
    yaw[i] = e.yaw + unwrap;
  }
  const auto lon = savgol(ax, 8, 2);
  const auto lat = savgol(ay, 8, 2);
  const auto lon_jerk = savgol(lon, 15, 2, 1, c.dt);
  const auto jerk = savgol(savgol(norm, 8, 2), 15, 2, 1, c.dt);
  const auto yr = savgol(yaw, 5, 2, 1, c.dt);
  const auto ya = savgol(yaw, 5, 3, 2, c.dt);
  auto absmax = [](const std::vector<double>& v) {
    double m = 0;
    for (double x : v) m = std::max(m, std::abs(x));
    return m;
  };
  c.r.lon_accel_min = *std::min_element(lon.begin(), lon.end());
  c.r.lon_accel_max = *std::max_element(lon.begin(), lon.end());
  c.r.lat_accel_max = absmax(lat);
  c.r.lon_jerk_max = absmax(lon_jerk);
  c.r.jerk_max = absmax(jerk);
  c.r.yaw_rate_max = absmax(yr);
  c.r.yaw_accel_max = absmax(ya);
  c.r.lon_accel = lon;
  c.r.lon_jerk = lon_jerk;
  // Strict bounds, as nuPlan's within_bound_metric_base: lo < x < hi at every sample.
  struct B {
    const char* name;
    double lo_value, hi_value, lo, hi;
  };
  const B bounds[] = {{"longitudinal acceleration", c.r.lon_accel_min, c.r.lon_accel_max, -4.05, 2.40},
                      {"lateral acceleration", -c.r.lat_accel_max, c.r.lat_accel_max, -4.89, 4.89},
                      {"longitudinal jerk", -c.r.lon_jerk_max, c.r.lon_jerk_max, -4.13, 4.13},
                      {"jerk", -c.r.jerk_max, c.r.jerk_max, -8.37, 8.37},
                      {"yaw rate", -c.r.yaw_rate_max, c.r.yaw_rate_max, -0.95, 0.95},
                      {"yaw acceleration", -c.r.yaw_accel_max, c.r.yaw_accel_max, -1.93, 1.93}};
  c.r.comfort = 1;
  const std::vector<double>* signals[] = {&lon, &lat, &lon_jerk, &jerk, &yr, &ya};
  for (std::size_t k = 0; k < std::size(bounds); ++k) {
    const auto& b = bounds[k];
    if (b.lo_value > b.lo && b.hi_value < b.hi) continue;
    c.r.comfort = 0;
    std::size_t at = 0;  // the first sample outside the bound
    while (at + 1 < n && (*signals[k])[at] > b.lo && (*signals[k])[at] < b.hi) ++at;
    c.r.infractions.push_back({c.f[at].t, c.f[at].x, c.f[at].y, "comfort",
                               std::string(b.name) + " " + fmt(b.lo_value, 2) + " .. " + fmt(b.hi_value, 2) + " outside (" +
                                   fmt(b.lo, 2) + ", " + fmt(b.hi, 2) + ")"});
  }
}

void red_lights(Ctx& c) {
  for (std::size_t i = 1; i < c.f.size(); ++i) {
    const Box& a = c.ego_boxes[i - 1];
    const Box& b = c.ego_boxes[i];
    const Point2 p{(a[0].x + a[1].x) / 2, (a[0].y + a[1].y) / 2}, q{(b[0].x + b[1].x) / 2, (b[0].y + b[1].y) / 2};
    for (const auto& sl : c.jm.stop_lines())
      if (segments_cross(p, q, sl.a, sl.b) && c.sc.light_state(sl.light_id, c.f[i].t) == "red") {
        ++c.r.red_light_violations;
        c.r.infractions.push_back({c.f[i].t, q.x, q.y, "red_light", "crossed the stop line of light " + std::to_string(sl.light_id) + " on red"});
      }
  }
  c.r.no_red_light_violation = c.r.red_light_violations ? 0 : 1;
}

// CommonRoad's goal test at one sample (planning/goal.py): every attribute the goal gives
// holds; the body centre inside or on a polygon; the heading compared modulo 2 pi.
bool goal_test(const scenario::GoalRegion& g, double t, Point2 centre, double v, double yaw) {
  if (g.has_time && (t < g.time_lo - 1e-9 || t > g.time_hi + 1e-9)) return false;
  if (g.has_velocity && (v < g.velocity_lo - 1e-9 || v > g.velocity_hi + 1e-9)) return false;
  if (g.has_orientation) {
    const double width = g.orientation_hi - g.orientation_lo;
    double d = std::fmod(yaw - g.orientation_lo, 2 * M_PI);
    if (d < 0) d += 2 * M_PI;
    if (width < 2 * M_PI && d > width + 1e-9) return false;
  }
  if (g.polygons.empty()) return true;
  for (const auto& poly : g.polygons) {
    std::vector<Point2> ring = poly;
    ring.push_back(poly.front());
    if (map::point_in_polygon(ring, centre) || std::abs(map::project(ring, centre).d) < 1e-6) return true;
  }
  return false;
}

void goal_regions(Ctx& c, const GoalCheck& online) {
  if (c.sc.goal_regions.empty()) return;
  c.r.goal_region_given = true;
  if (online.checked) {
    c.r.goal_reached = std::isfinite(online.reached_at);
    c.r.goal_reached_t = online.reached_at;
  }
  for (std::size_t i = 0; i < c.f.size() && !c.r.goal_reached && !online.checked; ++i)
    for (const auto& g : c.sc.goal_regions)
      if (goal_test(g, c.f[i].t, c.centres[i], c.f[i].v, c.f[i].yaw)) {
        c.r.goal_reached = true;
        c.r.goal_reached_t = c.f[i].t;
        break;
      }
  if (!c.r.goal_reached)
    c.r.infractions.push_back({c.f.back().t, c.f.back().x, c.f.back().y, "goal_not_reached",
                               "the goal region was not reached inside its time, speed and heading intervals"});
}

}  // namespace

bool in_goal(const scenario::GoalRegion& g, double t, Point2 centre, double v, double yaw) {
  return goal_test(g, t, centre, v, yaw);
}

Result evaluate(const std::vector<Frame>& frames, const JudgeMap& jm, const scenario::Scenario& sc,
                const vehicles::VehicleDescription& veh, const PassBounds& bounds, const GoalCheck& goal) {
  Result r;
  if (frames.size() < 2) {
    r.failed.push_back("the run recorded fewer than two samples");
    return r;
  }
  Ctx c{frames, jm, sc, veh, r, 0.1, {}, {}, {}};
  r.duration_s = frames.back().t - frames.front().t;
  c.dt = r.duration_s / static_cast<double>(frames.size() - 1);
  const double off = veh.reference_to_center();
  for (const auto& e : frames) {
    c.ego_boxes.push_back(veh.footprint(e.x, e.y, e.yaw));
    c.centres.push_back({e.x + off * std::cos(e.yaw), e.y + off * std::sin(e.yaw)});
    c.in_lane.push_back(corners_consistent(c, c.ego_boxes.back(), e.yaw));
  }
  std::vector<double> at_fault_time;
  collisions(c, at_fault_time);
  drivable(c);
  direction(c);
  progress(c);
  speed_limit(c);
  comfort(c);
  red_lights(c);
  goal_regions(c, goal);
  std::stable_sort(r.infractions.begin(), r.infractions.end(), [](const auto& a, const auto& b) { return a.t < b.t; });
  const double weighted = (5 * r.progress + 5 * r.ttc + 4 * r.speed_limit_compliance + 2 * r.comfort) / 16;
  r.score = r.no_at_fault_collisions * r.drivable_area_compliance * r.driving_direction_compliance * r.making_progress *
            r.no_red_light_violation * weighted;
  // Pass rule: every multiplier 1, every weighted metric at its bound (one may be waived by
  // the scenario with a reason), the scenario's minimum score and route completion.
  r.waived = sc.waive_metric;
  r.waive_reason = sc.waive_reason;
  auto need = [&](const std::string& name, double value, double bound) {
    if (value >= bound || name == sc.waive_metric) return;
    r.failed.push_back(name + " " + fmt(value, 3) + " < " + fmt(bound, 3));
  };
  need("no_ego_at_fault_collisions", r.no_at_fault_collisions, 1);
  need("drivable_area_compliance", r.drivable_area_compliance, 1);
  need("driving_direction_compliance", r.driving_direction_compliance, 1);
  need("ego_is_making_progress", r.making_progress, 1);
  need("no_red_light_violation", r.no_red_light_violation, 1);
  need("ego_progress", r.progress, bounds.min_progress);
  need("time_to_collision_within_bound", r.ttc, 1);
  need("speed_limit_compliance", r.speed_limit_compliance, bounds.min_speed_compliance);
  need("ego_is_comfortable", r.comfort, 1);
  if (r.score < sc.min_score) r.failed.push_back("score " + fmt(r.score, 3) + " < " + fmt(sc.min_score, 3));
  if (r.goal_region_given && !r.goal_reached) r.failed.push_back("commonroad goal region not reached");
  if (sc.must_complete && r.route_completion < 0.95) r.failed.push_back("route completion " + fmt(r.route_completion, 3) + " < 0.950");
  r.passed = r.failed.empty();
  return r;
}


TrackingStats tracking_stats(const std::vector<double>& error, const std::vector<double>& speed, double speed_cap) {
  TrackingStats t;
  double sum = 0, sq = 0, capped_sq = 0;
  for (std::size_t i = 0; i < error.size(); ++i) {
    const double e = std::abs(error[i]);
    if (!std::isfinite(e)) continue;
    ++t.frames, sum += e, sq += e * e, t.max = std::max(t.max, e);
    if (i < speed.size() && speed[i] <= speed_cap) ++t.capped_frames, capped_sq += e * e, t.capped_max = std::max(t.capped_max, e);
  }
  if (t.frames) t.mean = sum / static_cast<double>(t.frames), t.rms = std::sqrt(sq / static_cast<double>(t.frames));
  if (t.capped_frames) t.capped_rms = std::sqrt(capped_sq / static_cast<double>(t.capped_frames));
  return t;
}

}  // namespace onestack::sim::judge
