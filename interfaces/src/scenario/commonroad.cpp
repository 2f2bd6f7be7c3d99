// CommonRoad import (docs/commonroad.md). The reference for the format:
// shared/reference/commonroad_format.md (schemas and readers of commonroad-io).
#include "onestack/scenario/commonroad.hpp"

#include <algorithm>
#include <array>
#include <tuple>
#include <cerrno>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include <pugixml.hpp>

#include "onestack/runtime/error.hpp"

namespace onestack::scenario {

namespace rt = onestack::runtime;

namespace {

struct Pt {
  double x = 0, y = 0;
};

std::string num(double v, int prec = 3) {
  std::ostringstream os;
  os << std::fixed << std::setprecision(prec) << v;
  std::string s = os.str();
  while (s.find('.') != std::string::npos && (s.back() == '0' || s.back() == '.')) {
    const bool dot = s.back() == '.';
    s.pop_back();
    if (dot) break;
  }
  return s == "-0" ? "0" : s;
}

std::string lower(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string yaml_quote(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\';
    o += (static_cast<unsigned char>(c) < 0x20) ? ' ' : c;
  }
  return o + "\"";
}

class Importer {
 public:
  Importer(const std::string& text, std::string file) : text_(text), file_(std::move(file)) {}

  CommonRoadImport run(const std::string& map_file) {
    const auto res = doc_.load_buffer(text_.data(), text_.size(), pugi::parse_default, pugi::encoding_utf8);
    if (!res) throw rt::ConfigError({file_, static_cast<int>(line_of(res.offset)), 0}, std::string("XML error: ") + res.description());
    const pugi::xml_node root = doc_.child("commonRoad");
    if (!root) throw rt::ConfigError({file_, 1, 0}, "not a CommonRoad file (no <commonRoad> root element)");
    out_.version = root.attribute("commonRoadVersion").value();
    if (out_.version != "2018b" && out_.version != "2020a")
      fail(root, "commonRoadVersion '" + out_.version + "' is not one of 2018b, 2020a");
    out_.name = root.attribute("benchmarkID").value();
    if (out_.name.empty()) fail(root, "the root has no benchmarkID");
    const auto dt_attr = root.attribute("timeStepSize");
    if (!dt_attr) fail(root, "the root has no timeStepSize");
    out_.dt = number(root, dt_attr.value(), "timeStepSize");
    if (!(out_.dt > 0) || out_.dt > 10) fail(root, "timeStepSize " + std::string(dt_attr.value()) + " is not in (0, 10] s");
    country_rules(root);
    // Pass 1: ids and lanelets; pass 2: everything that refers to them.
    for (auto n : root.children()) {
      const std::string k = n.name();
      if (k == "lanelet") read_lanelet(n);
    }
    if (lanelets_.empty()) fail(root, "the file has no lanelet");
    for (auto n : root.children()) {
      const std::string k = n.name();
      if (k == "lanelet" || k == "planningProblem") continue;
      if (k == "trafficSign") read_sign(n);
      else if (k == "trafficLight") read_light(n);
      else if (k == "obstacle" && out_.version == "2018b") {
        const std::string role = child_text(n, "role");
        if (role != "static" && role != "dynamic") fail(n, "obstacle role '" + role + "' is not one of static, dynamic");
        read_obstacle(n, role == "static");
      }
      else if (k == "staticObstacle" && out_.version == "2020a") read_obstacle(n, true);
      else if (k == "dynamicObstacle" && out_.version == "2020a") read_obstacle(n, false);
      else if (k == "environmentObstacle") read_environment(n);
      else if (k == "location") warn(n, "location (geo reference) not imported: the map uses the file's local coordinates");
      else if (k == "scenarioTags") continue;
      else if (k == "intersection") warn(n, "intersection " + std::string(n.attribute("id").value()) + " not imported (right of way among its incomings)");
      else if (k == "phantomObstacle") warn(n, "phantomObstacle " + std::string(n.attribute("id").value()) + " not imported (occupancy only)");
      else if (n.type() == pugi::node_element) warn(n, "element <" + k + "> not imported");
    }
    apply_signs_and_lights();
    pugi::xml_node pp;
    int problems = 0;
    for (auto n : root.children("planningProblem")) {
      if (!pp) pp = n;
      ++problems;
    }
    if (!pp) fail(root, "the file has no planningProblem");
    if (problems > 1) warn(pp, std::to_string(problems) + " planning problems: the first (id " + pp.attribute("id").value() + ") is the ego's");
    read_planning_problem(pp);
    out_.osm = write_osm();
    out_.scenario_yaml = write_scenario(map_file);
    return std::move(out_);
  }

 private:
  struct Lanelet {
    long long id = 0;
    std::size_t line = 0;
    std::vector<Pt> left, right;
    std::string left_marking, right_marking;
    std::string subtype = "road", location = "urban";
    bool one_way = true;
    double speed_mps = 0;  // 0: none
    std::vector<long long> sign_refs, light_refs;
    std::optional<std::pair<Pt, Pt>> stop_line;
  };
  struct Light {
    long long id = 0;
    std::vector<std::pair<std::string, double>> phases;  // state, duration s
    double offset_s = 0;
    std::optional<Pt> position;
  };
  struct Obstacle {
    std::string id, type, cls;
    bool dynamic = false;
    double length = 0, width = 0, height = 1.5;
    std::vector<std::array<double, 5>> states;  // t, x, y, yaw, v
  };
  struct Goal {
    std::vector<std::vector<Pt>> polygons;
    bool has_time = false, has_v = false, has_o = false;
    double t0 = 0, t1 = 0, v0 = 0, v1 = 0, o0 = 0, o1 = 0;
  };

