#include "onestack/map/lanelet_map.hpp"

#include <charconv>
#include <cmath>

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
}  // namespace

std::vector<msgs::Point2> compute_centerline(const std::vector<msgs::Point2>& left,
                                             const std::vector<msgs::Point2>& right) {
  std::vector<msgs::Point2> c;
  if (left.empty() || right.empty()) return c;
  c.reserve(left.size() + right.size());
  std::size_t i = 0, j = 0;
  c.push_back(mid(left[0], right[0]));
  if (dist(left[0], right[0]) == 0 && left.size() > 1) i = 1;  // closed at the start
  while (i + 1 < left.size() || j + 1 < right.size()) {
    const bool can_left = i + 1 < left.size();
    const bool can_right = j + 1 < right.size();
    const double dl = can_left ? dist(left[i + 1], right[j]) : INFINITY;
    const double dr = can_right ? dist(right[j + 1], left[i]) : INFINITY;
    // Advance the side whose next point is closer; written so that NaN distances can
    // never move past the end of a bound.
    if (can_left && (!can_right || !(dr < dl))) ++i;
    else ++j;
    c.push_back(mid(left[i], right[j]));
  }
  return c;
}

double polyline_length(const std::vector<msgs::Point2>& line) {
  double len = 0;
  for (std::size_t k = 1; k < line.size(); ++k) len += dist(line[k - 1], line[k]);
  return len;
}

}  // namespace onestack::map
