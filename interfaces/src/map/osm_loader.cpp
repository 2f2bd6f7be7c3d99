// Lanelet2 OSM XML -> LaneletMap.
#include "onestack/map/osm_loader.hpp"

#include "plane.hpp"

#include <GeographicLib/UTMUPS.hpp>
#include <pugixml.hpp>

#include <algorithm>
#include <charconv>
#include <cstring>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

namespace onestack::map {

namespace {

using Severity = MapIssue::Severity;

const std::set<std::string, std::less<>> kLaneletSubtypes = {
    "road", "highway", "play_street", "emergency_lane", "bus_lane", "bicycle_lane", "exit",
    "walkway", "shared_walkway", "crosswalk", "stairs", "rail"};
const std::set<std::string, std::less<>> kLineTypes = {
    "line_thin", "line_thick", "curbstone", "virtual", "road_border", "stop_line", "traffic_light",
    "traffic_sign", "pedestrian_marking", "bike_marking", "zebra_marking", "keepout", "wall", "fence",
    "guard_rail", "rail", "zig-zag", "symbol", "start", "end", "light_post", "arrow", "bump",
    "parking_space", "parking_bay", "visualization"};
const std::set<std::string, std::less<>> kLocations = {"urban", "nonurban", "private"};

bool parse_id(const char* s, Id& out) {
  if (!s || !*s) return false;
  const char* end = s + std::strlen(s);
  auto [p, ec] = std::from_chars(s, end, out);
  return ec == std::errc() && p == end;
}

bool parse_double(const char* s, double& out) {
  if (!s || !*s) return false;
  const char* end = s + std::strlen(s);
  auto [p, ec] = std::from_chars(s, end, out);
  return ec == std::errc() && p == end && std::isfinite(out);
}

class Loader {
 public:
  // `text` is parsed in place (pugixml's in-situ mode): the loader owns it.
  Loader(std::string text, const std::string& name, const LoadOptions& opts)
      : text_(std::move(text)), name_(name), opts_(opts), map_(std::make_shared<LaneletMap>()) {
    const char* const begin = text_.data();
    const char* const end = begin + text_.size();
    for (const char* p = begin; (p = static_cast<const char*>(std::memchr(p, '\n', static_cast<std::size_t>(end - p)))); ++p)
      newlines_.push_back(static_cast<std::size_t>(p - begin));
  }

  std::shared_ptr<LaneletMap> run() {
    pugi::xml_document doc;
    const pugi::xml_parse_result res = doc.load_buffer_inplace(text_.data(), text_.size(), pugi::parse_default, pugi::encoding_utf8);
    if (!res) throw MapError(name_ + ":" + std::to_string(line_of(res.offset)) + ": XML error: " + res.description());
    const pugi::xml_node osm = doc.child("osm");
    if (!osm) throw MapError(name_ + ":1: not an OSM file (no <osm> element)");
    map_->source = name_;
    // one pass sorts the elements by kind (document order kept within each kind)
    std::vector<pugi::xml_node> nodes, ways, relations;
    for (pugi::xml_node n = osm.first_child(); n; n = n.next_sibling()) {
      const char* tag = n.name();
      if (std::strcmp(tag, "node") == 0) nodes.push_back(n);
      else if (std::strcmp(tag, "way") == 0) ways.push_back(n);
      else if (std::strcmp(tag, "relation") == 0) relations.push_back(n);
    }
    point_ids_.reserve(nodes.size());
    way_ids_.reserve(ways.size());
    read_nodes(nodes);
    project();
    read_ways(ways);
    read_relations(relations);
    finish();
    return map_;
  }

 private:
  std::size_t line_of(std::ptrdiff_t offset) const {
    if (offset < 0) return 0;
    return static_cast<std::size_t>(std::upper_bound(newlines_.begin(), newlines_.end(), static_cast<std::size_t>(offset)) -
                                    newlines_.begin()) + 1;
  }
  std::size_t line_of(const pugi::xml_node& n) const { return line_of(n.offset_debug()); }

  void issue(Severity s, const std::string& element, const pugi::xml_node& n, std::string msg) {
    map_->issues.push_back({s, element, line_of(n), std::move(msg)});
  }