  std::size_t line_of(std::ptrdiff_t off) const {
    if (off < 0) return 0;
    return 1 + static_cast<std::size_t>(std::count(text_.begin(), text_.begin() + std::min<std::ptrdiff_t>(off, text_.size()), '\n'));
  }
  std::size_t line_of(const pugi::xml_node& n) const { return line_of(n.offset_debug()); }
  [[noreturn]] void fail(const pugi::xml_node& n, const std::string& m) const { throw rt::ConfigError({file_, static_cast<int>(line_of(n)), 0}, m); }
  void warn(const pugi::xml_node& n, const std::string& m) { out_.warnings.push_back(file_ + ":" + std::to_string(line_of(n)) + ": " + m); }

  static std::string trim(const char* s) {
    std::string t(s);
    t.erase(0, t.find_first_not_of(" \t\r\n"));
    t.erase(t.find_last_not_of(" \t\r\n") + 1);
    return t;
  }
  double number(const pugi::xml_node& where, const char* s, const std::string& what) const {
    const std::string t = trim(s);
    char* end = nullptr;
    const double v = std::strtod(t.c_str(), &end);
    if (t.empty() || *end != '\0' || !std::isfinite(v)) fail(where, what + ": '" + std::string(s) + "' is not a number");
    return v;
  }
  static const char* child_text(const pugi::xml_node& n, const char* name) { return n.child(name).text().get(); }
  // An id or a ref: a whole number in 64 bits (2018b allows negative ones).
  long long integer(const pugi::xml_node& where, const char* s, const std::string& what) const {
    const std::string t = trim(s);
    errno = 0;
    char* end = nullptr;
    const long long v = std::strtoll(t.c_str(), &end, 10);
    if (t.empty() || *end != '\0' || errno == ERANGE) fail(where, what + ": '" + std::string(s) + "' is not a whole number");
    return v;
  }
  // CommonRoad's ids share one namespace over the whole document.
  long long unique_id(const pugi::xml_node& n, const std::string& what) {
    const auto a = n.attribute("id");
    if (!a) fail(n, std::string("<") + n.name() + "> has no id");
    const long long id = integer(n, a.value(), what);
    if (!ids_.insert(id).second) fail(n, "id " + std::to_string(id) + " is used twice");
    return id;
  }
  double child_number(const pugi::xml_node& n, const char* name) const {
    const auto c = n.child(name);
    if (!c) fail(n, std::string("<") + n.name() + "> has no <" + name + ">");
    return number(c, c.text().get(), name);
  }
  long long ref(const pugi::xml_node& n) const {
    const auto a = n.attribute("ref");
    if (!a) fail(n, std::string("<") + n.name() + "> has no ref");
    return integer(n, a.value(), "ref");
  }
  Pt point(const pugi::xml_node& n) const {
    if (!n.child("x") || !n.child("y")) fail(n, "a point needs <x> and <y>");
    const Pt p{child_number(n, "x"), child_number(n, "y")};  // z, when given, is dropped (2D map)
    if (std::abs(p.x) > 1e6 || std::abs(p.y) > 1e6) fail(n, "a point beyond 1000 km from the origin");
    return p;
  }
  // An exact value or an interval (its midpoint, with a warning).
  double value(const pugi::xml_node& n, const std::string& what) {
    if (const auto e = n.child("exact")) return number(e, e.text().get(), what);
    if (n.child("intervalStart") && n.child("intervalEnd")) {
      const double a = child_number(n, "intervalStart"), b = child_number(n, "intervalEnd");
      warn(n, what + " given as an interval [" + num(a) + ", " + num(b) + "]: its midpoint is used");
      return (a + b) / 2;
    }
    fail(n, what + " needs <exact> or <intervalStart>/<intervalEnd>");
  }
  std::pair<double, double> interval(const pugi::xml_node& n, const std::string& what) {
    if (const auto e = n.child("exact")) {
      const double v = number(e, e.text().get(), what);
      return {v, v};
    }
    if (n.child("intervalStart") && n.child("intervalEnd")) {
      const double a = child_number(n, "intervalStart"), b = child_number(n, "intervalEnd");
      if (b < a) fail(n, what + ": intervalEnd below intervalStart");
      return {a, b};
    }
    fail(n, what + " needs <exact> or <intervalStart>/<intervalEnd>");
  }

  void country_rules(const pugi::xml_node& root) {
    std::string id = out_.name;
    if (id.rfind("C-", 0) == 0) id = id.substr(2);
    country_ = id.substr(0, 3);
    if (country_ == "GBR" || country_ == "IRL" || country_ == "AUS" || country_ == "NZL" || country_ == "IND" || country_ == "ZAF")
      rules_ = "gb";
    else if (country_ == "JPN")
      rules_ = "jp";
    else
      rules_ = "de";
    if (country_ != "DEU" && country_ != "ZAM" && country_ != "GBR" && country_ != "JPN")
      warn(root, "country '" + country_ + "': traffic rules of '" + rules_ + "' are used (" +
                     (rules_ == "de" ? "right-hand" : "left-hand") + " traffic)");
  }

  void read_bound(const pugi::xml_node& b, std::vector<Pt>& pts, std::string& marking) {
    for (auto p : b.children("point")) pts.push_back(point(p));
    if (pts.size() < 2) fail(b, std::string("<") + b.name() + "> needs at least 2 points");
    marking = b.child("lineMarking").text().get();
  }

