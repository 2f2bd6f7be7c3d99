#include "onestack/map/lanelet_map.hpp"

#include "plane.hpp"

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

void LaneletMap::rebuild_indexes() { adopt_indexes({}, {}, {}, {}); }  // none given: each built from its vector

void LaneletMap::adopt_indexes(IdMap pts, IdMap lss, IdMap lls, IdMap regs) {
  auto take = [](IdMap& own, IdMap& given, const auto& v) {
    if (given.size() == v.size()) {
      own = std::move(given);
      return;
    }
    own.clear();
    own.reserve(v.size());
    for (Index i = 0; i < v.size(); ++i) own.emplace(v[i].id, i);
  };
  take(point_ids_, pts, points);
  take(linestring_ids_, lss, linestrings);
  take(lanelet_ids_, lls, lanelets);
  take(regulatory_ids_, regs, regulatory);
  IdMap none;
  take(area_ids_, none, areas);
}

namespace {
double dist(const msgs::Point2& a, const msgs::Point2& b) { return std::hypot(a.x - b.x, a.y - b.y); }
msgs::Point2 mid(const msgs::Point2& a, const msgs::Point2& b) { return {(a.x + b.x) / 2, (a.y + b.y) / 2}; }

using P = msgs::Point2;
struct Seg {
  P a, b;
};
using plane::cross;
using plane::left_of;
bool same(const P& a, const P& b) { return a.x == b.x && a.y == b.y; }
// r on the segment p-q, given that it is collinear with it
bool within(const P& p, const P& q, const P& r) {
  return std::min(p.x, q.x) <= r.x && r.x <= std::max(p.x, q.x) && std::min(p.y, q.y) <= r.y && r.y <= std::max(p.y, q.y);
}
struct Box {
  double x0, y0, x1, y1;
  bool apart(const Box& o) const { return x1 < o.x0 || o.x1 < x0 || y1 < o.y0 || o.y1 < y0; }
};
Box box_of(const Seg& s) {
  return {std::min(s.a.x, s.b.x), std::min(s.a.y, s.b.y), std::max(s.a.x, s.b.x), std::max(s.a.y, s.b.y)};
}
// Closed segments whose boxes overlap share a point (touching ends and collinear overlaps count).
bool meet(const Seg& s, const Seg& t) {
  const double d1 = cross(t.a, t.b, s.a), d2 = cross(t.a, t.b, s.b), d3 = cross(s.a, s.b, t.a), d4 = cross(s.a, s.b, t.b);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) return true;
  return (d1 == 0 && within(t.a, t.b, s.a)) || (d2 == 0 && within(t.a, t.b, s.b)) || (d3 == 0 && within(s.a, s.b, t.a)) ||
         (d4 == 0 && within(s.a, s.b, t.b));
}
bool intersects(const Seg& s, const Seg& t) { return !box_of(s).apart(box_of(t)) && meet(s, t); }