  static bool deleted(const pugi::xml_node& n) { return std::string_view(n.attribute("action").value()) == "delete"; }

  Attributes tags(const pugi::xml_node& n) {
    Attributes a;
    for (const auto& t : n.children("tag")) a.items.emplace_back(t.attribute("k").value(), t.attribute("v").value());
    return a;
  }

  struct RawNode {
    double lat = NAN, lon = NAN, ele = 0, lx = NAN, ly = NAN;
  };

  void read_nodes(const std::vector<pugi::xml_node>& nodes) {
    for (const auto& n : nodes) {
      // the attributes in one pass (a node has five or so; looking each up by name walks them all)
      const char *id_s = "", *lat_s = "", *lon_s = "", *action = "";
      for (pugi::xml_attribute a = n.first_attribute(); a; a = a.next_attribute()) {
        const char* an = a.name();
        if (std::strcmp(an, "id") == 0) id_s = a.value();
        else if (std::strcmp(an, "lat") == 0) lat_s = a.value();
        else if (std::strcmp(an, "lon") == 0) lon_s = a.value();
        else if (std::strcmp(an, "action") == 0) action = a.value();
      }
      if (std::strcmp(action, "delete") == 0) continue;
      Id id = 0;
      if (!parse_id(id_s, id)) {
        issue(Severity::kError, "node", n, std::string("invalid id '") + id_s + "'");
        continue;
      }
      RawNode r;
      const bool has_geo = parse_double(lat_s, r.lat) && parse_double(lon_s, r.lon) && std::abs(r.lat) <= 90 && std::abs(r.lon) <= 180;
      for (const auto& t : n.children("tag")) {
        const std::string_view k = t.attribute("k").value();
        double v = 0;
        if (k == "ele" && parse_double(t.attribute("v").value(), v)) r.ele = v;
        else if (k == "local_x" && parse_double(t.attribute("v").value(), v)) r.lx = v;
        else if (k == "local_y" && parse_double(t.attribute("v").value(), v)) r.ly = v;
      }
      if (!has_geo && (std::isnan(r.lx) || std::isnan(r.ly))) {
        issue(Severity::kError, "node " + std::to_string(id), n, "no valid lat/lon and no local_x/local_y");
        continue;
      }
      if (!has_geo) r.lat = r.lon = NAN;
      constexpr double kMaxLocal = 1e7;  // m; beyond any map a vehicle drives on
      if (!std::isnan(r.lx) && (std::abs(r.lx) > kMaxLocal || std::abs(r.ly) > kMaxLocal)) {
        issue(Severity::kError, "node " + std::to_string(id), n, "local_x/local_y beyond 10,000 km");
        continue;
      }
      if (point_ids_.count(id)) {
        issue(Severity::kError, "node " + std::to_string(id), n, "duplicate id");
        continue;
      }
      point_ids_.emplace(id, static_cast<Index>(raw_.size()));
      raw_.push_back(r);
      Point p;
      p.id = id;
      map_->points.push_back(p);
    }
  }