  void read_lanelet(const pugi::xml_node& n) {
    Lanelet l;
    l.id = unique_id(n, "lanelet id");
    l.line = line_of(n);
    const auto lb = n.child("leftBound"), rb = n.child("rightBound");
    if (!lb || !rb) fail(n, "lanelet " + std::to_string(l.id) + " needs a leftBound and a rightBound");
    read_bound(lb, l.left, l.left_marking);
    read_bound(rb, l.right, l.right_marking);
    if (l.left.size() != l.right.size())
      // Kept as they are: a bound may be shared with a neighbour, and the map builds the
      // centreline from bounds of any point counts (as Lanelet2 does).
      warn(n, "lanelet " + std::to_string(l.id) + ": bounds with " + std::to_string(l.left.size()) + " and " +
                  std::to_string(l.right.size()) + " points (CommonRoad asks for equal counts): kept as they are");
    if (const auto sl = n.child("speedLimit")) {  // 2018b
      l.speed_mps = number(sl, sl.text().get(), "speedLimit");
      if (!(l.speed_mps > 0)) fail(sl, "speedLimit must be positive");
    }
    for (auto t : n.children("laneletType")) {
      const std::string v = t.text().get();
      if (v == "crosswalk") l.subtype = "crosswalk";
      else if (v == "sidewalk") l.subtype = "walkway";
      else if (v == "busLane" || v == "busStop") l.subtype = "bus_lane";
      else if (v == "bicycleLane") l.subtype = "bicycle_lane";
      else if (v == "highway" || v == "interstate") l.subtype = "highway", l.location = "nonurban";
      else if (v == "country") l.location = "nonurban";
      else if (v == "urban" || v == "mainCarriageWay" || v == "accessRamp" || v == "exitRamp" || v == "unknown") {
      } else if (v == "shoulder" || v == "driveWay") {
        warn(t, "laneletType '" + v + "' imported as a road lanelet");
      } else {
        warn(t, "laneletType '" + v + "' unknown: imported as a road lanelet");
      }
    }
    for (auto u : n.children("userBidirectional")) {
      const std::string v = u.text().get();
      if (v == "vehicle" || v == "car") l.one_way = false;
    }
    for (auto r : n.children("trafficSignRef")) l.sign_refs.push_back(ref(r));
    for (auto r : n.children("trafficLightRef")) l.light_refs.push_back(ref(r));
    if (const auto st = n.child("stopLine")) {
      std::vector<Pt> pts;
      for (auto p : st.children("point")) pts.push_back(point(p));
      if (pts.size() == 2) l.stop_line = std::make_pair(pts[0], pts[1]);
      else l.stop_line = std::make_pair(l.left.back(), l.right.back());  // none given: the lanelet's end
      for (auto r : st.children("trafficLightRef")) l.light_refs.push_back(ref(r));
      for (auto r : st.children("trafficSignRef")) l.sign_refs.push_back(ref(r));
    }
    for (auto s : n.children("successor")) successors_.push_back({l.id, ref(s), line_of(s)});
    for (const char* side : {"adjacentLeft", "adjacentRight"})
      if (const auto a = n.child(side)) {
        const std::string dir = a.attribute("drivingDir").value();
        if (dir != "same" && dir != "opposite") fail(a, std::string(side) + " drivingDir '" + dir + "' is not one of same, opposite");
      }
    lanelets_.push_back(std::move(l));
  }

  void read_sign(const pugi::xml_node& n) {
    const long long id = unique_id(n, "trafficSign id");
    for (auto e : n.children("trafficSignElement")) {
      std::string sid;
      for (auto c : e.children())
        if (lower(c.name()) == "trafficsignid") sid = c.text().get();
      const bool max_speed = sid == "274" || sid == "R2-1" || sid == "274.1";
      if (max_speed) {
        const auto v = e.child("additionalValue");
        if (!v) fail(e, "speed-limit sign " + std::to_string(id) + " has no additionalValue");
        const double mps = number(v, v.text().get(), "speed limit");
        if (!(mps > 0)) fail(v, "speed limit must be positive");
        speed_signs_[id] = mps;
      } else {
        warn(e, "traffic sign " + std::to_string(id) + " (" + country_ + " " + sid + ") not interpreted");
      }
    }
  }

  void read_light(const pugi::xml_node& n) {
    Light l;
    l.id = unique_id(n, "trafficLight id");
    const auto cycle = n.child("cycle");
    if (!cycle) fail(n, "trafficLight " + std::to_string(l.id) + " has no cycle");
    for (auto e : cycle.children("cycleElement")) {
      const double d = child_number(e, "duration") * out_.dt;
      const std::string c = child_text(e, "color");
      std::string st;
      if (c == "red") st = "red";
      else if (c == "green") st = "green";
      else if (c == "yellow") st = "amber";
      else if (c == "redYellow") st = "red_amber";
      else if (c == "inactive") st = "green", warn(e, "light " + std::to_string(l.id) + ": 'inactive' phase read as no signal (green)");
      else fail(e, "light colour '" + c + "' is not one of red, redYellow, green, yellow, inactive");
      if (!(d > 0)) fail(e, "a cycle element needs a positive duration");
      if (d > 3600) fail(e, "a cycle element longer than an hour");
      l.phases.push_back({st, d});
    }
    if (l.phases.empty()) fail(cycle, "trafficLight " + std::to_string(l.id) + " has an empty cycle");
    if (const auto off = cycle.child("timeOffset")) l.offset_s = number(off, off.text().get(), "timeOffset") * out_.dt;
    if (std::abs(l.offset_s) > 3600) fail(cycle, "light " + std::to_string(l.id) + ": timeOffset beyond an hour");
    for (auto& ph : l.phases)
      if (ph.second < 0.1) {
        warn(cycle, "light " + std::to_string(l.id) + ": a phase shorter than 0.1 s is simulated as 0.1 s");
        ph.second = 0.1;
      }
    if (const auto p = n.child("position")) {
      if (const auto pt = p.child("point")) l.position = point(pt);
    }
    if (const auto dir = n.child("direction"); dir && std::string(dir.text().get()) != "all")
      warn(dir, "light " + std::to_string(l.id) + ": direction '" + dir.text().get() + "' not imported (applies to every direction)");
    if (const auto act = n.child("active"); act && std::string(act.text().get()) == "false")
      warn(act, "light " + std::to_string(l.id) + " is inactive: imported as always green"), l.phases = {{"green", 1.0}};
    lights_[l.id] = l;
  }

