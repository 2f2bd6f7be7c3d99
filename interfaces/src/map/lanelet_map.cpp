#include "onestack/map/lanelet_map.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <optional>

namespace onestack::map {

std::optional<bool> Attributes::get_bool(std::string_view key) const {
  auto v = get(key);
  if (!v) return std::nullopt;
  if (*v == "yes" || *v == "true" || *v == "1") return true;
  if (*v == "no" || *v == "false" || *v == "0") return false;
  return std::nullopt;
}

std::optional<double> Attributes::get_double(std::string_view key) const {
  auto v = get(key);
  if (!v) return std::nullopt;
  double out = 0;
  auto [ptr, ec] = std::from_chars(v->data(), v->data() + v->size(), out);
  if (ec != std::errc() || ptr == v->data()) return std::nullopt;
  return out;
}

std::string MapIssue::str(const std::string& file) const {
  std::string s = file;
  if (line) s += ":" + std::to_string(line);
  s += severity == Severity::kError ? ": error: " : ": warning: ";
  if (!element.empty()) s += element + ": ";
  return s + message;
}

std::vector<msgs::Point2> LaneletMap::polyline(const LineRef& r) const {
  const auto& ls = linestrings[r.index].points;
  std::vector<msgs::Point2> out;
  out.reserve(ls.size());
  if (!r.inverted)
    for (Index p : ls) out.push_back({points[p].x, points[p].y});
  else
    for (auto it = ls.rbegin(); it != ls.rend(); ++it) out.push_back({points[*it].x, points[*it].y});
  return out;
}

std::vector<msgs::Point2> LaneletMap::polygon(const LineRef& left, const LineRef& right) const {
  std::vector<msgs::Point2> ring = polyline(left);
  const auto r = polyline(right);
  ring.insert(ring.end(), r.rbegin(), r.rend());
  return ring;
}

std::optional<std::pair<msgs::Point2, msgs::Point2>> LaneletMap::stop_line(const RegulatoryElement& e) const {
  if (e.kind != RegulatoryKind::kTrafficLight || e.ref_lines.empty()) return std::nullopt;
  const auto& ls = linestrings[e.ref_lines.front()];
  const auto& a = points[ls.points.front()];
  const auto& b = points[ls.points.back()];
  return std::pair{msgs::Point2{a.x, a.y}, msgs::Point2{b.x, b.y}};
}

Index LaneletMap::front(const LineRef& r) const {
  const auto& ls = linestrings[r.index].points;
  return r.inverted ? ls.back() : ls.front();
}

Index LaneletMap::back(const LineRef& r) const {
  const auto& ls = linestrings[r.index].points;
  return r.inverted ? ls.front() : ls.back();
}

std::size_t LaneletMap::warnings() const {
  std::size_t n = 0;
  for (const auto& i : issues) n += i.severity == MapIssue::Severity::kWarning;
  return n;
}

std::size_t LaneletMap::errors() const { return issues.size() - warnings(); }

void LaneletMap::rebuild_indexes() {
  auto build = [](auto& m, const auto& v) {
    m.clear();
    m.reserve(v.size());
    for (Index i = 0; i < v.size(); ++i) m.emplace(v[i].id, i);
  };
  build(point_ids_, points);
  build(linestring_ids_, linestrings);
  build(lanelet_ids_, lanelets);
  build(area_ids_, areas);
  build(regulatory_ids_, regulatory);
}

namespace {
double dist(const msgs::Point2& a, const msgs::Point2& b) { return std::hypot(a.x - b.x, a.y - b.y); }
msgs::Point2 mid(const msgs::Point2& a, const msgs::Point2& b) { return {(a.x + b.x) / 2, (a.y + b.y) / 2}; }

using P = msgs::Point2;
struct Seg {
  P a, b;
};
double cross(const P& o, const P& a, const P& b) { return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x); }
bool same(const P& a, const P& b) { return a.x == b.x && a.y == b.y; }
// r on the segment p-q, given that it is collinear with it
bool within(const P& p, const P& q, const P& r) {
  return std::min(p.x, q.x) <= r.x && r.x <= std::max(p.x, q.x) && std::min(p.y, q.y) <= r.y && r.y <= std::max(p.y, q.y);
}
// Closed segments share a point (touching ends and collinear overlaps count).
bool intersects(const Seg& s, const Seg& t) {
  if (std::max(s.a.x, s.b.x) < std::min(t.a.x, t.b.x) || std::max(t.a.x, t.b.x) < std::min(s.a.x, s.b.x) ||
      std::max(s.a.y, s.b.y) < std::min(t.a.y, t.b.y) || std::max(t.a.y, t.b.y) < std::min(s.a.y, s.b.y))
    return false;  // boxes apart
  const double d1 = cross(t.a, t.b, s.a), d2 = cross(t.a, t.b, s.b), d3 = cross(s.a, s.b, t.a), d4 = cross(s.a, s.b, t.b);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) return true;
  return (d1 == 0 && within(t.a, t.b, s.a)) || (d2 == 0 && within(t.a, t.b, s.b)) || (d3 == 0 && within(s.a, s.b, t.a)) ||
         (d4 == 0 && within(s.a, s.b, t.b));
}
bool left_of(const P& a, const P& b, const P& p) { return cross(a, b, p) > 0; }

