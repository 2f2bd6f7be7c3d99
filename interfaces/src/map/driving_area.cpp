#include "onestack/map/driving_area.hpp"

#include <algorithm>
#include <cmath>

namespace onestack::map {

namespace {
void append(std::vector<msgs::Point2>& out, const std::vector<msgs::Point2>& pts) {
  for (const auto& p : pts) {
    if (!out.empty() && std::hypot(out.back().x - p.x, out.back().y - p.y) < 1e-6) continue;
    out.push_back(p);
  }
}
}  // namespace

DrivingAreaBounds driving_area(const RoutingGraph& g, const RoutePath& route, const DrivingAreaOptions& options) {
  DrivingAreaBounds out;
  const auto& map = g.map();
  std::size_t k = 0;
  while (k < route.steps.size()) {
    // A section: route lanes joined by lane changes (driven side by side).
    std::vector<std::size_t> section{*g.vertex(map.lanelets[route.steps[k].vertex.lanelet].id, route.steps[k].vertex.inverted)};
    while (k + 1 < route.steps.size() && route.steps[k].change_to_next != LaneChange::kNone) {
      ++k;
      section.push_back(*g.vertex(map.lanelets[route.steps[k].vertex.lanelet].id, route.steps[k].vertex.inverted));
    }
    const std::size_t lane = section.back();  // the lane the route continues from
    auto in_section = [&](std::size_t v) { return std::find(section.begin(), section.end(), v) != section.end(); };
    // The outermost route lanes, found by walking the neighbour relation.
    std::size_t leftmost = section.front();
    while (auto l = g.left(leftmost)) {
      if (!in_section(*l)) break;
      leftmost = *l;
    }
    std::size_t rightmost = leftmost;
    while (auto r = g.right(rightmost)) {
      if (!in_section(*r)) break;
      rightmost = *r;
    }
    if (options.widen_to_neighbours) {
      if (auto l = g.left(leftmost)) leftmost = *l;
      if (auto r = g.right(rightmost)) rightmost = *r;
    }
    for (std::size_t v = leftmost;; v = *g.right(v)) {
      out.lanelets.push_back(g.id(v));
      if (v == rightmost || !g.right(v)) break;
    }
    const auto left = map.polyline(g.left_bound(leftmost));
    const auto right = map.polyline(g.right_bound(rightmost));
    append(out.left, left);
    append(out.right, right);
    const double limit = g.rules().speed_limit(map, map.lanelets[g.at(lane).lanelet]);
    out.speed_limit.resize(out.left.size(), limit);
    ++k;
  }
  out.polygon = out.left;
  out.polygon.insert(out.polygon.end(), out.right.rbegin(), out.right.rend());
  return out;
}

msgs::DrivingArea to_message(const DrivingAreaBounds& a) {
  msgs::DrivingArea m;
  m.left = a.left;
  m.right = a.right;
  m.speed_limit = a.speed_limit;
  return m;
}

}  // namespace onestack::map