  // A shape as polygons in the world (rectangles and circles about their centre, rotated by
  // their own orientation, then by `yaw` and moved to `at`).
  std::vector<std::vector<Pt>> shape(const pugi::xml_node& s, Pt at, double yaw, double* length = nullptr, double* width = nullptr) {
    std::vector<std::vector<Pt>> out;
    auto place = [&](double lx, double ly) {
      return Pt{at.x + lx * std::cos(yaw) - ly * std::sin(yaw), at.y + lx * std::sin(yaw) + ly * std::cos(yaw)};
    };
    for (auto p : s.children()) {
      const std::string k = p.name();
      Pt c{0, 0};
      if (const auto cn = p.child("center")) c = point(cn);
      if (k == "rectangle") {
        const double l = child_number(p, "length"), w = child_number(p, "width");
        if (!(l > 0) || !(w > 0)) fail(p, "a rectangle needs a positive length and width");
        if (l > 1e4 || w > 1e4) fail(p, "a rectangle longer or wider than 10 km");
        const double o = p.child("orientation") ? child_number(p, "orientation") : 0;
        if (length && (o != 0 || c.x != 0 || c.y != 0))
          warn(p, "the rectangle's own orientation / centre is not carried to the simulated box (it is centred on the state)");
        if (length) *length = std::max(*length, l), *width = std::max(*width, w);
        std::vector<Pt> poly;
        for (auto [a, b] : {std::pair{0.5, 0.5}, {-0.5, 0.5}, {-0.5, -0.5}, {0.5, -0.5}}) {
          const double lx = a * l, ly = b * w;
          poly.push_back(place(c.x + lx * std::cos(o) - ly * std::sin(o), c.y + lx * std::sin(o) + ly * std::cos(o)));
        }
        out.push_back(poly);
      } else if (k == "circle") {
        const double r = child_number(p, "radius");
        if (!(r > 0)) fail(p, "a circle needs a positive radius");
        if (r > 1e4) fail(p, "a circle wider than 10 km");
        if (length) *length = std::max(*length, 2 * r), *width = std::max(*width, 2 * r);
        std::vector<Pt> poly;
        for (int i = 0; i < 16; ++i) poly.push_back(place(c.x + r * std::cos(i * M_PI / 8), c.y + r * std::sin(i * M_PI / 8)));
        out.push_back(poly);
      } else if (k == "polygon") {
        std::vector<Pt> poly;
        for (auto pt : p.children("point")) {
          const Pt q = point(pt);
          poly.push_back(place(q.x, q.y));
        }
        if (poly.size() < 3) fail(p, "a polygon needs at least 3 points");
        if (length) {
          double minx = INFINITY, maxx = -INFINITY, miny = INFINITY, maxy = -INFINITY;
          for (auto pt : p.children("point")) {
            const Pt q = point(pt);
            minx = std::min(minx, q.x), maxx = std::max(maxx, q.x), miny = std::min(miny, q.y), maxy = std::max(maxy, q.y);
          }
          *length = std::max(*length, maxx - minx), *width = std::max(*width, maxy - miny);
          warn(p, "polygon shape: the obstacle is simulated as its bounding box");
        }
        out.push_back(poly);
      } else if (p.type() == pugi::node_element) {
        warn(p, "shape <" + k + "> not imported");
      }
    }
    if (out.empty()) fail(s, "the shape has no rectangle, circle or polygon");
    return out;
  }

  // A state's position: a point, or (for obstacles) the centre of a shape.
  Pt position(const pugi::xml_node& st, const std::string& what) {
    const auto pos = st.child("position");
    if (!pos) fail(st, what + " has no position");
    if (const auto p = pos.child("point")) return point(p);
    if (pos.child("lanelet")) fail(pos, what + ": a position given as lanelets is not supported for a state");
    const auto polys = shape(pos, {0, 0}, 0);
    double x = 0, y = 0;
    std::size_t k = 0;
    for (const auto& poly : polys)
      for (const auto& p : poly) x += p.x, y += p.y, ++k;
    warn(pos, what + ": position given as an area: its centre is used");
    return {x / k, y / k};
  }

  std::array<double, 5> state(const pugi::xml_node& st, const std::string& what, bool initial, int* missing = nullptr) {
    if (missing) *missing = (st.child("velocity") ? 0 : 1) | (st.child("orientation") ? 0 : 2);
    const auto tn = st.child("time");
    if (!tn) fail(st, what + " has no time");
    const double step = value(tn, what + " time");
    if (initial && step != 0) warn(tn, what + ": initial time " + num(step) + " (CommonRoad expects 0)");
    const Pt p = position(st, what);
    const double yaw = st.child("orientation") ? value(st.child("orientation"), what + " orientation") : 0;
    const double v = st.child("velocity") ? value(st.child("velocity"), what + " velocity") : 0;
    if (std::abs(v) > 100) fail(st, what + ": velocity " + num(v) + " m/s is beyond 100 m/s");
    if (step < 0 || step * out_.dt > 3600) fail(tn, what + ": time step " + num(step) + " is outside the first hour");
    return {step * out_.dt, p.x, p.y, std::atan2(std::sin(yaw), std::cos(yaw)), v};
  }