  void project() {
    bool all_local = !raw_.empty();
    for (const auto& r : raw_) all_local = all_local && !std::isnan(r.lx) && !std::isnan(r.ly);
    using P = LoadOptions::Projection;
    const bool local = opts_.projection == P::kLocalXY || (opts_.projection == P::kAuto && all_local);
    map_->projection = local ? "local_xy" : "utm";
    if (opts_.origin) map_->origin = *opts_.origin;
    else if (!raw_.empty() && !std::isnan(raw_[0].lat)) map_->origin = {raw_[0].lat, raw_[0].lon, 0};
    int zone = 0;
    bool northp = true;
    double ox = 0, oy = 0;
    if (raw_.empty()) return;  // nothing to project
    if (!local) {
      if (std::isnan(map_->origin.latitude)) throw MapError(name_ + ": no origin for the UTM projection");
      double gamma = 0, k = 0;
      GeographicLib::UTMUPS::Forward(map_->origin.latitude, map_->origin.longitude, zone, northp, ox, oy, gamma, k);
    }
    for (std::size_t i = 0; i < raw_.size(); ++i) {
      const RawNode& r = raw_[i];
      Point& p = map_->points[i];
      p.z = r.ele;
      p.lat = std::isnan(r.lat) ? 0 : r.lat;
      p.lon = std::isnan(r.lon) ? 0 : r.lon;
      if (local) {
        if (std::isnan(r.lx) || std::isnan(r.ly)) {
          map_->issues.push_back({Severity::kError, "node " + std::to_string(p.id), 0, "no local_x/local_y in a local_xy map"});
          p.x = p.y = 0;
          continue;
        }
        p.x = r.lx;
        p.y = r.ly;
        continue;
      }
      if (std::isnan(r.lat)) {
        map_->issues.push_back({Severity::kError, "node " + std::to_string(p.id), 0, "no lat/lon for the UTM projection"});
        continue;
      }
      int z = 0;
      bool np = true;
      double x = 0, y = 0, gamma = 0, k = 0;
      try {
        GeographicLib::UTMUPS::Forward(r.lat, r.lon, z, np, x, y, gamma, k, zone);
      } catch (const std::exception& e) {
        map_->issues.push_back({Severity::kError, "node " + std::to_string(p.id), 0, std::string("projection failed: ") + e.what()});
        continue;
      }
      p.x = x - ox;
      p.y = y - oy;
    }
  }

  void read_ways(const std::vector<pugi::xml_node>& ways) {
    for (const auto& w : ways) {
      if (deleted(w)) continue;
      Id id = 0;
      if (!parse_id(w.attribute("id").value(), id)) {
        issue(Severity::kError, "way", w, std::string("invalid id '") + w.attribute("id").value() + "'");
        continue;
      }
      const std::string el = "way " + std::to_string(id);
      LineString ls;
      ls.id = id;
      ls.line = line_of(w);
      // one walk over the way's children: node references, then the tags
      bool has_tags = false;
      for (pugi::xml_node nd = w.first_child(); nd; nd = nd.next_sibling()) {
        if (std::strcmp(nd.name(), "nd") != 0) {
          has_tags = has_tags || std::strcmp(nd.name(), "tag") == 0;
          continue;
        }
        Id ref = 0;
        if (!parse_id(nd.attribute("ref").value(), ref)) {
          issue(Severity::kError, el, nd, "invalid node reference");
          continue;
        }
        auto it = point_ids_.find(ref);
        if (it == point_ids_.end()) {
          issue(Severity::kError, el, nd, "references missing node " + std::to_string(ref) + " (point dropped)");
          continue;
        }
        if (!ls.points.empty() && ls.points.back() == it->second) continue;  // repeated point
        ls.points.push_back(it->second);
      }
      if (ls.points.size() < 2) {
        issue(Severity::kError, el, w, "has fewer than 2 valid points (dropped)");
        continue;
      }
      if (has_tags) ls.attributes = tags(w);
      ls.type = std::string(ls.attributes.get_or("type", ""));
      ls.subtype = std::string(ls.attributes.get_or("subtype", ""));
      if (!ls.type.empty() && !kLineTypes.count(ls.type))
        issue(Severity::kWarning, el, w, "unknown linestring type '" + ls.type + "'");
      if (way_ids_.count(id)) {
        issue(Severity::kError, el, w, "duplicate id");
        continue;
      }
      way_ids_.emplace(id, static_cast<Index>(map_->linestrings.size()));
      map_->linestrings.push_back(std::move(ls));
    }
  }

  struct Member {
    std::string_view type, role;  // into the parsed document
    Id ref = 0;
    pugi::xml_node node;
  };

  std::vector<Member> members(const pugi::xml_node& r) {
    std::vector<Member> out;
    for (const auto& m : r.children("member")) {
      Member x;
      x.type = m.attribute("type").value();
      x.role = m.attribute("role").value();
      x.node = m;
      if (!parse_id(m.attribute("ref").value(), x.ref)) {
        issue(Severity::kError, "relation member", m, "invalid member reference");
        continue;
      }
      out.push_back(x);
    }
    return out;
  }