// The geometric tests of Lanelet2's centerline construction (its BoundChecker), on the
// bounds' own points; the segments in boxes of kChunk, so a test skips far parts of a
// bound at once (a map load builds hundreds of these: the boxes live in scratch buffers).
class Bounds {
 public:
  static constexpr std::size_t kChunk = 8;
  struct Box {
    double x0, y0, x1, y1;
  };
  Bounds(const std::vector<P>& left, const std::vector<P>& right, std::vector<Box>& left_boxes, std::vector<Box>& right_boxes)
      : left_{left, left_boxes}, right_{right, right_boxes}, entry_{right.front(), left.front()}, exit_{left.back(), right.back()} {
    boxes(left, left_boxes), boxes(right, right_boxes);
  }
  // A centerline segment may not meet a bound (except one starting where it starts), nor
  // leave through the entry or the exit line.
  bool blocks(const Seg& c) const {
    const auto start_elsewhere = [&](const P& a, const P&) { return !same(a, c.a); };
    return any(left_, c, start_elsewhere) || any(right_, c, start_elsewhere) || crosses(entry_, c) || crosses(exit_, c);
  }
  // A connection between the bounds ending at `c.b` may not cross that side's bound elsewhere.
  bool crossed(const Seg& c, bool left) const {
    return any(left ? left_ : right_, c, [&](const P& a, const P& b) { return !same(a, c.b) && !same(b, c.b); });
  }
  struct Line {
    const std::vector<P>& pts;
    const std::vector<Box>& boxes;
  };
  const Line& line(bool left) const { return left ? left_ : right_; }

 private:
  static void boxes(const std::vector<P>& pts, std::vector<Box>& out) {
    out.clear();
    for (std::size_t first = 0; first + 1 < pts.size(); first += kChunk) {
      Box b{pts[first].x, pts[first].y, pts[first].x, pts[first].y};
      for (std::size_t k = first + 1; k <= std::min(first + kChunk, pts.size() - 1); ++k)
        b = {std::min(b.x0, pts[k].x), std::min(b.y0, pts[k].y), std::max(b.x1, pts[k].x), std::max(b.y1, pts[k].y)};
      out.push_back(b);
    }
  }
  // Some segment of the line meets c and passes `counts`.
  template <typename F>
  static bool any(const Line& line, const Seg& c, F&& counts) {
    const double x0 = std::min(c.a.x, c.b.x), x1 = std::max(c.a.x, c.b.x), y0 = std::min(c.a.y, c.b.y), y1 = std::max(c.a.y, c.b.y);
    for (std::size_t q = 0; q < line.boxes.size(); ++q) {
      const Box& b = line.boxes[q];
      if (b.x1 < x0 || x1 < b.x0 || b.y1 < y0 || y1 < b.y0) continue;
      const std::size_t first = q * kChunk, last = std::min(first + kChunk, line.pts.size() - 1);
      for (std::size_t k = first + 1; k <= last; ++k)
        if (intersects({line.pts[k - 1], line.pts[k]}, c) && counts(line.pts[k - 1], line.pts[k])) return true;
    }
    return false;
  }
  static bool crosses(const Seg& line, const Seg& c) { return intersects(c, line) && left_of(line.a, line.b, c.b); }
  Line left_, right_;
  Seg entry_, exit_;
};