  void read_obstacle(const pugi::xml_node& n, bool is_static) {
    Obstacle o;
    o.id = "cr" + std::to_string(unique_id(n, "obstacle id"));
    o.type = child_text(n, "type");
    o.dynamic = !is_static;
    const auto sh = n.child("shape");
    const auto init = n.child("initialState");
    if (!sh || !init) fail(n, "obstacle " + o.id.substr(2) + " needs a shape and an initialState");
    std::vector<int> missing(1, 0);
    o.states.push_back(state(init, "obstacle " + o.id.substr(2), true, &missing[0]));
    shape(sh, {0, 0}, 0, &o.length, &o.width);
    static const std::set<std::string> kVehicle = {"car", "taxi", "priorityVehicle", "truck", "bus", "motorcycle"};
    if (o.type == "truck" || o.type == "bus") o.cls = o.type, o.height = 3.2;
    else if (o.type == "motorcycle") o.cls = "motorcycle", o.height = 1.4;
    else if (o.type == "bicycle") o.cls = "bicycle", o.height = 1.7;
    else if (o.type == "pedestrian") o.cls = "pedestrian", o.height = 1.8;
    else if (kVehicle.count(o.type) || o.type == "parkedVehicle") o.cls = "car";
    else if (o.type == "constructionZone" || o.type == "roadBoundary" || o.type == "unknown") o.cls = "unknown", o.height = 1.0;
    else if (o.type == "train") o.cls = "unknown", o.height = 3.5, warn(n, "obstacle " + o.id.substr(2) + ": type train simulated as an unknown mover");
    else warn(n, "obstacle " + o.id.substr(2) + ": type '" + o.type + "' unknown, simulated as unknown"), o.cls = "unknown";
    if (o.length > 30 || o.width > 5) {
      warn(n, "obstacle " + o.id.substr(2) + ": " + num(o.length, 1) + " x " + num(o.width, 1) +
                  " m is beyond the simulator's actor size (30 x 5 m): not imported");
      return;
    }
    if (!is_static) {
      if (const auto tr = n.child("trajectory")) {
        for (auto st : tr.children("state")) {
          missing.push_back(0);
          o.states.push_back(state(st, "obstacle " + o.id.substr(2), false, &missing.back()));
        }
      } else if (n.child("occupancySet")) {
        warn(n, "obstacle " + o.id.substr(2) + ": an occupancySet prediction is not imported (obstacle skipped)");
        return;
      } else {
        warn(n, "obstacle " + o.id.substr(2) + ": no trajectory, replayed at its initial state only");
      }
      for (std::size_t i = 1; i < o.states.size(); ++i)
        if (o.states[i][0] <= o.states[i - 1][0]) fail(n, "obstacle " + o.id.substr(2) + ": trajectory times must increase");
      // States without velocity or orientation: from the motion to the neighbouring state
      // (a mover left at 0 m/s would count as a stopped track).
      bool derived = false;
      for (std::size_t i = 0; i < o.states.size() && o.states.size() > 1; ++i) {
        if (!missing[i]) continue;
        const std::size_t a = i + 1 < o.states.size() ? i : i - 1, b = a + 1;
        const double dx = o.states[b][1] - o.states[a][1], dy = o.states[b][2] - o.states[a][2], dt = o.states[b][0] - o.states[a][0];
        if (missing[i] & 1) o.states[i][4] = std::hypot(dx, dy) / dt;
        if ((missing[i] & 2) && std::hypot(dx, dy) > 1e-6) o.states[i][3] = std::atan2(dy, dx);
        derived = true;
      }
      if (derived) warn(n, "obstacle " + o.id.substr(2) + ": velocity or orientation missing in states, taken from the motion between them");
      if (n.child("signalSeries") || n.child("initialSignalState"))
        warn(n, "obstacle " + o.id.substr(2) + ": signal states (indicators, brake lights) not imported");
    }
    obstacles_.push_back(std::move(o));
  }

  void read_environment(const pugi::xml_node& n) {
    unique_id(n, "environmentObstacle id");
    const std::string type = child_text(n, "type");
    const auto sh = n.child("shape");
    if (!sh) fail(n, "environmentObstacle needs a shape");
    if (type == "building" || type == "pillar") {
      for (auto& poly : shape(sh, {0, 0}, 0)) buildings_.push_back(poly);
    } else {
      warn(n, "environmentObstacle type '" + type + "' not imported");
    }
  }

  void apply_signs_and_lights() {
    for (auto& l : lanelets_) {
      for (auto s : l.sign_refs)
        if (auto it = speed_signs_.find(s); it != speed_signs_.end()) l.speed_mps = it->second;
    }
    for (const auto& l : lanelets_)
      for (auto r : l.light_refs)
        if (!lights_.count(r)) out_.warnings.push_back(file_ + ":" + std::to_string(l.line) + ": lanelet " + std::to_string(l.id) +
                                                        " refers to traffic light " + std::to_string(r) + ", which the file does not have");
  }

