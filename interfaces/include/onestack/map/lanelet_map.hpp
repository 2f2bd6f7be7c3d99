#pragma once
// The HD map model (paper Sec. II-A, Lanelet2 primitives): points, linestrings,
// lanelets, areas and regulatory elements with their attributes. Built once by a loader,
// then immutable: published as shared_ptr<const LaneletMap> on a latched topic and read
// by every component without locks. Elements refer to each other by index; ids are the
// map file's 64-bit ids.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

#include "onestack/msgs/geometry.hpp"
#include "onestack/runtime/time.hpp"

namespace onestack::map {

using Id = std::int64_t;
using Index = std::uint32_t;
inline constexpr Index kNoIndex = 0xffffffffu;

struct Attributes {
  std::vector<std::pair<std::string, std::string>> items;
  std::optional<std::string_view> get(std::string_view key) const {
    for (const auto& [k, v] : items)
      if (k == key) return std::string_view(v);
    return std::nullopt;
  }
  std::string_view get_or(std::string_view key, std::string_view fallback) const {
    auto v = get(key);
    return v ? *v : fallback;
  }
  // yes / no / true / false / 1 / 0; nullopt when absent or not a boolean.
  std::optional<bool> get_bool(std::string_view key) const;
  std::optional<double> get_double(std::string_view key) const;
  bool has_prefix(std::string_view prefix) const {
    for (const auto& [k, v] : items)
      if (k.compare(0, prefix.size(), prefix) == 0) return true;
    return false;
  }
};

struct Point {
  Id id = 0;
  double x = 0, y = 0, z = 0;  // local Cartesian frame, m
  double lat = 0, lon = 0;     // as read (0 when the file has only local coordinates)
};

struct LineString {
  Id id = 0;
  std::vector<Index> points;
  Attributes attributes;
  std::string type, subtype;  // cached from attributes
  std::size_t line = 0;       // file line of the element
};

// A linestring used forwards or backwards.
struct LineRef {
  Index index = kNoIndex;
  bool inverted = false;
  bool operator==(const LineRef&) const = default;
  LineRef invert() const { return {index, !inverted}; }
};

enum class RegulatoryKind : std::uint8_t { kTrafficLight, kRightOfWay, kSpeedLimit, kTrafficSign, kAllWayStop, kOther };

struct RegulatoryElement {
  Id id = 0;
  RegulatoryKind kind = RegulatoryKind::kOther;
  std::string subtype;
  Attributes attributes;
  std::vector<Index> refers;        // linestrings: traffic lights, traffic signs
  std::vector<Index> ref_lines;     // linestrings: stop lines
  std::vector<Index> right_of_way;  // lanelets with priority
  std::vector<Index> yield;         // lanelets that must yield
  std::optional<double> speed_limit_mps;  // kSpeedLimit
  std::size_t line = 0;
};

struct Lanelet {
  Id id = 0;
  LineRef left, right;
  Index centerline_ls = kNoIndex;  // explicit centerline linestring, if the file has one
  Attributes attributes;
  std::string subtype, location;
  std::vector<Index> regulatory;   // regulatory elements that apply
  std::vector<msgs::Point2> centerline;  // computed (or the explicit one)
  double length = 0;                     // 2D centerline length, m
  std::size_t line = 0;
};

struct Area {
  Id id = 0;
  std::vector<LineRef> outer;
  std::vector<std::vector<LineRef>> inner;
  Attributes attributes;
  std::string subtype;
  std::vector<msgs::Point2> outer_polygon;  // closed ring, last point != first
  std::vector<Index> regulatory;
  std::size_t line = 0;
};

// Something the loader noticed: the element id, the file line and what is wrong.
struct MapIssue {
  enum class Severity : std::uint8_t { kWarning, kError };
  Severity severity = Severity::kWarning;
  std::string element;  // e.g. "way 1234"
  std::size_t line = 0;
  std::string message;
  std::string str(const std::string& file) const;
};

class LaneletMap {
 public:
  static constexpr std::string_view kTypeName = "onestack.map.LaneletMap";

  runtime::Time stamp{0};
  std::string source;             // file it was read from
  msgs::GeoPoint origin;          // geodetic reference point of the local frame
  std::string projection;         // "utm" | "local_xy"
  std::vector<Point> points;
  std::vector<LineString> linestrings;
  std::vector<Lanelet> lanelets;
  std::vector<Area> areas;
  std::vector<RegulatoryElement> regulatory;
  std::vector<MapIssue> issues;

  const Point& point(Index i) const { return points[i]; }
  // Points of a linestring in the direction of use.
  std::vector<msgs::Point2> polyline(const LineRef& r) const;
  // The ring between two bounds: the left bound, then the right bound backwards.
  std::vector<msgs::Point2> polygon(const LineRef& left, const LineRef& right) const;
  // Ends of a traffic light's (first) stop line; nullopt for other elements or none given.
  std::optional<std::pair<msgs::Point2, msgs::Point2>> stop_line(const RegulatoryElement& e) const;
  Index point_index(Id id) const { return find(point_ids_, id); }
  Index linestring_index(Id id) const { return find(linestring_ids_, id); }
  Index lanelet_index(Id id) const { return find(lanelet_ids_, id); }
  Index area_index(Id id) const { return find(area_ids_, id); }
  Index regulatory_index(Id id) const { return find(regulatory_ids_, id); }
  const Lanelet* lanelet(Id id) const {
    const Index i = lanelet_index(id);
    return i == kNoIndex ? nullptr : &lanelets[i];
  }
  // First / last point of a bound in its direction of use.
  Index front(const LineRef& r) const;
  Index back(const LineRef& r) const;
  std::size_t warnings() const;
  std::size_t errors() const;

  // Called by loaders once all elements are in place.
  void rebuild_indexes();
  // The same for a loader that kept the id maps it built while reading (each maps every
  // element's id to its index; a map of the wrong size is rebuilt); areas are indexed here.
  using IdMap = std::unordered_map<Id, Index>;
  void adopt_indexes(IdMap points, IdMap linestrings, IdMap lanelets, IdMap regulatory);

 private:
  static Index find(const std::unordered_map<Id, Index>& m, Id id) {
    auto it = m.find(id);
    return it == m.end() ? kNoIndex : it->second;
  }
  std::unordered_map<Id, Index> point_ids_, linestring_ids_, lanelet_ids_, area_ids_, regulatory_ids_;
};

// Lanelet2's centerline construction (lanelet2_core's calculateCenterline, rewritten):
// from the midpoint of the two start points, each step moves on one bound to the point
// (at or after the next one) nearest the other bound's current point whose connection is
// usable: the step from the last centre point to the new one meets neither bound nor
// leaves through the entry or exit line, and the connection between the bounds crosses
// neither bound elsewhere. The side with the nearer such point moves (left on a tie), and
// may skip points; the midpoint of the two end points closes the line.
std::vector<msgs::Point2> compute_centerline(const std::vector<msgs::Point2>& left,
                                             const std::vector<msgs::Point2>& right);
double polyline_length(const std::vector<msgs::Point2>& line);
// Lanelet2's approximatedLength2d of a line: the distances between every step-th point,
// step = max(1, n / 10), plus the rest to the last point.
double approximated_length(const std::vector<msgs::Point2>& line);

}  // namespace onestack::map