// The nearest point of `side` at index `from` or later to `other` (half the distance
// between them) whose connection to `other` is a valid next centerline step from `last`.
std::optional<std::pair<std::size_t, double>> next_point(const std::vector<P>& side, std::size_t from, const P& other,
                                                         const Bounds& bounds, const P& last, bool is_left,
                                                         std::vector<std::pair<double, std::size_t>>& order) {
  const auto usable = [&](std::size_t k) {
    const P& c = side[k];
    return !bounds.blocks({last, mid(other, c)}) && !bounds.crossed({other, c}, is_left) && !bounds.crossed({c, other}, !is_left);
  };
  if (from >= side.size()) return std::nullopt;
  // Distances as boost.geometry takes them (the root of the squared sum), ordered by their
  // squares. Mostly the nearest point is usable: find it in one pass, sort only if not.
  const auto sq = [&](std::size_t k) {
    const double dx = side[k].x - other.x, dy = side[k].y - other.y;
    return dx * dx + dy * dy;
  };
  // chunks whose box is no nearer than the best so far hold no better point (ties go to
  // the lower index, and chunks come in index order)
  std::pair<double, std::size_t> best{INFINITY, side.size()};
  const auto& boxes = bounds.line(is_left).boxes;
  // chunk q holds points q * kChunk .. (q + 1) * kChunk: the first holding `from` may be
  // the one it ends (a bound's last point starts no chunk)
  for (std::size_t q = from == 0 ? 0 : (from - 1) / Bounds::kChunk; q < boxes.size(); ++q) {
    const auto& b = boxes[q];
    const double dx = std::max({b.x0 - other.x, 0.0, other.x - b.x1}), dy = std::max({b.y0 - other.y, 0.0, other.y - b.y1});
    if (dx * dx + dy * dy >= best.first) continue;
    const std::size_t end = std::min((q + 1) * Bounds::kChunk, side.size() - 1);
    for (std::size_t k = std::max(from, q * Bounds::kChunk); k <= end; ++k) best = std::min(best, std::pair{sq(k), k});
  }
  if (best.second >= side.size()) return std::nullopt;
  if (usable(best.second)) return std::pair{best.second, std::sqrt(best.first) / 2};
  order.clear();
  for (std::size_t k = from; k < side.size(); ++k) order.push_back({sq(k), k});
  std::sort(order.begin(), order.end());
  for (const auto& [d2, k] : order)
    if (k != best.second && usable(k)) return std::pair{k, std::sqrt(d2) / 2};
  return std::nullopt;
}
}  // namespace

std::vector<msgs::Point2> compute_centerline(const std::vector<msgs::Point2>& left,
                                             const std::vector<msgs::Point2>& right) {
  std::vector<msgs::Point2> c;
  if (left.empty() || right.empty()) return c;
  c.reserve(left.size() + right.size());
  thread_local std::vector<Bounds::Box> left_boxes, right_boxes;  // scratch, kept between calls
  const Bounds bounds(left, right, left_boxes, right_boxes);
  c.push_back(mid(left[0], right[0]));
  std::size_t i = 0, j = 0;
  if (same(left[0], right[0])) {  // closed at the start
    if (left.size() < 2) return c;
    i = 1;
  }
  thread_local std::vector<std::pair<double, std::size_t>> order;  // scratch for the rare sorted search
  // Each step moves on the side whose next usable point is nearer the other side's current
  // point (left on a tie); every step advances, so this ends.
  while (true) {
    const auto l = next_point(left, i + 1, right[j], bounds, c.back(), true, order);
    const auto r = next_point(right, j + 1, left[i], bounds, c.back(), false, order);
    if (l && (!r || l->second <= r->second)) {
      i = l->first;
    } else if (r) {
      j = r->first;
    } else {
      break;
    }
    c.push_back(mid(left[i], right[j]));
  }
  // the centre of the two end points closes it in any case
  if (!(i + 1 == left.size() && j + 1 == right.size())) c.push_back(mid(left.back(), right.back()));
  return c;
}

double approximated_length(const std::vector<msgs::Point2>& line) {
  const std::size_t n = line.size(), step = std::max<std::size_t>(1, n / 10);
  // distances as boost.geometry takes them (the root of the squared sum, not hypot)
  const auto d = [&](std::size_t a, std::size_t b) {
    const double dx = line[a].x - line[b].x, dy = line[a].y - line[b].y;
    return std::sqrt(dx * dx + dy * dy);
  };
  double len = 0;
  for (std::size_t a = 0, b = step; b < n; a += step, b += step) {
    len += d(a, b);
    if (b + step >= n) len += d(b, n - 1);
  }
  return len;
}

double polyline_length(const std::vector<msgs::Point2>& line) {
  double len = 0;
  for (std::size_t k = 1; k < line.size(); ++k) len += dist(line[k - 1], line[k]);
  return len;
}

}  // namespace onestack::map