  void read_planning_problem(const pugi::xml_node& pp) {
    const auto init = pp.child("initialState");
    if (!init) fail(pp, "the planning problem has no initialState");
    ego_ = state(init, "the planning problem's initialState", true);
    if (ego_[4] > 50) fail(init, "the ego's initial velocity " + num(ego_[4]) + " m/s is beyond 50 m/s");
    for (auto g : pp.children("goalState")) {
      Goal goal;
      if (!g.child("time")) fail(g, "a goalState needs a time interval");
      if (const auto t = g.child("time")) {
        auto [a, b] = interval(t, "goal time");
        if (a < 0) fail(t, "goal time interval starts before 0");
        goal.has_time = true, goal.t0 = a * out_.dt, goal.t1 = b * out_.dt;
      }
      if (const auto v = g.child("velocity")) {
        auto [a, b] = interval(v, "goal velocity");
        if (a < -100 || b > 100) fail(v, "goal velocity interval beyond +-100 m/s");
        goal.has_v = true, goal.v0 = a, goal.v1 = b;
      }
      if (const auto o = g.child("orientation")) {
        auto [a, b] = interval(o, "goal orientation");
        // Shifted so that it starts in [-pi, pi); an interval of 2 pi or more holds every heading.
        const double w = std::min(b - a, 2 * M_PI);
        a = std::atan2(std::sin(a), std::cos(a));
        if (a >= M_PI) a -= 2 * M_PI;
        goal.has_o = true, goal.o0 = a, goal.o1 = a + w;
      }
      if (goal.has_time && goal.t1 > 3600) fail(g, "goal time interval beyond the first hour");
      if (const auto pos = g.child("position")) {
        if (pos.child("point")) fail(pos, "a goal position must be an area (shapes or lanelets), not a point");
        for (auto lr : pos.children("lanelet")) {
          const long long id = ref(lr);
          auto it = std::find_if(lanelets_.begin(), lanelets_.end(), [&](const Lanelet& l) { return l.id == id; });
          if (it == lanelets_.end()) fail(lr, "goal lanelet " + std::to_string(id) + " is not in the file");
          std::vector<Pt> poly = it->right;
          for (auto p = it->left.rbegin(); p != it->left.rend(); ++p) poly.push_back(*p);
          goal.polygons.push_back(poly);
        }
        if (pos.child("rectangle") || pos.child("circle") || pos.child("polygon"))
          for (auto& poly : shape(pos, {0, 0}, 0)) goal.polygons.push_back(poly);
      }
      goals_.push_back(std::move(goal));
    }
    if (goals_.empty()) fail(pp, "the planning problem has no goalState");
  }