  Index way(const Member& m, const std::string& el) {
    if (m.type != "way") {
      issue(Severity::kError, el, m.node, "role '" + std::string(m.role) + "' must be a way, is a " + std::string(m.type));
      return kNoIndex;
    }
    auto it = way_ids_.find(m.ref);
    if (it == way_ids_.end()) {
      issue(Severity::kError, el, m.node, "references missing way " + std::to_string(m.ref));
      return kNoIndex;
    }
    return it->second;
  }

  void read_relations(const std::vector<pugi::xml_node>& relations) {
    // Two passes: regulatory elements first (lanelets refer to them), lanelets and areas next.
    std::vector<pugi::xml_node> lanelets, areas, regelems;
    for (const auto& r : relations) {
      if (deleted(r)) continue;
      Id id = 0;
      if (!parse_id(r.attribute("id").value(), id)) {
        issue(Severity::kError, "relation", r, std::string("invalid id '") + r.attribute("id").value() + "'");
        continue;
      }
      std::string type;
      for (const auto& t : r.children("tag"))
        if (std::string_view(t.attribute("k").value()) == "type") type = t.attribute("v").value();
      if (type == "lanelet") lanelets.push_back(r);
      else if (type == "multipolygon") areas.push_back(r);
      else if (type == "regulatory_element") regelems.push_back(r);
      else issue(Severity::kWarning, "relation " + std::to_string(id), r, "unknown relation type '" + type + "' (ignored)");
    }
    for (const auto& r : regelems) read_regulatory(r);
    for (const auto& r : lanelets) read_lanelet(r);
    for (const auto& r : areas) read_area(r);
    resolve_regulatory_lanelets();
  }

  struct PendingRole {
    Index regelem;
    bool yield;
    Id lanelet;
    pugi::xml_node node;
  };

  void read_regulatory(const pugi::xml_node& r) {
    RegulatoryElement e;
    parse_id(r.attribute("id").value(), e.id);
    e.line = line_of(r);
    e.attributes = tags(r);
    e.subtype = std::string(e.attributes.get_or("subtype", ""));
    const std::string el = "regulatory element " + std::to_string(e.id);
    std::vector<PendingRole> roles;  // kept only if the element is accepted
    if (e.subtype == "traffic_light") e.kind = RegulatoryKind::kTrafficLight;
    else if (e.subtype == "right_of_way") e.kind = RegulatoryKind::kRightOfWay;
    else if (e.subtype == "speed_limit") e.kind = RegulatoryKind::kSpeedLimit;
    else if (e.subtype == "traffic_sign") e.kind = RegulatoryKind::kTrafficSign;
    else if (e.subtype == "all_way_stop") e.kind = RegulatoryKind::kAllWayStop;
    else issue(Severity::kWarning, el, r, "unknown regulatory element subtype '" + e.subtype + "'");
    for (const auto& m : members(r)) {
      if (m.role == "refers") {
        if (Index w = way(m, el); w != kNoIndex) e.refers.push_back(w);
      } else if (m.role == "ref_line" || m.role == "cancel_line") {
        if (Index w = way(m, el); w != kNoIndex) e.ref_lines.push_back(w);
      } else if (m.role == "right_of_way" || m.role == "yield") {
        roles.push_back({static_cast<Index>(map_->regulatory.size()), m.role == "yield", m.ref, m.node});
      } else if (m.role != "light_bulbs" && m.role != "cancels") {
        issue(Severity::kWarning, el, m.node, "unknown member role '" + std::string(m.role) + "'");
      }
    }
    if (e.kind == RegulatoryKind::kSpeedLimit) e.speed_limit_mps = speed_from_sign(e);
    if (e.kind == RegulatoryKind::kTrafficLight && e.ref_lines.empty())
      issue(Severity::kWarning, el, r, "traffic light without a stop line (ref_line)");
    if (regulatory_ids_.count(e.id)) {
      issue(Severity::kError, el, r, "duplicate id");
      return;
    }
    regulatory_ids_.emplace(e.id, static_cast<Index>(map_->regulatory.size()));
    map_->regulatory.push_back(std::move(e));
    pending_roles_.insert(pending_roles_.end(), roles.begin(), roles.end());
  }

