#include "onestack/map/map_queries.hpp"

#include <algorithm>
#include <cmath>

namespace onestack::map {

namespace {
double wrap(double a) {
  while (a > M_PI) a -= 2 * M_PI;
  while (a < -M_PI) a += 2 * M_PI;
  return a;
}
}  // namespace

ArcCoordinates project(const std::vector<msgs::Point2>& line, msgs::Point2 p) {
  ArcCoordinates best;
  if (line.empty()) return best;
  if (line.size() == 1) {
    best.d = std::hypot(p.x - line[0].x, p.y - line[0].y);
    return best;
  }
  double best_dist = INFINITY, s0 = 0;
  for (std::size_t i = 0; i + 1 < line.size(); ++i) {
    const auto& a = line[i];
    const auto& b = line[i + 1];
    const double dx = b.x - a.x, dy = b.y - a.y, len = std::hypot(dx, dy);
    if (len < 1e-12) continue;
    double t = ((p.x - a.x) * dx + (p.y - a.y) * dy) / (len * len);
    t = std::clamp(t, 0.0, 1.0);
    const double qx = a.x + t * dx, qy = a.y + t * dy;
    const double dist = std::hypot(p.x - qx, p.y - qy);
    if (dist < best_dist) {
      best_dist = dist;
      const double side = dx * (p.y - a.y) - dy * (p.x - a.x);
      best.s = s0 + t * len;
      best.d = side >= 0 ? dist : -dist;
      best.heading = std::atan2(dy, dx);
      best.segment = i;
    }
    s0 += len;
  }
  return best;
}

bool point_in_polygon(const std::vector<msgs::Point2>& ring, msgs::Point2 p) {
  bool inside = false;
  for (std::size_t i = 0, j = ring.size() - 1; i < ring.size(); j = i++) {
    const auto& a = ring[i];
    const auto& b = ring[j];
    if ((a.y > p.y) != (b.y > p.y) && p.x < (b.x - a.x) * (p.y - a.y) / (b.y - a.y) + a.x) inside = !inside;
  }
  return inside;
}

std::vector<LaneletMatch> nearest_lanelets(const RoutingGraph& g, msgs::Point2 p, double yaw, const MatchOptions& o) {
  std::vector<LaneletMatch> out;
  const auto& map = g.map();
  for (std::size_t v = 0; v < g.size(); ++v) {
    const Vertex& vx = g.at(v);
    const Lanelet& l = map.lanelets[vx.lanelet];
    std::vector<msgs::Point2> center = l.centerline;
    if (vx.inverted) std::reverse(center.begin(), center.end());
    ArcCoordinates arc = project(center, p);
    const double dist = std::abs(arc.d);
    if (dist > o.max_distance) continue;
    LaneletMatch m;
    m.vertex = v;
    m.lanelet = l.id;
    m.inverted = vx.inverted;
    m.arc = arc;
    m.distance = dist;
    m.heading_error = std::abs(wrap(yaw - arc.heading));
    m.inside = point_in_polygon(map.polygon(g.left_bound(v), g.right_bound(v)), p);
    // Inside a lanelet, the lateral distance matters less than outside it.
    m.score = (m.inside ? 0.5 : 1.0) * dist + o.heading_weight * m.heading_error;
    out.push_back(m);
  }
  std::sort(out.begin(), out.end(), [](const LaneletMatch& a, const LaneletMatch& b) { return a.score < b.score; });
  if (out.size() > o.max_results) out.resize(o.max_results);
  return out;
}

RoutePath route_path(const RoutingGraph& g, const msgs::Route& route, std::size_t* missing) {
  RoutePath path;
  std::size_t lost = 0;
  for (const auto& seg : route.segments) {
    const auto v = g.vertex(seg.lanelet_id);
    if (!v) {
      ++lost;
      continue;
    }
    const LaneChange change = seg.change_after == msgs::RouteSegment::Change::kLeft    ? LaneChange::kToLeft
                              : seg.change_after == msgs::RouteSegment::Change::kRight ? LaneChange::kToRight
                                                                                       : LaneChange::kNone;
    path.steps.push_back({g.at(*v), change});
    path.length += g.map().lanelets[g.at(*v).lanelet].length;
  }
  if (missing) *missing = lost;
  return path;
}

std::vector<msgs::Point2> route_centerline(const RoutingGraph& g, const RoutePath& route) {
  // A lane change moves across between 40 % of the lanelet it leaves and 60 % of the one it
  // enters, so the line keeps going forward instead of jumping back to a lanelet's start.
  std::vector<msgs::Point2> out;
  for (std::size_t k = 0; k < route.steps.size(); ++k) {
    const auto& st = route.steps[k];
    std::vector<msgs::Point2> c = g.map().lanelets[st.vertex.lanelet].centerline;
    if (st.vertex.inverted) std::reverse(c.begin(), c.end());
    const bool entered = k > 0 && route.steps[k - 1].change_to_next != LaneChange::kNone;
    const bool leaves = st.change_to_next != LaneChange::kNone;
    double b = entered ? 0.6 : 0.0, e = leaves ? 0.4 : 1.0;
    if (b > e) b = e = 0.5;
    const double len = polyline_length(c);
    double acc = 0;
    for (std::size_t i = 0; i < c.size(); ++i) {
      if (i > 0) acc += std::hypot(c[i].x - c[i - 1].x, c[i].y - c[i - 1].y);
      const double f = len > 0 ? acc / len : 0;
      if (f + 1e-9 < b || f - 1e-9 > e) continue;
      if (out.empty() || std::hypot(out.back().x - c[i].x, out.back().y - c[i].y) > 1e-6) out.push_back(c[i]);
    }
  }
  return out;
}

std::vector<double> arc_lengths(const std::vector<msgs::Point2>& line) {
  std::vector<double> s(line.size(), 0.0);
  for (std::size_t i = 1; i < line.size(); ++i) s[i] = s[i - 1] + std::hypot(line[i].x - line[i - 1].x, line[i].y - line[i - 1].y);
  return s;
}

RouteLine route_line(const RoutingGraph& graph, const msgs::Route& route) {
  RouteLine r;
  const RoutePath path = route_path(graph, route);
  r.line = route_centerline(graph, path);
  r.s = arc_lengths(r.line);
  r.goal_s = r.line.empty() ? 0 : r.s.back();
  if (route.has_goal && !r.line.empty()) r.goal_s = std::min(r.goal_s, project(r.line, route.goal).s);
  r.limit.assign(r.line.size(), 0.0);
  for (std::size_t i = 0; i < r.line.size(); ++i) {
    double best = INFINITY;
    for (const auto& st : path.steps) {
      const auto& l = graph.map().lanelets[st.vertex.lanelet];
      const double d = std::abs(project(l.centerline, r.line[i]).d);
      if (d < best) best = d, r.limit[i] = graph.rules().speed_limit(graph.map(), l);
    }
  }
  return r;
}

std::vector<RouteStopLine> route_stop_lines(const LaneletMap& map, const RoutePath& route, const std::vector<msgs::Point2>& line) {
  std::vector<RouteStopLine> out;
  for (const auto& st : route.steps)
    for (Index r : map.lanelets[st.vertex.lanelet].regulatory) {
      const auto& e = map.regulatory[r];
      const auto sl = map.stop_line(e);
      if (!sl) continue;
      const msgs::Point2 mid{(sl->first.x + sl->second.x) / 2, (sl->first.y + sl->second.y) / 2};
      out.push_back({project(line, mid).s, e.id});
    }
  return out;
}

}  // namespace onestack::map
