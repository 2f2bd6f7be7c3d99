#include "onestack/map/routing_graph.hpp"

#include "plane.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <unordered_map>

namespace onestack::map {

namespace {
constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();

std::uint64_t key(Index a, Index b) { return (static_cast<std::uint64_t>(a) << 32) | b; }
std::uint64_t key(const LineRef& r) { return (static_cast<std::uint64_t>(r.index) << 1) | (r.inverted ? 1u : 0u); }

struct Box {
  double x0, y0, x1, y1;
  bool overlaps(const Box& o) const { return x0 <= o.x1 && o.x0 <= x1 && y0 <= o.y1 && o.y0 <= y1; }
};

using plane::cross;
// Proper crossing only: touching or shared endpoints do not count.
bool crosses(const msgs::Point2& a, const msgs::Point2& b, const msgs::Point2& c, const msgs::Point2& d) {
  const double d1 = cross(c, d, a), d2 = cross(c, d, b), d3 = cross(a, b, c), d4 = cross(a, b, d);
  constexpr double eps = 1e-9;
  return ((d1 > eps && d2 < -eps) || (d1 < -eps && d2 > eps)) && ((d3 > eps && d4 < -eps) || (d3 < -eps && d4 > eps));
}
}  // namespace

std::size_t RoutePath::lane_changes() const {
  std::size_t n = 0;
  for (const auto& s : steps) n += s.change_to_next != LaneChange::kNone;
  return n;
}

LineRef RoutingGraph::left_bound(std::size_t v) const {
  const Lanelet& l = map_.lanelets[vertices_[v].lanelet];
  return vertices_[v].inverted ? l.right.invert() : l.left;
}

LineRef RoutingGraph::right_bound(std::size_t v) const {
  const Lanelet& l = map_.lanelets[vertices_[v].lanelet];
  return vertices_[v].inverted ? l.left.invert() : l.right;
}

RoutingGraph::RoutingGraph(const LaneletMap& map, const TrafficRules& rules, RoutingCost cost)
    : map_(map), rules_(rules), cost_(cost) {
  const std::size_t n = map.lanelets.size();
  forward_.assign(n, kNone);
  backward_.assign(n, kNone);
  for (Index i = 0; i < n; ++i)
    for (bool inv : {false, true})
      if (rules.can_pass(map, map.lanelets[i], inv)) {
        (inv ? backward_ : forward_)[i] = vertices_.size();
        vertices_.push_back({i, inv});
      }
  nodes_.resize(vertices_.size());
  std::unordered_map<std::uint64_t, std::vector<std::size_t>> by_start;
  std::unordered_map<std::uint64_t, std::size_t> by_left, by_right;
  by_start.reserve(vertices_.size());
  for (std::size_t v = 0; v < vertices_.size(); ++v) {
    const LineRef l = left_bound(v), r = right_bound(v);
    by_start[key(map.front(l), map.front(r))].push_back(v);
    by_left.emplace(key(l), v);
    by_right.emplace(key(r), v);
    const Lanelet& ll = map.lanelets[vertices_[v].lanelet];
    switch (cost_.kind) {
      case RoutingCost::Kind::kCenterline: nodes_[v].cost = ll.length; break;
      case RoutingCost::Kind::kDistance: nodes_[v].cost = approximated_length(map.polyline(l)); break;
      case RoutingCost::Kind::kTravelTime: {
        const double limit = rules.speed_limit(map, ll);
        nodes_[v].cost = limit > 0 ? approximated_length(map.polyline(l)) / limit : 0;
        break;
      }
    }
  }
  for (std::size_t v = 0; v < vertices_.size(); ++v) {
    const LineRef l = left_bound(v), r = right_bound(v);
    auto s = by_start.find(key(map.back(l), map.back(r)));
    if (s != by_start.end())
      for (std::size_t w : s->second)
        if (w != v && vertices_[w].lanelet != vertices_[v].lanelet) {
          nodes_[v].following.push_back(w);
          nodes_[w].previous.push_back(v);
        }
    // Right neighbour: its left bound is our right bound, same orientation.
    if (auto it = by_left.find(key(r)); it != by_left.end() && it->second != v) {
      const LaneChange c = rules.lane_change(map, r);
      (c == LaneChange::kToRight || c == LaneChange::kBoth ? nodes_[v].right : nodes_[v].adjacent_right) = it->second;
    }
    if (auto it = by_right.find(key(l)); it != by_right.end() && it->second != v) {
      const LaneChange c = rules.lane_change(map, l);
      (c == LaneChange::kToLeft || c == LaneChange::kBoth ? nodes_[v].left : nodes_[v].adjacent_left) = it->second;
    }
  }
  // Conflicts between lanelets (sweep over bounding boxes, then proper segment crossings).
  struct Item {
    Index lanelet;
    Box box;
    std::vector<msgs::Point2> ring;
  };
  std::vector<Item> items;
  for (Index i = 0; i < n; ++i) {
    if (forward_[i] == kNone && backward_[i] == kNone) continue;
    const Lanelet& ll = map.lanelets[i];
    Item it{i, {INFINITY, INFINITY, -INFINITY, -INFINITY}, map.polygon(ll.left, ll.right)};
    for (const auto& p : it.ring) {
      it.box.x0 = std::min(it.box.x0, p.x), it.box.y0 = std::min(it.box.y0, p.y);
      it.box.x1 = std::max(it.box.x1, p.x), it.box.y1 = std::max(it.box.y1, p.y);
    }
    items.push_back(std::move(it));
  }
  std::sort(items.begin(), items.end(), [](const Item& a, const Item& b) { return a.box.x0 < b.box.x0; });
  auto related = [&](std::size_t a, std::size_t b) {
    const auto& na = nodes_[a];
    auto in = [&](const std::vector<std::size_t>& xs) { return std::find(xs.begin(), xs.end(), b) != xs.end(); };
    return in(na.following) || in(na.previous) || na.left == b || na.right == b || na.adjacent_left == b ||
           na.adjacent_right == b;
  };
  auto add_conflict = [&](Index a, Index b) {
    for (std::size_t va : {forward_[a], backward_[a]})
      for (std::size_t vb : {forward_[b], backward_[b]})
        if (va != kNone && vb != kNone && !related(va, vb)) {
          nodes_[va].conflicting.push_back(vb);
          nodes_[vb].conflicting.push_back(va);
        }
  };
  for (std::size_t a = 0; a < items.size(); ++a)
    for (std::size_t b = a + 1; b < items.size() && items[b].box.x0 <= items[a].box.x1; ++b) {
      if (!items[a].box.overlaps(items[b].box)) continue;
      const auto& ra = items[a].ring;
      const auto& rb = items[b].ring;
      bool hit = false;
      for (std::size_t i = 0; i < ra.size() && !hit; ++i)
        for (std::size_t j = 0; j < rb.size() && !hit; ++j)
          hit = crosses(ra[i], ra[(i + 1) % ra.size()], rb[j], rb[(j + 1) % rb.size()]);
      if (hit) add_conflict(items[a].lanelet, items[b].lanelet);
    }
}

std::optional<std::size_t> RoutingGraph::vertex(Id lanelet, bool inverted) const {
  const Index i = map_.lanelet_index(lanelet);
  if (i == kNoIndex) return std::nullopt;
  const std::size_t v = (inverted ? backward_ : forward_)[i];
  if (v == kNone) return std::nullopt;
  return v;
}

std::vector<std::size_t> RoutingGraph::besides(std::size_t v) const {
  std::vector<std::size_t> lefts;
  for (auto l = left(v); l && std::find(lefts.begin(), lefts.end(), *l) == lefts.end() && *l != v; l = left(*l))
    lefts.push_back(*l);
  std::vector<std::size_t> out(lefts.rbegin(), lefts.rend());
  out.push_back(v);
  for (auto r = right(v); r && std::find(out.begin(), out.end(), *r) == out.end(); r = right(*r)) out.push_back(*r);
  return out;
}

std::optional<RoutePath> RoutingGraph::dijkstra(std::size_t from, std::size_t to, bool lane_changes) const {
  const std::size_t n = vertices_.size();
  std::vector<double> dist(n, INFINITY);
  std::vector<std::size_t> prev(n, kNone);
  std::vector<LaneChange> via(n, LaneChange::kNone);
  using QE = std::pair<double, std::size_t>;
  std::priority_queue<QE, std::vector<QE>, std::greater<>> q;
  dist[from] = 0;
  q.push({0, from});
  while (!q.empty()) {
    const double d = q.top().first;  // (no structured binding: lambdas below capture it)
    const std::size_t v = q.top().second;
    q.pop();
    if (d > dist[v]) continue;
    if (v == to) break;
    auto relax = [&](std::size_t w, double c, LaneChange how) {
      if (d + c < dist[w]) {
        dist[w] = d + c;
        prev[w] = v;
        via[w] = how;
        q.push({dist[w], w});
      }
    };
    for (std::size_t w : nodes_[v].following) relax(w, 0.5 * nodes_[v].cost + 0.5 * nodes_[w].cost, LaneChange::kNone);
    if (lane_changes) {
      if (nodes_[v].left) relax(*nodes_[v].left, cost_.lane_change_penalty, LaneChange::kToLeft);
      if (nodes_[v].right) relax(*nodes_[v].right, cost_.lane_change_penalty, LaneChange::kToRight);
    }
  }
  if (!std::isfinite(dist[to])) return std::nullopt;
  RoutePath p;
  p.cost = dist[to];
  for (std::size_t v = to; v != kNone; v = prev[v]) {
    p.steps.push_back({vertices_[v], LaneChange::kNone});
    if (v == from) break;
  }
  std::reverse(p.steps.begin(), p.steps.end());
  // via[] holds how each vertex was entered: move it onto the step before.
  std::size_t v = to;
  for (std::size_t k = p.steps.size(); k-- > 1;) {
    p.steps[k - 1].change_to_next = via[v];
    v = prev[v];
  }
  return p;
}

std::optional<RoutePath> RoutingGraph::shortest_path(std::size_t from, std::size_t to, const std::vector<std::size_t>& via,
                                                     bool allow_lane_changes) const {
  std::vector<std::size_t> stops{from};
  stops.insert(stops.end(), via.begin(), via.end());
  stops.push_back(to);
  RoutePath total;
  for (std::size_t k = 0; k + 1 < stops.size(); ++k) {
    auto part = dijkstra(stops[k], stops[k + 1], allow_lane_changes);
    if (!part) return std::nullopt;
    if (!total.steps.empty()) {
      total.steps.back().change_to_next = part->steps.front().change_to_next;
      part->steps.erase(part->steps.begin());
    }
    total.steps.insert(total.steps.end(), part->steps.begin(), part->steps.end());
    total.cost += part->cost;
  }
  for (const auto& s : total.steps) total.length += map_.lanelets[s.vertex.lanelet].length;
  return total;
}

std::vector<std::size_t> RoutingGraph::reachable(std::size_t from, double max_cost, bool allow_lane_changes) const {
  std::vector<double> dist(vertices_.size(), INFINITY);
  using QE = std::pair<double, std::size_t>;
  std::priority_queue<QE, std::vector<QE>, std::greater<>> q;
  dist[from] = 0;
  q.push({0, from});
  std::vector<std::size_t> out;
  while (!q.empty()) {
    const double d = q.top().first;  // (no structured binding: lambdas below capture it)
    const std::size_t v = q.top().second;
    q.pop();
    if (d > dist[v]) continue;
    out.push_back(v);
    auto relax = [&](std::size_t w, double c) {
      if (d + c <= max_cost && d + c < dist[w]) {
        dist[w] = d + c;
        q.push({dist[w], w});
      }
    };
    for (std::size_t w : nodes_[v].following) relax(w, 0.5 * nodes_[v].cost + 0.5 * nodes_[w].cost);
    if (allow_lane_changes) {
      if (nodes_[v].left) relax(*nodes_[v].left, cost_.lane_change_penalty);
      if (nodes_[v].right) relax(*nodes_[v].right, cost_.lane_change_penalty);
    }
  }
  return out;
}

}  // namespace onestack::map