  // Speed from a German sign code (de274-50, de274_1 with a speed tag) or a speed_limit tag.
  std::optional<double> speed_from_sign(const RegulatoryElement& e) {
    auto kmh = [](std::string_view s) -> std::optional<double> {
      double v = 0;
      auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
      if (ec != std::errc() || p == s.data()) return std::nullopt;
      return v / 3.6;
    };
    if (auto v = e.attributes.get("speed_limit")) return kmh(*v);
    for (Index w : e.refers) {
      const auto& ls = map_->linestrings[w];
      for (const std::string_view key : {"speed_limit", "sign_speed"})
        if (auto v = ls.attributes.get(key)) return kmh(*v);
      const std::string_view st = ls.subtype;
      for (const std::string_view prefix : {"de274-", "de274_"})
        if (st.substr(0, prefix.size()) == prefix) {
          auto v = kmh(st.substr(prefix.size()));
          if (v && *v * 3.6 >= 5) return v;
        }
    }
    for (Index w : e.refers)  // a sign whose subtype is the bare number (km/h)
      if (auto v = kmh(map_->linestrings[w].attributes.get_or("subtype", ""))) return v;
    return std::nullopt;
  }

  void read_lanelet(const pugi::xml_node& r) {
    Lanelet l;
    parse_id(r.attribute("id").value(), l.id);
    l.line = line_of(r);
    const std::string el = "lanelet " + std::to_string(l.id);
    bool ok = true, has_left = false, has_right = false;
    for (const auto& m : members(r)) {
      if (m.role == "left" || m.role == "right") {
        Index w = way(m, el);
        if (w == kNoIndex) {
          ok = false;
          continue;
        }
        (m.role == "left" ? l.left : l.right).index = w;
        (m.role == "left" ? has_left : has_right) = true;
      } else if (m.role == "centerline") {
        l.centerline_ls = way(m, el);
      } else if (m.role == "regulatory_element") {
        auto it = regulatory_ids_.find(m.ref);
        if (it == regulatory_ids_.end()) issue(Severity::kError, el, m.node, "references missing regulatory element " + std::to_string(m.ref));
        else l.regulatory.push_back(it->second);
      } else {
        issue(Severity::kWarning, el, m.node, "unknown member role '" + std::string(m.role) + "'");
      }
    }
    if (!ok || !has_left || !has_right) {
      if (ok) issue(Severity::kError, el, r, std::string("has no ") + (has_left ? "right" : "left") + " bound (dropped)");
      else issue(Severity::kError, el, r, "dropped: a bound is missing");
      return;
    }
    l.attributes = tags(r);
    l.subtype = std::string(l.attributes.get_or("subtype", ""));
    l.location = std::string(l.attributes.get_or("location", ""));
    if (!l.subtype.empty() && !kLaneletSubtypes.count(l.subtype))
      issue(Severity::kWarning, el, r, "unknown lanelet subtype '" + l.subtype + "'");
    if (!l.location.empty() && !kLocations.count(l.location))
      issue(Severity::kWarning, el, r, "unknown location '" + l.location + "'");
    if (auto ow = l.attributes.get("one_way"); ow && !l.attributes.get_bool("one_way"))
      issue(Severity::kWarning, el, r, "one_way must be yes or no, is '" + std::string(*ow) + "'");
    // Bounds are oriented by their geometry (orient_bounds: Lanelet2's geometry::align, then the ends).
    const auto [left, right] = orient_bounds(l, r);
    l.centerline = l.centerline_ls != kNoIndex ? map_->polyline({l.centerline_ls, false}) : compute_centerline(left, right);
    l.length = polyline_length(l.centerline);
    if (lanelet_ids_.count(l.id)) {
      issue(Severity::kError, el, r, "duplicate id");
      return;
    }
    lanelet_ids_.emplace(l.id, static_cast<Index>(map_->lanelets.size()));
    map_->lanelets.push_back(std::move(l));
  }

