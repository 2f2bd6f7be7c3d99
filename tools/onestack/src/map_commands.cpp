#include "map_commands.hpp"

#include "commands.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "onestack/map/driving_area.hpp"
#include "onestack/map/osm_loader.hpp"
#include "onestack/map/routing_graph.hpp"
#include "onestack/runtime/numbers.hpp"

namespace onestack::cli {

using nlohmann::json;
namespace m = onestack::map;
namespace rt = onestack::runtime;

namespace {

const char* kMapUsage =
    "usage: onestack map info MAP [--origin LAT,LON] [--json]\n"
    "       onestack map route MAP FROM TO [VIA...] [--cost distance|travel_time|centerline] [--lane-change-cost C]\n"
    "                          [--no-lane-changes] [--rules de|gb|jp] [--participant vehicle|bicycle|pedestrian] [--json]\n"
    "       onestack map render MAP [--route FROM,[VIA,...,]TO] -o OUT.svg\n";

std::shared_ptr<m::LaneletMap> load(const MapOptions& o) {
  m::LoadOptions lo;
  if (!o.origin.empty()) {
    const auto comma = o.origin.find(',');
    const auto lat = comma == std::string::npos ? std::nullopt : rt::parse_double(std::string_view(o.origin).substr(0, comma));
    const auto lon = comma == std::string::npos ? std::nullopt : rt::parse_double(std::string_view(o.origin).substr(comma + 1));
    if (!lat || !lon || std::abs(*lat) > 90 || std::abs(*lon) > 180)
      throw std::invalid_argument("--origin must be LAT,LON in degrees (e.g. 49.0,8.4), got '" + o.origin + "'");
    lo.origin = msgs::GeoPoint{*lat, *lon, 0};
  }
  return m::load_osm_file(o.args.at(0), lo);
}

// The map's traffic-rule location: --rules, else the most common lanelet region tag.
std::string location(const m::LaneletMap& map, const MapOptions& o) {
  if (!o.rules.empty()) return o.rules;
  std::map<std::string, int> count;
  for (const auto& l : map.lanelets)
    if (auto r = l.attributes.get("region")) ++count[std::string(*r)];
  std::string best = "de";
  int n = 0;
  for (const auto& [k, v] : count)
    if (v > n && (k == "de" || k == "gb" || k == "jp")) best = k, n = v;
  return best;
}

m::Id parse_id(const std::string& s) {
  const auto v = rt::parse_int(s);
  if (!v) throw std::invalid_argument("'" + s + "' is not a lanelet id");
  return *v;
}

std::size_t vertex_of(const m::RoutingGraph& g, m::Id id) {
  if (auto v = g.vertex(id)) return *v;
  if (!g.map().lanelet(id)) throw std::invalid_argument("lanelet " + std::to_string(id) + " is not in the map");
  throw std::invalid_argument("lanelet " + std::to_string(id) + " is not passable for a " +
                              m::to_string(g.rules().participant()) + " under '" + g.rules().location() + "' rules");
}

const char* change_name(m::LaneChange c) {
  return c == m::LaneChange::kToLeft ? "left" : c == m::LaneChange::kToRight ? "right" : "none";
}

int info(const MapOptions& o, std::ostream& out) {
  auto map = load(o);
  const std::string loc = location(*map, o);
  m::TrafficRules rules(loc, m::participant_from_string(o.participant));
  m::RoutingGraph g(*map, rules);
  std::map<std::string, int> subtypes, kinds;
  int passable = 0;
  for (const auto& l : map->lanelets) {
    ++subtypes[l.subtype.empty() ? "(none)" : l.subtype];
    passable += rules.can_pass(*map, l);
  }
  const char* kind_names[] = {"traffic_light", "right_of_way", "speed_limit", "traffic_sign", "all_way_stop", "other"};
  for (const auto& r : map->regulatory) ++kinds[kind_names[static_cast<int>(r.kind)]];
  if (o.json) {
    json issues = json::array();
    for (const auto& i : map->issues)
      issues.push_back({{"severity", i.severity == m::MapIssue::Severity::kError ? "error" : "warning"},
                        {"element", i.element}, {"line", i.line}, {"message", i.message}});
    out << json{{"file", map->source}, {"projection", map->projection},
                {"origin", {{"lat", map->origin.latitude}, {"lon", map->origin.longitude}}},
                {"points", map->points.size()}, {"linestrings", map->linestrings.size()},
                {"lanelets", map->lanelets.size()}, {"lanelet_subtypes", subtypes}, {"areas", map->areas.size()},
                {"regulatory_elements", map->regulatory.size()}, {"regulatory_kinds", kinds},
                {"rules", loc}, {"participant", o.participant}, {"passable_lanelets", passable},
                {"routing_vertices", g.size()}, {"warnings", map->warnings()}, {"errors", map->errors()},
                {"issues", issues}}
               .dump(2)
        << "\n";
    return 0;
  }
  out << map->source << " (" << map->projection << ", origin " << std::setprecision(10) << map->origin.latitude << ", "
      << map->origin.longitude << ")\n"
      << "  points " << map->points.size() << ", linestrings " << map->linestrings.size() << ", lanelets "
      << map->lanelets.size() << ", areas " << map->areas.size() << ", regulatory elements " << map->regulatory.size()
      << "\n  lanelets:";
  for (const auto& [k, v] : subtypes) out << " " << k << " " << v;
  out << "\n  regulatory:";
  for (const auto& [k, v] : kinds) out << " " << k << " " << v;
  out << "\n  " << passable << " lanelets passable for a " << o.participant << " under '" << loc << "' rules, "
      << g.size() << " routing vertices\n  " << map->warnings() << " warnings, " << map->errors() << " errors\n";
  for (const auto& i : map->issues) out << i.str(map->source) << "\n";
  return 0;
}

std::optional<m::RoutePath> plan(const m::RoutingGraph& g, const std::vector<m::Id>& ids, bool lane_changes) {
  std::vector<std::size_t> via;
  for (std::size_t k = 1; k + 1 < ids.size(); ++k) via.push_back(vertex_of(g, ids[k]));
  return g.shortest_path(vertex_of(g, ids.front()), vertex_of(g, ids.back()), via, lane_changes);
}

m::RoutingCost cost_of(const MapOptions& o) {
  using K = m::RoutingCost::Kind;
  K kind = K::kDistance;
  if (o.cost == "travel_time" || o.cost == "time") kind = K::kTravelTime;  // "time": the former name
  else if (o.cost == "centerline") kind = K::kCenterline;
  else if (o.cost != "distance") throw std::invalid_argument("--cost must be distance, travel_time or centerline, not '" + o.cost + "'");
  m::RoutingCost c = m::RoutingCost::of(kind);  // Lanelet2's default lane-change penalty
  if (o.lane_change_cost >= 0) c.lane_change_penalty = o.lane_change_cost;
  return c;
}

const char* cost_name(m::RoutingCost::Kind k) {
  using K = m::RoutingCost::Kind;
  return k == K::kTravelTime ? "travel_time" : k == K::kCenterline ? "centerline" : "distance";
}

int route(const MapOptions& o, std::ostream& out) {
  if (o.args.size() < 3) throw std::invalid_argument("map route needs MAP FROM TO [VIA...]");
  std::vector<m::Id> ids{parse_id(o.args[1])};
  for (std::size_t k = 3; k < o.args.size(); ++k) ids.push_back(parse_id(o.args[k]));  // via
  ids.push_back(parse_id(o.args[2]));
  auto map = load(o);
  m::TrafficRules rules(location(*map, o), m::participant_from_string(o.participant));
  const m::RoutingCost cost = cost_of(o);
  m::RoutingGraph g(*map, rules, cost);
  auto r = plan(g, ids, !o.no_lane_changes);
  if (!r) {
    const std::string why = "no route from " + o.args[1] + " to " + o.args[2] +
                            (ids.size() > 2 ? " through the via points" : "") +
                            (o.no_lane_changes ? " without lane changes" : "");
    if (o.json) out << json{{"route_found", false}, {"reason", why}}.dump(2) << "\n";
    else out << why << "\n";
    return 1;
  }
  if (o.json) {
    json steps = json::array();
    for (const auto& s : r->steps)
      steps.push_back({{"lanelet", map->lanelets[s.vertex.lanelet].id}, {"inverted", s.vertex.inverted},
                       {"length", map->lanelets[s.vertex.lanelet].length}, {"lane_change_to_next", change_name(s.change_to_next)}});
    out << json{{"route_found", true}, {"lanelets", steps}, {"length_m", r->length}, {"cost", r->cost},
                {"cost_kind", cost_name(cost.kind)}, {"lane_changes", r->lane_changes()}}
               .dump(2)
        << "\n";
    return 0;
  }
  out << "route " << o.args[1] << " -> " << o.args[2] << ": " << r->steps.size() << " lanelets, " << std::fixed
      << std::setprecision(3) << r->length << " m, " << r->lane_changes() << " lane change(s), cost " << r->cost << "\n";
  for (const auto& s : r->steps) {
    out << "  " << map->lanelets[s.vertex.lanelet].id << (s.vertex.inverted ? " (inverted)" : "");
    if (s.change_to_next != m::LaneChange::kNone) out << "  -> lane change " << change_name(s.change_to_next);
    out << "\n";
  }
  return 0;
}

// ------------------------------------------------------------------ SVG
struct Svg {
  double x0, y0, scale;
  std::ostringstream body;
  std::string pt(const msgs::Point2& p) const {
    std::ostringstream s;
    s << std::fixed << std::setprecision(2) << (p.x - x0) * scale << "," << (y0 - p.y) * scale;
    return s.str();
  }
  void polyline(const std::vector<msgs::Point2>& pts, const std::string& style, bool closed = false) {
    body << (closed ? "<polygon points='" : "<polyline points='");
    for (const auto& p : pts) body << pt(p) << " ";
    body << "' style='" << style << "'/>\n";
  }
};

int render(const MapOptions& o, std::ostream& out) {
  if (o.output.empty()) throw std::invalid_argument("map render needs -o OUT.svg");
  auto map = load(o);
  m::TrafficRules rules(location(*map, o), m::participant_from_string(o.participant));
  m::RoutingGraph g(*map, rules, cost_of(o));
  double minx = INFINITY, miny = INFINITY, maxx = -INFINITY, maxy = -INFINITY;
  for (const auto& l : map->lanelets)
    for (const auto& ref : {l.left, l.right})
      for (const auto& p : map->polyline(ref)) {
        minx = std::min(minx, p.x), maxx = std::max(maxx, p.x);
        miny = std::min(miny, p.y), maxy = std::max(maxy, p.y);
      }
  if (!std::isfinite(minx)) minx = miny = 0, maxx = maxy = 1;
  const double margin = 10, width = 1600;
  Svg svg{minx - margin, maxy + margin, width / std::max(1.0, maxx - minx + 2 * margin), {}};
  const double height = (maxy - miny + 2 * margin) * svg.scale;
  // Areas, then lanelets, then markings.
  for (const auto& a : map->areas)
    svg.polyline(a.outer_polygon, a.subtype == "parking" ? "fill:#9cc3e6;stroke:#5b8db8;stroke-width:1"
                                                        : "fill:#d9e8c8;stroke:none", true);
  for (const auto& l : map->lanelets) {
    const auto ring = map->polygon(l.left, l.right);
    const std::string fill = l.subtype == "crosswalk" ? "#f2f2f2" : l.subtype == "road" || l.subtype == "highway" ? "#8a8f96"
                             : l.subtype == "bicycle_lane" ? "#b0665a" : "#b9b2a3";
    svg.polyline(ring, "fill:" + fill + ";stroke:none", true);
  }
  std::optional<m::RoutePath> route;
  if (!o.route.empty()) {
    std::vector<m::Id> ids;
    std::stringstream ss(o.route);
    std::string item;
    while (std::getline(ss, item, ',')) ids.push_back(parse_id(item));
    if (ids.size() < 2) throw std::invalid_argument("--route needs FROM,TO (and optional via ids in between)");
    route = plan(g, ids, !o.no_lane_changes);
    if (!route) throw std::invalid_argument("no route along " + o.route);
    auto area = m::driving_area(g, *route);
    svg.polyline(area.polygon, "fill:#3cb371;fill-opacity:0.35;stroke:#2e8b57;stroke-width:2", true);
    for (const auto& s : route->steps) {
      auto c = map->lanelets[s.vertex.lanelet].centerline;
      if (s.vertex.inverted) std::reverse(c.begin(), c.end());
      svg.polyline(c, "fill:none;stroke:#1f5fd1;stroke-width:3");
      if (s.change_to_next != m::LaneChange::kNone && !c.empty())
        svg.body << "<circle cx='" << (c.back().x - svg.x0) * svg.scale << "' cy='" << (svg.y0 - c.back().y) * svg.scale
                 << "' r='5' style='fill:#ffb000'/>\n";
    }
  }
  for (const auto& ls : map->linestrings) {
    std::vector<msgs::Point2> pts;
    for (m::Index p : ls.points) pts.push_back({map->points[p].x, map->points[p].y});
    std::string style;
    if (ls.type == "line_thin" || ls.type == "line_thick") {
      style = std::string("fill:none;stroke:white;stroke-width:") + (ls.type == "line_thick" ? "2.5" : "1.5");
      if (ls.subtype == "dashed") style += ";stroke-dasharray:8,8";
    } else if (ls.type == "stop_line") {
      style = "fill:none;stroke:#ffffff;stroke-width:5";
    } else if (ls.type == "curbstone" || ls.type == "road_border") {
      style = "fill:none;stroke:#333;stroke-width:1.5";
    } else if (ls.type == "virtual") {
      style = "fill:none;stroke:#c8c8c8;stroke-width:0.6;stroke-dasharray:2,4";
    } else if (ls.type == "pedestrian_marking" || ls.type == "zebra_marking") {
      style = "fill:none;stroke:#fff;stroke-width:2";
    } else if (ls.type == "traffic_light") {
      svg.body << "<circle cx='" << (pts[0].x - svg.x0) * svg.scale << "' cy='" << (svg.y0 - pts[0].y) * svg.scale
               << "' r='4' style='fill:#e0301e;stroke:#000'/>\n";
      continue;
    } else {
      continue;
    }
    svg.polyline(pts, style);
  }
  std::ofstream f(o.output);
  if (!f) throw std::invalid_argument("cannot write " + o.output);
  f << "<svg xmlns='http://www.w3.org/2000/svg' width='" << width << "' height='" << height << "' viewBox='0 0 " << width
    << " " << height << "'>\n<rect width='100%' height='100%' fill='#eef0e6'/>\n"
    << svg.body.str() << "<text x='10' y='20' font-family='sans-serif' font-size='14'>" << map->source
    << (route ? " — route " + o.route : "") << "</text>\n</svg>\n";
  out << "wrote " << o.output << " (" << map->lanelets.size() << " lanelets" << (route ? ", route and driving area" : "")
      << ")\n";
  return 0;
}

}  // namespace

int cmd_map(const std::string& sub, const MapOptions& o, std::ostream& out, std::ostream& err) {
  try {
    if (o.args.empty()) throw std::invalid_argument("missing MAP");
    if (sub == "info") return info(o, out);
    if (sub == "route") return route(o, out);
    if (sub == "render") return render(o, out);
    err << "error: unknown map command '" << sub << "'\n" << kMapUsage;
    return 2;
  } catch (const std::exception& e) {
    err << "error: " << e.what() << "\n";
    if (o.json) out << json{{"ok", false}, {"error", e.what()}}.dump(2) << "\n";
    return 2;
  }
}

int map_main(int argc, char** argv, std::ostream& out, std::ostream& err) {
  if (argc < 3) {
    err << kMapUsage;
    return 2;
  }
  MapOptions o;
  try {
    for (int i = 3; i < argc; ++i) {
      const std::string a = argv[i];
      auto value = [&]() -> std::string {
        if (i + 1 >= argc) throw std::invalid_argument(a + " needs a value");
        return argv[++i];
      };
      if (a == "--json") o.json = true;
      else if (a == "--origin") o.origin = value();
      else if (a == "--rules") o.rules = value();
      else if (a == "--participant") o.participant = value();
      else if (a == "--cost") o.cost = value();
      else if (a == "--lane-change-cost") o.lane_change_cost = parse_number(a, value(), 0, 1e6);
      else if (a == "--no-lane-changes") o.no_lane_changes = true;
      else if (a == "-o" || a == "--output") o.output = value();
      else if (a == "--route") o.route = value();
      else if (a.rfind("--", 0) == 0) throw std::invalid_argument("unknown option " + a);
      else o.args.push_back(a);
    }
  } catch (const std::exception& e) {
    err << "error: " << e.what() << "\n" << kMapUsage;
    return 2;
  }
  return cmd_map(argv[2], o, out, err);
}

}  // namespace onestack::cli