  // ------------------------------------------------------------------ output
  std::string write_osm() {
    std::map<std::pair<long long, long long>, int> node_ids;
    std::vector<Pt> nodes;
    // Points closer than 1 cm are one node (so successors and neighbours connect although
    // their copies of a point differ in the last digits); a grid of 1 cm cells finds them.
    auto node = [&](Pt p) {
      const long long cx = std::llround(p.x * 100), cy = std::llround(p.y * 100);
      for (long long dx = -1; dx <= 1; ++dx)
        for (long long dy = -1; dy <= 1; ++dy) {
          auto it = node_ids.find({cx + dx, cy + dy});
          if (it != node_ids.end() && std::hypot(nodes[it->second - 1].x - p.x, nodes[it->second - 1].y - p.y) <= 0.01) return it->second;
        }
      nodes.push_back(p);
      node_ids[{cx, cy}] = static_cast<int>(nodes.size());
      return static_cast<int>(nodes.size());
    };
    struct Way {
      std::vector<int> nds;
      std::string type, subtype;
      int users = 0;
      bool opposite_users = false;
    };
    std::vector<Way> ways;
    std::map<std::vector<int>, int> by_seq;
    // A bound: the way with the same nodes (either direction) if there is one.
    auto bound = [&](const std::vector<Pt>& pts, const std::string& marking) {
      std::vector<int> seq;
      for (const auto& p : pts) seq.push_back(node(p));
      std::vector<int> rev(seq.rbegin(), seq.rend());
      if (auto it = by_seq.find(seq); it != by_seq.end()) {
        ++ways[it->second].users;
        return it->second;
      }
      if (auto it = by_seq.find(rev); it != by_seq.end()) {
        ++ways[it->second].users;
        ways[it->second].opposite_users = true;
        return it->second;
      }
      Way w;
      w.nds = seq;
      w.users = 1;
      if (marking == "dashed") w.type = "line_thin", w.subtype = "dashed";
      else if (marking == "solid") w.type = "line_thin", w.subtype = "solid";
      else if (marking == "broad_dashed") w.type = "line_thick", w.subtype = "dashed";
      else if (marking == "broad_solid") w.type = "line_thick", w.subtype = "solid";
      ways.push_back(w);
      by_seq[seq] = static_cast<int>(ways.size() - 1);
      return static_cast<int>(ways.size() - 1);
    };
    struct Rel {
      long long id;
      int left, right;
      const Lanelet* l;
    };
    std::vector<Rel> rels;
    for (const auto& l : lanelets_) {
      const int left = bound(l.left, l.left_marking);
      const int right = bound(l.right, l.right_marking);
      rels.push_back({l.id, left, right, &l});
    }
    // Bounds without a marking: a road border when only one lanelet uses them, else a dashed
    // line between lanes of one direction, a solid one between opposite directions.
    int unmarked = 0;
    for (auto& w : ways) {
      if (!w.type.empty()) continue;
      if (w.users < 2) w.type = "road_border";
      else if (w.opposite_users) w.type = "line_thin", w.subtype = "solid", ++unmarked;
      else w.type = "line_thin", w.subtype = "dashed", ++unmarked;
    }
    if (unmarked)
      out_.warnings.push_back(file_ + ": " + std::to_string(unmarked) +
                              " shared bounds without a line marking: dashed between lanes of one direction, solid between opposite ones");
    // Successors must share their end points, as CommonRoad requires.
    for (const auto& link : successors_) {
      const long long from = std::get<0>(link), to = std::get<1>(link);
      const std::size_t line = std::get<2>(link);
      auto a = std::find_if(lanelets_.begin(), lanelets_.end(), [&](const Lanelet& l) { return l.id == from; });
      auto b = std::find_if(lanelets_.begin(), lanelets_.end(), [&](const Lanelet& l) { return l.id == to; });
      if (b == lanelets_.end()) {
        out_.warnings.push_back(file_ + ":" + std::to_string(line) + ": lanelet " + std::to_string(from) + ": successor " +
                                std::to_string(to) + " is not in the file");
        continue;
      }
      const double gap = std::max(std::hypot(a->left.back().x - b->left.front().x, a->left.back().y - b->left.front().y),
                                  std::hypot(a->right.back().x - b->right.front().x, a->right.back().y - b->right.front().y));
      if (gap > 0.01)
        out_.warnings.push_back(file_ + ":" + std::to_string(line) + ": lanelet " + std::to_string(from) + " and its successor " +
                                std::to_string(to) + " do not meet (" + num(gap, 2) + " m apart): not connected in the map");
    }
    // Buildings, traffic lights (stop lines and the light).
    std::ostringstream o;
    const double lat0 = 49.0, lon0 = 8.4;
    std::vector<std::vector<int>> building_ways;
    for (const auto& b : buildings_) {
      std::vector<int> seq;
      for (const auto& p : b) seq.push_back(node(p));
      seq.push_back(seq.front());
      building_ways.push_back(seq);
    }
    struct LightRel {
      long long id;
      std::vector<int> stop, pole;
    };
    std::vector<LightRel> light_rels;
    std::map<long long, std::vector<long long>> lanelet_lights;  // lanelet -> light ids
    for (const auto& l : lanelets_)
      for (auto r : l.light_refs) {
        auto it = lights_.find(r);
        if (it == lights_.end()) continue;
        // One regulatory element per (light, lanelet): its stop line is the lanelet's.
        const auto sl = l.stop_line.value_or(std::make_pair(l.left.back(), l.right.back()));
        const Pt pole = it->second.position.value_or(l.right.back());
        LightRel lr{static_cast<long long>(light_rels.size()), {node(sl.first), node(sl.second)}, {node(pole), node({pole.x + 0.01, pole.y + 0.01})}};
        light_rels.push_back(lr);
        lanelet_lights[l.id].push_back(static_cast<long long>(light_rels.size() - 1));
        light_of_rel_.push_back(r);
      }
    o << "<?xml version='1.0' encoding='UTF-8'?>\n<osm version='0.6' generator='onestack commonroad import'>\n";
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      const double lat = lat0 + nodes[i].y / 111320.0, lon = lon0 + nodes[i].x / (111320.0 * std::cos(lat0 * M_PI / 180));
      o << "  <node id='" << i + 1 << "' lat='" << std::setprecision(12) << lat << "' lon='" << lon << "'><tag k='local_x' v='"
        << num(nodes[i].x) << "'/><tag k='local_y' v='" << num(nodes[i].y) << "'/></node>\n";
    }
    int wid = 1;
    std::vector<int> way_id(ways.size());
    for (std::size_t i = 0; i < ways.size(); ++i) {
      way_id[i] = wid++;
      o << "  <way id='" << way_id[i] << "'>";
      for (int n : ways[i].nds) o << "<nd ref='" << n << "'/>";
      o << "<tag k='type' v='" << ways[i].type << "'/>";
      if (!ways[i].subtype.empty()) o << "<tag k='subtype' v='" << ways[i].subtype << "'/>";
      o << "</way>\n";
    }
    std::vector<int> building_way_ids;
    for (const auto& seq : building_ways) {
      building_way_ids.push_back(wid);
      o << "  <way id='" << wid++ << "'>";
      for (int n : seq) o << "<nd ref='" << n << "'/>";
      o << "</way>\n";
    }
    std::vector<std::pair<int, int>> light_way_ids;
    for (const auto& lr : light_rels) {
      const int stop = wid++, pole = wid++;
      o << "  <way id='" << stop << "'><nd ref='" << lr.stop[0] << "'/><nd ref='" << lr.stop[1] << "'/><tag k='type' v='stop_line'/></way>\n";
      o << "  <way id='" << pole << "'><nd ref='" << lr.pole[0] << "'/><nd ref='" << lr.pole[1]
        << "'/><tag k='type' v='traffic_light'/><tag k='subtype' v='red_yellow_green'/></way>\n";
      light_way_ids.push_back({stop, pole});
    }
    // Relation ids: lanelets keep their CommonRoad ids; regulatory elements and areas follow
    // the largest id.
    long long next = 1;
    for (const auto& l : lanelets_) next = std::max(next, l.id + 1);
    for (const auto& [id, light] : lights_) next = std::max(next, id + 1);
    for (std::size_t i = 0; i < light_rels.size(); ++i) {
      light_rel_ids_.push_back(next);
      o << "  <relation id='" << next++ << "'><member type='way' ref='" << light_way_ids[i].second
        << "' role='refers'/><member type='way' ref='" << light_way_ids[i].first
        << "' role='ref_line'/><tag k='type' v='regulatory_element'/><tag k='subtype' v='traffic_light'/></relation>\n";
    }
    for (const auto& r : rels) {
      const Lanelet& l = *r.l;
      o << "  <relation id='" << r.id << "'><member type='way' ref='" << way_id[r.left] << "' role='left'/><member type='way' ref='"
        << way_id[r.right] << "' role='right'/>";
      for (auto k : lanelet_lights[l.id]) o << "<member type='relation' ref='" << light_rel_ids_[k] << "' role='regulatory_element'/>";
      o << "<tag k='type' v='lanelet'/><tag k='subtype' v='" << l.subtype << "'/><tag k='location' v='" << l.location
        << "'/><tag k='region' v='" << rules_ << "'/><tag k='one_way' v='" << (l.one_way ? "yes" : "no") << "'/>";
      if (l.speed_mps > 0) o << "<tag k='speed_limit' v='" << num(l.speed_mps * 3.6, 6) << "'/>";
      o << "</relation>\n";
    }
    for (int w : building_way_ids)
      o << "  <relation id='" << next++ << "'><member type='way' ref='" << w
        << "' role='outer'/><tag k='type' v='multipolygon'/><tag k='subtype' v='building'/></relation>\n";
    o << "</osm>\n";
    return o.str();
  }