  // Bounds may be stored in either direction; as Lanelet2's loader does (geometry::align),
  // invert the left bound unless the right bound's middle lies to its right, then the right
  // bound unless the left bound's middle lies to its left. Where even then the bounds run
  // against each other (their ends pair up crosswise: in practice, bounds that cross),
  // Lanelet2 keeps them and builds a centreline across the lanelet; so does this loader,
  // with a warning that names the lanelet. Returns the two bounds' points in the
  // direction of use (each built once, reversed with its bound).
  std::pair<std::vector<msgs::Point2>, std::vector<msgs::Point2>> orient_bounds(Lanelet& l, const pugi::xml_node& r) {
    auto left = map_->polyline(l.left), right = map_->polyline(l.right);
    const auto middle = [](const std::vector<msgs::Point2>& pl) {
      if (pl.size() > 2) return pl[pl.size() / 2];
      return msgs::Point2{(pl.front().x + pl.back().x) / 2, (pl.front().y + pl.back().y) / 2};
    };
    const auto invert = [](LineRef& ref, std::vector<msgs::Point2>& pl) {
      ref = ref.invert();
      std::reverse(pl.begin(), pl.end());
    };
    if (!(signed_distance(left, middle(right)) < 0)) invert(l.left, left);
    if (!(signed_distance(right, middle(left)) > 0)) invert(l.right, right);
    const auto d = [](const msgs::Point2& a, const msgs::Point2& b) { return std::hypot(a.x - b.x, a.y - b.y); };
    if (d(left.front(), right.back()) + d(left.back(), right.front()) < d(left.front(), right.front()) + d(left.back(), right.back()))
      issue(Severity::kWarning, "lanelet " + std::to_string(l.id), r,
            "bounds run against each other after the alignment (do they cross?); as in Lanelet2, the centreline crosses the lanelet");
    return {std::move(left), std::move(right)};
  }

  // Lanelet2's signed distance of a point to a line string (geometry::signedDistance): the
  // distance to the nearest segment (the first of equals), positive when the point is left
  // of that segment. Where the nearest point is a segment's end, the next segment may turn
  // the side (a point beside a corner): if the point is on the other side of the next
  // segment, and that segment turns away from the point's side, the side flips.
  static double signed_distance(const std::vector<msgs::Point2>& ls, msgs::Point2 p) {
    using plane::left_of;
    double best = INFINITY;
    std::size_t seg = 0;
    bool at_end = false;
    for (std::size_t i = 0; i + 1 < ls.size(); ++i) {
      const auto &a = ls[i], &b = ls[i + 1];
      const double vx = b.x - a.x, vy = b.y - a.y, c1 = (p.x - a.x) * vx + (p.y - a.y) * vy, c2 = vx * vx + vy * vy;
      msgs::Point2 q = a;
      bool end = false;
      if (c1 > 0) {
        if (c2 <= c1) q = b, end = true;
        else q = {a.x + vx * (c1 / c2), a.y + vy * (c1 / c2)};
      }
      const double dist = std::hypot(p.x - q.x, p.y - q.y);
      if (dist < best) best = dist, seg = i, at_end = end;
    }
    if (ls.size() < 2) return 0;
    bool left = left_of(ls[seg], ls[seg + 1], p);
    if (at_end && seg + 2 < ls.size()) {
      const auto &a = ls[seg], &b = ls[seg + 1], &next = ls[seg + 2];
      if (left != left_of(b, next, p) && left == left_of(a, b, next)) left = !left;
    }
    return left ? best : -best;
  }

  void read_area(const pugi::xml_node& r) {
    Area a;
    parse_id(r.attribute("id").value(), a.id);
    a.line = line_of(r);
    const std::string el = "area " + std::to_string(a.id);
    std::vector<Index> outer;
    for (const auto& m : members(r)) {
      if (m.role == "outer") {
        if (Index w = way(m, el); w != kNoIndex) outer.push_back(w);
      } else if (m.role == "inner") {
        // inner rings are kept as given (one ring per closed way)
        if (Index w = way(m, el); w != kNoIndex) a.inner.push_back({LineRef{w, false}});
      } else if (m.role == "regulatory_element") {
        auto it = regulatory_ids_.find(m.ref);
        if (it != regulatory_ids_.end()) a.regulatory.push_back(it->second);
        else issue(Severity::kError, el, m.node, "references missing regulatory element " + std::to_string(m.ref));
      } else {
        issue(Severity::kWarning, el, m.node, "unknown member role '" + std::string(m.role) + "'");
      }
    }
    a.attributes = tags(r);
    a.subtype = std::string(a.attributes.get_or("subtype", ""));
    if (outer.empty()) {
      issue(Severity::kError, el, r, "has no outer ring (dropped)");
      return;
    }
    if (!chain_ring(outer, a)) {
      issue(Severity::kError, el, r, "outer ring is not closed (dropped)");
      return;
    }
    map_->areas.push_back(std::move(a));
  }