// The geometric tests of Lanelet2's centerline construction (its BoundChecker), on the
// bounds' own points; the segments in boxes of kChunk, so a test skips far parts of a
// bound at once (a map load builds hundreds of these: the boxes live in scratch buffers).
class Bounds {
 public:
  static constexpr std::size_t kChunk = 4;
  Bounds(const std::vector<P>& left, const std::vector<P>& right, std::vector<Box>& left_boxes, std::vector<Box>& right_boxes)
      : left_{left, left_boxes}, right_{right, right_boxes}, entry_{right.front(), left.front()}, exit_{left.back(), right.back()} {
    boxes(left, left_boxes), boxes(right, right_boxes);
  }
  // A centerline segment may not meet a bound (except one starting where it starts), nor
  // leave through the entry or the exit line.
  bool blocks(const Seg& c) const {
    const auto start_elsewhere = [&](const P& a, const P&) { return !same(a, c.a); };
    return any(left_, c, start_elsewhere, kNone) || any(right_, c, start_elsewhere, kNone) || crosses(entry_, c) ||
           crosses(exit_, c);
  }
  // A connection between the bounds ending at `c.b`, point `at` of that side's bound, may not
  // cross that bound elsewhere (the two segments at `at` touch it by construction: skipped).
  bool crossed(const Seg& c, bool left, std::size_t at) const {
    return any(left ? left_ : right_, c, [&](const P& a, const P& b) { return !same(a, c.b) && !same(b, c.b); }, at);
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
  static constexpr std::size_t kNone = static_cast<std::size_t>(-2);
  // Some segment of the line, other than the two at point `skip`, meets c and passes `counts`.
  template <typename F>
  static bool any(const Line& line, const Seg& c, F&& counts, std::size_t skip) {
    const Box cb = box_of(c);
    for (std::size_t q = 0; q < line.boxes.size(); ++q) {
      if (line.boxes[q].apart(cb)) continue;
      const std::size_t first = q * kChunk, last = std::min(first + kChunk, line.pts.size() - 1);
      // a segment with both ends strictly on one side of c's line cannot meet c (the side is
      // the same product meet() computes first)
      double side = cross(c.a, c.b, line.pts[first]);
      for (std::size_t k = first + 1; k <= last; ++k) {
        const double prev = side;
        side = cross(c.a, c.b, line.pts[k]);
        if ((prev > 0 && side > 0) || (prev < 0 && side < 0)) continue;
        if (k == skip || k == skip + 1) continue;  // segment k runs from point k - 1 to point k
        const Seg s{line.pts[k - 1], line.pts[k]};
        if (!box_of(s).apart(cb) && meet(s, c) && counts(s.a, s.b)) return true;
      }
    }
    return false;
  }
  static bool crosses(const Seg& line, const Seg& c) { return intersects(c, line) && left_of(line.a, line.b, c.b); }
  Line left_, right_;
  Seg entry_, exit_;
};

// The points of `side` at index `from` or later in order of their distance to `other`
// (half the distance between them is the step's length), nearest first, ties to the lower
// index. Mostly the nearest is taken: it is found in one pass over the chunk boxes, and the
// rest is sorted only when it is rejected.
class Candidates {
 public:
  Candidates(const std::vector<P>& side, const std::vector<Box>& boxes, std::size_t from, const P& other,
             std::vector<std::pair<double, std::size_t>>& order)
      : side_(side), from_(from), other_(other), order_(order) {
    best_ = {INFINITY, side.size()};
    if (from >= side.size()) return;
    // chunks whose box is no nearer than the best so far hold no better point (ties go to
    // the lower index, and chunks come in index order); chunk q holds points q * kChunk ..
    // (q + 1) * kChunk: the first holding `from` may be the one it ends
    for (std::size_t q = from == 0 ? 0 : (from - 1) / Bounds::kChunk; q < boxes.size(); ++q) {
      const auto& b = boxes[q];
      const double dx = std::max({b.x0 - other.x, 0.0, other.x - b.x1}), dy = std::max({b.y0 - other.y, 0.0, other.y - b.y1});
      if (dx * dx + dy * dy >= best_.first) continue;
      const std::size_t end = std::min((q + 1) * Bounds::kChunk, side.size() - 1);
      for (std::size_t k = std::max(from, q * Bounds::kChunk); k <= end; ++k) best_ = std::min(best_, std::pair{sq(k), k});
    }
  }
  // the current candidate: its index and half its distance (as boost.geometry takes
  // distances, the root of the squared sum); nullopt when none is left
  std::optional<std::pair<std::size_t, double>> peek() const {
    if (!sorted_) {
      if (best_.second >= side_.size()) return std::nullopt;
      return std::pair{best_.second, std::sqrt(best_.first) / 2};
    }
    if (pos_ >= order_.size()) return std::nullopt;
    return std::pair{order_[pos_].second, std::sqrt(order_[pos_].first) / 2};
  }
  // the current candidate is not usable: move on to the next nearest
  void reject() {
    if (sorted_) {
      ++pos_;
      return;
    }
    sorted_ = true;
    order_.clear();
    for (std::size_t k = from_; k < side_.size(); ++k)
      if (k != best_.second) order_.push_back({sq(k), k});
    std::sort(order_.begin(), order_.end());
  }

 private:
  double sq(std::size_t k) const {
    const double dx = side_[k].x - other_.x, dy = side_[k].y - other_.y;
    return dx * dx + dy * dy;
  }
  const std::vector<P>& side_;
  std::size_t from_;
  P other_;
  std::vector<std::pair<double, std::size_t>>& order_;
  std::pair<double, std::size_t> best_;
  bool sorted_ = false;
  std::size_t pos_ = 0;
};
}  // namespace

std::vector<msgs::Point2> compute_centerline(const std::vector<msgs::Point2>& left,
                                             const std::vector<msgs::Point2>& right) {
  std::vector<msgs::Point2> c;
  if (left.empty() || right.empty()) return c;
  c.reserve(left.size() + right.size());
  thread_local std::vector<Box> left_boxes, right_boxes;  // scratch, kept between calls
  const Bounds bounds(left, right, left_boxes, right_boxes);
  c.push_back(mid(left[0], right[0]));
  std::size_t i = 0, j = 0;
  if (same(left[0], right[0])) {  // closed at the start
    if (left.size() < 2) return c;
    i = 1;
  }
  thread_local std::vector<std::pair<double, std::size_t>> left_order, right_order;  // scratch for the rare sorted search
  // Each step moves on the side whose nearest usable point (at or after its next one) is
  // nearer the other side's current point, left on a tie. The candidates of both sides are
  // taken in one merged order of distance (left first on a tie), so the first usable one is
  // that side's: only it needs the usability tests. Every step advances, so this ends.
  while (true) {
    Candidates lc(left, bounds.line(true).boxes, i + 1, right[j], left_order);
    Candidates rc(right, bounds.line(false).boxes, j + 1, left[i], right_order);
    bool moved = false;
    while (true) {
      const auto l = lc.peek(), r = rc.peek();
      if (!l && !r) break;
      const bool is_left = l && (!r || l->second <= r->second);
      const std::size_t k = is_left ? l->first : r->first;
      const P& p = is_left ? left[k] : right[k];
      const P& other = is_left ? right[j] : left[i];
      const std::size_t other_index = is_left ? j : i;
      // the step from the last centre point, and the connection between the bounds
      if (!bounds.blocks({c.back(), mid(other, p)}) && !bounds.crossed({other, p}, is_left, k) &&
          !bounds.crossed({p, other}, !is_left, other_index)) {
        (is_left ? i : j) = k;
        moved = true;
        break;
      }
      (is_left ? lc : rc).reject();
    }
    if (!moved) break;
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