  std::string write_scenario(const std::string& map_file) {
    std::ostringstream y;
    auto pt = [](double x, double yy) { return "{x: " + num(x) + ", y: " + num(yy) + "}"; };
    y << "# Imported from a CommonRoad " << out_.version << " file by onestack (docs/commonroad.md)\n";
    y << "scenario: " << yaml_quote(out_.name) << "\ndescription: " << yaml_quote("CommonRoad " + out_.name) << "\nmap: "
      << yaml_quote(map_file) << "\nrules: " << rules_ << "\nvehicles: [cocar]\n";
    double duration = 0;
    for (const auto& g : goals_)
      if (g.has_time) duration = std::max(duration, g.t1);
    for (const auto& ob : obstacles_) duration = std::max(duration, ob.states.back()[0]);
    if (!(duration > 0)) duration = 30;
    y << "duration_s: " << num(std::max(duration, out_.dt), 3) << "\nseed: 1\n";
    // The mission goes to the first goal's first area (its centroid), else ahead along the
    // start lanelet.
    Pt goal{ego_[1] + 30 * std::cos(ego_[3]), ego_[2] + 30 * std::sin(ego_[3])};
    for (const auto& g : goals_)
      if (!g.polygons.empty()) {
        double x = 0, yy = 0;
        for (const auto& p : g.polygons.front()) x += p.x, yy += p.y;
        goal = {x / g.polygons.front().size(), yy / g.polygons.front().size()};
        break;
      }
    y << "ego:\n  start: {x: " << num(ego_[1]) << ", y: " << num(ego_[2]) << ", yaw_deg: " << num(ego_[3] * 180 / M_PI, 4)
      << "}\n  start_at: center\n  speed: " << num(std::max(0.0, ego_[4])) << "\n  goals: [" << pt(goal.x, goal.y) << "]\n  goal_region:\n";
    for (const auto& g : goals_) {
      y << "    - {";
      bool first = true;
      auto sep = [&] {
        if (!first) y << ", ";
        first = false;
      };
      if (!g.polygons.empty()) {
        sep();
        y << "polygons: [";
        for (std::size_t i = 0; i < g.polygons.size(); ++i) {
          y << (i ? ", " : "") << "[";
          for (std::size_t k = 0; k < g.polygons[i].size(); ++k) y << (k ? ", " : "") << pt(g.polygons[i][k].x, g.polygons[i][k].y);
          y << "]";
        }
        y << "]";
      }
      if (g.has_time) sep(), y << "time_s: [" << num(g.t0) << ", " << num(g.t1) << "]";
      if (g.has_v) sep(), y << "velocity: [" << num(g.v0) << ", " << num(g.v1) << "]";
      if (g.has_o) sep(), y << "orientation_deg: [" << num(g.o0 * 180 / M_PI, 4) << ", " << num(g.o1 * 180 / M_PI, 4) << "]";
      y << "}\n";
    }
    if (!obstacles_.empty()) {
      y << "actors:\n";
      for (const auto& ob : obstacles_) {
        const auto& s0 = ob.states.front();
        if (!ob.dynamic) {
          const bool car = ob.type == "parkedVehicle";
          y << "  - {id: " << yaml_quote(ob.id) << ", type: " << (car ? "parked_car" : "static_object") << ", start: {x: " << num(s0[1])
            << ", y: " << num(s0[2]) << ", yaw_deg: " << num(s0[3] * 180 / M_PI, 4) << "}, length: " << num(std::max(0.1, ob.length))
            << ", width: " << num(std::max(0.1, ob.width)) << ", height: " << num(ob.height) << "}\n";
        } else {
          y << "  - id: " << yaml_quote(ob.id) << "\n    type: replay\n    class: " << ob.cls << "\n    length: "
            << num(std::max(0.1, ob.length)) << "\n    width: " << num(std::max(0.1, ob.width)) << "\n    height: " << num(ob.height)
            << "\n    trajectory:\n";
          for (const auto& s : ob.states)
            y << "      - {t: " << num(s[0], 4) << ", x: " << num(s[1]) << ", y: " << num(s[2]) << ", yaw_deg: " << num(s[3] * 180 / M_PI, 4)
              << ", v: " << num(s[4]) << "}\n";
        }
      }
    }
    if (!light_rel_ids_.empty()) {
      y << "lights:\n  programs:\n";
      for (std::size_t i = 0; i < light_rel_ids_.size(); ++i) {
        const Light& l = lights_.at(light_of_rel_[i]);
        y << "    - {id: " << light_rel_ids_[i] << ", offset_s: " << num(-l.offset_s, 4) << ", phases: [";
        for (std::size_t k = 0; k < l.phases.size(); ++k)
          y << (k ? ", " : "") << "{state: " << l.phases[k].first << ", duration_s: " << num(l.phases[k].second, 4) << "}";
        y << "]}\n";
      }
    }
    // CommonRoad's success (the goal region) decides; the route may end anywhere in it.
    y << "expect: {min_score: 0, must_complete: false}\n";
    return y.str();
  }

  const std::string& text_;
  std::string file_;
  pugi::xml_document doc_;
  CommonRoadImport out_;
  std::string country_, rules_ = "de";
  std::set<long long> ids_;
  std::vector<Lanelet> lanelets_;
  std::vector<std::tuple<long long, long long, std::size_t>> successors_;
  std::map<long long, double> speed_signs_;
  std::map<long long, Light> lights_;
  std::vector<Obstacle> obstacles_;
  std::vector<std::vector<Pt>> buildings_;
  std::array<double, 5> ego_{};
  std::vector<Goal> goals_;
  std::vector<long long> light_rel_ids_, light_of_rel_;
};

}  // namespace

CommonRoadImport import_commonroad_text(const std::string& text, const std::string& file_name, const std::string& map_file) {
  return Importer(text, file_name).run(map_file);
}

CommonRoadImport import_commonroad(const std::filesystem::path& file, const std::string& map_file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw rt::ConfigError({file.string(), 0, 0}, "cannot open CommonRoad file");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  return import_commonroad_text(text, file.string(), map_file);
}

}  // namespace onestack::scenario