  // Orders and orients the outer ways into one closed ring.
  bool chain_ring(std::vector<Index> ways, Area& a) {
    const auto& L = map_->linestrings;
    LineRef first{ways[0], false};
    a.outer.push_back(first);
    ways.erase(ways.begin());
    Index start = map_->front(first), end = map_->back(first);
    while (!ways.empty()) {
      bool found = false;
      for (std::size_t k = 0; k < ways.size(); ++k) {
        const auto& pts = L[ways[k]].points;
        if (pts.front() == end || pts.back() == end) {
          LineRef ref{ways[k], pts.back() == end};
          a.outer.push_back(ref);
          end = map_->back(ref);
          ways.erase(ways.begin() + static_cast<std::ptrdiff_t>(k));
          found = true;
          break;
        }
      }
      if (!found) return false;
    }
    if (start != end) return false;
    for (const auto& ref : a.outer) {
      auto pl = map_->polyline(ref);
      a.outer_polygon.insert(a.outer_polygon.end(), pl.begin(), pl.end() - 1);
    }
    return a.outer_polygon.size() >= 3;
  }

  void resolve_regulatory_lanelets() {
    for (const auto& p : pending_roles_) {
      auto it = lanelet_ids_.find(p.lanelet);
      if (it == lanelet_ids_.end()) {
        issue(Severity::kError, "regulatory element " + std::to_string(map_->regulatory[p.regelem].id), p.node,
              "references missing lanelet " + std::to_string(p.lanelet));
        continue;
      }
      (p.yield ? map_->regulatory[p.regelem].yield : map_->regulatory[p.regelem].right_of_way).push_back(it->second);
    }
  }

  void finish() {
    map_->adopt_indexes(std::move(point_ids_), std::move(way_ids_), std::move(lanelet_ids_), std::move(regulatory_ids_));
  }

  std::string text_;
  std::string name_;
  LoadOptions opts_;
  std::shared_ptr<LaneletMap> map_;
  std::vector<std::size_t> newlines_;
  std::vector<RawNode> raw_;
  std::unordered_map<Id, Index> point_ids_, way_ids_, lanelet_ids_, regulatory_ids_;
  std::vector<PendingRole> pending_roles_;
};

}  // namespace

std::shared_ptr<LaneletMap> load_osm_string(const std::string& text, const std::string& name, const LoadOptions& options) {
  return Loader(text, name, options).run();  // one copy, parsed in place
}

std::shared_ptr<LaneletMap> load_osm_file(const std::filesystem::path& file, const LoadOptions& options) {
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec)) throw MapError(file.string() + ": is a directory, not a map file");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw MapError(file.string() + ": cannot open map file");
  std::string text;
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  in.seekg(0, std::ios::beg);
  if (size > 0) {  // read at once; a stream that cannot tell its size is read piecewise
    text.resize(static_cast<std::size_t>(size));
    in.read(text.data(), size);
    text.resize(static_cast<std::size_t>(in.gcount()));
  } else {
    in.clear();
    in.seekg(0, std::ios::beg);
    std::stringstream ss;
    if (!(ss << in.rdbuf()) && in.peek() != std::char_traits<char>::eof())
      throw MapError(file.string() + ": cannot read map file");
    text = std::move(ss).str();
  }
  if (in.bad()) throw MapError(file.string() + ": cannot read map file");
  return Loader(std::move(text), file.string(), options).run();
}

}  // namespace onestack::map
