// Scores a run like nuPlan's closed-loop score: multipliers (no at-fault collision,
// drivable-area compliance, driving direction, making progress, here also no red-light
// violation) times a weighted average of progress (5), time-to-collision (5), speed-limit
// compliance (4) and comfort (2). Thresholds are nuPlan's: an ego corner more than 0.3 m
// outside the drivable area, TTC 0.95 s, longitudinal acceleration -4.05..2.40 m/s^2,
// lateral acceleration 4.89 m/s^2, longitudinal jerk 4.13 m/s^3, jerk 8.37 m/s^3, yaw rate
// 0.95 rad/s, yaw acceleration 1.93 rad/s^2. Writes result.json and report.html.
#include "judge.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "onestack/map/map_queries.hpp"

namespace onestack::sim {

namespace {
using msgs::Point2;

bool segments_cross(Point2 a, Point2 b, Point2 c, Point2 d) {
  auto cr = [](Point2 o, Point2 p, Point2 q) { return (p.x - o.x) * (q.y - o.y) - (p.y - o.y) * (q.x - o.x); };
  const double d1 = cr(c, d, a), d2 = cr(c, d, b), d3 = cr(a, b, c), d4 = cr(a, b, d);
  return ((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0));
}

}  // namespace

std::array<msgs::Point2, 4> Judge::box(double x, double y, double yaw, double l, double w) {
  const double c = std::cos(yaw), s = std::sin(yaw), hl = l / 2, hw = w / 2;
  auto at = [&](double a, double b) { return msgs::Point2{x + a * c - b * s, y + a * s + b * c}; };
  return {at(hl, hw), at(hl, -hw), at(-hl, -hw), at(-hl, hw)};
}

namespace {
using msgs::Point2;
// Separating axis test for two convex quadrilaterals.
bool overlap(const std::array<Point2, 4>& a, const std::array<Point2, 4>& b) {
  for (const auto* poly : {&a, &b})
    for (int i = 0; i < 4; ++i) {
      const Point2 p = (*poly)[i], q = (*poly)[(i + 1) % 4];
      const double nx = q.y - p.y, ny = p.x - q.x;
      double amin = INFINITY, amax = -INFINITY, bmin = INFINITY, bmax = -INFINITY;
      for (const auto& v : a) amin = std::min(amin, nx * v.x + ny * v.y), amax = std::max(amax, nx * v.x + ny * v.y);
      for (const auto& v : b) bmin = std::min(bmin, nx * v.x + ny * v.y), bmax = std::max(bmax, nx * v.x + ny * v.y);
      if (amax < bmin || bmax < amin) return false;
    }
  return true;
}

std::string num(double v, int prec = 3) {
  std::ostringstream os;
  if (!std::isfinite(v)) return "null";
  os << std::fixed << std::setprecision(prec) << v;
  return os.str();
}
}  // namespace

rt::ParamSchema Judge::schema() {
  rt::ParamSchema s;
  add_scenario_params(s, true);
  s.add_string("report_dir", "", "where result.json and report.html go (empty: no files)")
      .add_double("rate_hz", 10, "Hz", "evaluation rate", 1, 100);
  return s;
}

void Judge::configure(rt::Context& ctx) {
  ctx_ = &ctx;
  scenario_ = load_scenario(ctx);
  vehicle_ = load_vehicle(ctx);
  report_dir_ = ctx.params().get_string("report_dir");
  if (!report_dir_.empty()) report_dir_ = ctx.resolve_path(report_dir_);
  rate_ = ctx.params().get_double("rate_hz");
  truth_in_ = ctx.reader<msgs::Pose>(kGroundTruth);
  state_in_ = ctx.reader<msgs::VehicleState>(topics::kVehicleState);
  objects_in_ = ctx.reader<msgs::ObjectList>(kSimObjects);
  map_in_ = ctx.reader<map::LaneletMap>(topics::kMap);
  route_in_ = ctx.reader<msgs::Route>(topics::kRoute, rt::ReaderOptions::latest().as_optional());
  spat_in_ = ctx.reader<msgs::V2xSpat>(topics::kV2xSpat, rt::ReaderOptions::latest().as_optional());
  traj_in_ = ctx.reader<msgs::Curvepoints>(topics::kGuardedTrajectory, rt::ReaderOptions::latest().as_optional());
  ctx.set_default_trigger(rt::Trigger::periodic(rate_));
}

void Judge::start() {
  samples_.clear();
  infractions_.clear();
  actor_paths_.clear();
  first_boxes_.clear();
  route_line_.clear();
}

void Judge::step() {
  if (!map_) {
    map_ = map_in_->latest();
    if (!map_) return;
    graph_ = std::make_unique<map::RoutingGraph>(*map_, map::TrafficRules(scenario_.rules, map::Participant::kVehicle));
    map::TrafficRules rules(scenario_.rules, map::Participant::kVehicle);
    for (const auto& l : map_->lanelets) {
      if (!rules.can_pass(*map_, l) && !rules.can_pass(*map_, l, true)) continue;
      drivable_.push_back(map_->polygon(l.left, l.right));
    }
    for (const auto& a : map_->areas)
      if (a.subtype == "parking") drivable_.push_back(a.outer_polygon);
    // Closed rings: map::project then measures the distance to every edge.
    for (auto& ring : drivable_) ring.push_back(ring.front());
    for (const auto& r : map_->regulatory)
      if (auto sl = map_->stop_line(r)) stop_lines_.push_back({r.id, sl->first, sl->second});
  }
  if (route_line_.empty()) {
    if (auto r = route_in_->latest(); r && !r->segments.empty()) {
      route_line_ = map::route_centerline(*graph_, map::route_path(*graph_, *r));
      route_length_ = r->has_goal ? map::project(route_line_, r->goal).s : map::polyline_length(route_line_);
    }
  }
  const auto pose = truth_in_->latest();
  const auto state = state_in_->latest();
  if (!pose || !state) return;
  Sample s{rt::to_seconds(ctx_->now()), pose->pose.position.x, pose->pose.position.y, pose->pose.orientation.yaw(),
           state->speed, state->acceleration, state->yaw_rate, NAN};
  if (auto t = traj_in_->latest(); t && t->num_valid >= 2) {
    std::vector<Point2> line;
    for (const auto& p : *t) line.push_back({p.x, p.y});
    s.lat_error = std::abs(map::project(line, {s.x, s.y}).d);
  }
  evaluate(s, *pose);
  samples_.push_back(s);
  if (auto objs = objects_in_->latest()) {
    if (actor_paths_.size() < objs->objects.size()) actor_paths_.resize(objs->objects.size());
    for (const auto& o : objs->objects) {
      if (o.id < 1 || o.id > actor_paths_.size()) continue;
      if (actor_paths_[o.id - 1].empty()) first_boxes_.push_back(box(o.position.x, o.position.y, o.heading, o.extent.x, o.extent.y));
      actor_paths_[o.id - 1].push_back({o.position.x, o.position.y});
    }
  }
}

void Judge::evaluate(const Sample& s, const msgs::Pose&) {
  const auto fp = vehicle_.footprint(s.x, s.y, s.yaw);
  // Drivable area: each corner's distance outside every drivable polygon.
  for (const auto& c : fp) {
    bool inside = false;
    double d = INFINITY;
    for (const auto& poly : drivable_) {
      if (map::point_in_polygon(poly, c)) {
        inside = true;
        break;
      }
      d = std::min(d, std::abs(map::project(poly, c).d));
    }
    if (!inside && d > max_outside_) {
      if (max_outside_ <= 0.3 && d > 0.3) infractions_.push_back({s.t, c.x, c.y, "drivable_area", "corner " + num(d, 2) + " m outside"});
      max_outside_ = d;
    }
  }
  // Driving direction: distance driven against the matched lanelet's direction.
  if (s.v > 0.5 && graph_) {
    auto m = map::nearest_lanelets(*graph_, {s.x, s.y}, s.yaw, {.max_distance = 3, .heading_weight = 0.2, .max_results = 1});
    if (!m.empty() && m.front().heading_error > M_PI / 2) {
      wrong_way_ += s.v / rate_;
      wrong_way_log_.push_back({s.t, s.v / rate_});
    }
    double window = 0;
    for (auto it = wrong_way_log_.rbegin(); it != wrong_way_log_.rend() && s.t - it->first <= 1.0; ++it) window += it->second;
    max_wrong_way_window_ = std::max(max_wrong_way_window_, window);
  }
  // Progress along the route.
  if (!route_line_.empty()) progress_s_ = std::max(progress_s_, map::project(route_line_, {s.x, s.y}).s);
  // Speed limit of the lanelet under the ego.
  if (graph_) {
    auto m = map::nearest_lanelets(*graph_, {s.x, s.y}, s.yaw, {.max_distance = 3, .heading_weight = 2, .max_results = 1});
    if (!m.empty()) {
      const double limit = graph_->rules().speed_limit(*map_, map_->lanelets[graph_->at(m.front().vertex).lanelet]);
      if (s.v > limit + 0.1) {
        overspeed_integral_ += (s.v - limit) / rate_;
        if (overspeed_integral_ - (s.v - limit) / rate_ <= 0)
          infractions_.push_back({s.t, s.x, s.y, "speed_limit", num(s.v * 3.6, 1) + " km/h in " + num(limit * 3.6, 0)});
      }
    }
  }
  // Collisions and time to collision with every actor (constant velocity, 0.95 s).
  if (auto objs = objects_in_->latest()) {
    for (const auto& o : objs->objects) {
      const auto ob = box(o.position.x, o.position.y, o.heading, o.extent.x, o.extent.y);
      if (overlap(fp, ob)) {
        if (std::find(collided_with_.begin(), collided_with_.end(), o.id) == collided_with_.end()) {
          collided_with_.push_back(o.id);
          collided_ = true;
          const bool fault = s.v > 0.5;
          at_fault_ = at_fault_ || fault;
          infractions_.push_back({s.t, s.x, s.y, fault ? "at_fault_collision" : "collision",
                                  "actor " + std::to_string(o.id) + " at " + num(s.v, 1) + " m/s"});
        }
        continue;
      }
      if (s.v < 0.1) continue;
      for (double t = 0.1; t <= 0.95 + 1e-9; t += 0.1) {
        const auto f = vehicle_.footprint(s.x + s.v * std::cos(s.yaw) * t, s.y + s.v * std::sin(s.yaw) * t, s.yaw + s.yaw_rate * t);
        const auto b = box(o.position.x + o.velocity * std::cos(o.heading) * t, o.position.y + o.velocity * std::sin(o.heading) * t,
                           o.heading, o.extent.x, o.extent.y);
        if (overlap(f, b)) {
          min_ttc_ = std::min(min_ttc_, t);
          if (!ttc_violated_) infractions_.push_back({s.t, s.x, s.y, "ttc", "time to collision " + num(t, 1) + " s"});
          ttc_violated_ = true;
          break;
        }
      }
    }
  }
  // Red lights: the front of the ego crossing a stop line while its light is red.
  const Point2 front{(fp[0].x + fp[1].x) / 2, (fp[0].y + fp[1].y) / 2};
  if (std::isfinite(prev_front_.x)) {
    for (const auto& sl : stop_lines_)
      if (segments_cross(prev_front_, front, sl.a, sl.b) && scenario_.light_state(sl.id, s.t) == "red") {
        ++red_lights_;
        infractions_.push_back({s.t, front.x, front.y, "red_light", "crossed the stop line of light " + std::to_string(sl.id)});
      }
  }
  prev_front_ = front;
}

void Judge::stop() {
  if (!report_dir_.empty()) write_reports();
}

void Judge::write_reports() const {
  namespace fs = std::filesystem;
  fs::create_directories(report_dir_);
  // Comfort over smoothed signals (0.5 s moving averages), as nuPlan filters its signals.
  const std::size_t w = std::max<std::size_t>(1, static_cast<std::size_t>(rate_ / 2));
  auto smooth = [&](auto get) {
    std::vector<double> out(samples_.size());
    for (std::size_t i = 0; i < samples_.size(); ++i) {
      double acc = 0;
      std::size_t n = 0;
      for (std::size_t j = i >= w ? i - w : 0; j <= std::min(samples_.size() - 1, i + w); ++j) acc += get(samples_[j]), ++n;
      out[i] = acc / n;
    }
    return out;
  };
  // Longitudinal acceleration from the speed (as nuPlan does from ego states), so a vehicle
  // holding its brake at standstill counts as 0, not as the brake command.
  std::vector<double> dv(samples_.size(), 0.0);
  for (std::size_t i = 1; i < samples_.size(); ++i) {
    const double dt = samples_[i].t - samples_[i - 1].t;
    dv[i] = dt > 0 ? (samples_[i].v - samples_[i - 1].v) / dt : 0;
  }
  if (dv.size() > 1) dv[0] = dv[1];
  const auto lon = smooth([&](const Sample& s) { return dv[static_cast<std::size_t>(&s - samples_.data())]; });
  const auto lat = smooth([](const Sample& s) { return s.v * s.yaw_rate; });
  const auto yr = smooth([](const Sample& s) { return s.yaw_rate; });
  double max_lon = 0, min_lon = 0, max_lat = 0, max_jerk_lon = 0, max_jerk = 0, max_yr = 0, max_yacc = 0;
  std::vector<double> jerk(samples_.size(), 0);
  // Only full smoothing windows count: truncated windows at the ends distort derivatives.
  for (std::size_t i = 0; i < samples_.size(); ++i) {
    if (i < w || i + w >= samples_.size()) continue;
    max_lon = std::max(max_lon, lon[i]);
    min_lon = std::min(min_lon, lon[i]);
    max_lat = std::max(max_lat, std::abs(lat[i]));
    max_yr = std::max(max_yr, std::abs(yr[i]));
    if (i > w) {
      const double dt = samples_[i].t - samples_[i - 1].t;
      if (dt <= 0) continue;
      const double jl = (lon[i] - lon[i - 1]) / dt, jt = (lat[i] - lat[i - 1]) / dt;
      jerk[i] = jl;
      max_jerk_lon = std::max(max_jerk_lon, std::abs(jl));
      max_jerk = std::max(max_jerk, std::hypot(jl, jt));
      max_yacc = std::max(max_yacc, std::abs((yr[i] - yr[i - 1]) / dt));
    }
  }
  const bool comfortable = min_lon >= -4.05 && max_lon <= 2.40 && max_lat <= 4.89 && max_jerk_lon <= 4.13 && max_jerk <= 8.37 &&
                           max_yr <= 0.95 && max_yacc <= 1.93;
  const double completion = route_length_ > 0 ? std::clamp(progress_s_ / route_length_, 0.0, 1.0) : 0.0;
  const double duration = samples_.empty() ? 0 : samples_.back().t - samples_.front().t;
  const double m_collision = at_fault_ ? 0 : 1;
  const double m_drivable = max_outside_ > 0.3 ? 0 : 1;
  const double m_direction = max_wrong_way_window_ < 2 ? 1 : max_wrong_way_window_ < 6 ? 0.5 : 0;
  const double m_progress = completion >= 0.2 ? 1 : 0;
  const double m_red = red_lights_ > 0 ? 0 : 1;
  const double speed_score = duration > 0 ? std::max(0.0, 1 - overspeed_integral_ / (2.23 * duration)) : 1;
  const double ttc_score = ttc_violated_ ? 0 : 1;
  const double comfort_score = comfortable ? 1 : 0;
  const double weighted = (5 * completion + 5 * ttc_score + 4 * speed_score + 2 * comfort_score) / 16;
  const double score = m_collision * m_drivable * m_direction * m_progress * m_red * weighted;
  double lat_sum = 0, lat_max = 0;
  std::size_t lat_n = 0;
  for (const auto& s : samples_)
    if (std::isfinite(s.lat_error)) lat_sum += s.lat_error, lat_max = std::max(lat_max, s.lat_error), ++lat_n;
  const bool passed = score >= scenario_.min_score && (!scenario_.must_complete || completion >= 0.95);
  std::ofstream j(fs::path(report_dir_) / "result.json");
  j << "{\n  \"scenario\": \"" << scenario_.name << "\",\n  \"vehicle\": \"" << vehicle_.name << "\",\n  \"passed\": "
    << (passed ? "true" : "false") << ",\n  \"score\": " << num(score, 4) << ",\n  \"duration_s\": " << num(duration, 2)
    << ",\n  \"route_completion\": " << num(completion, 4) << ",\n  \"multipliers\": {\"no_at_fault_collision\": " << m_collision
    << ", \"drivable_area_compliance\": " << m_drivable << ", \"driving_direction_compliance\": " << m_direction
    << ", \"making_progress\": " << m_progress << ", \"no_red_light_violation\": " << m_red << "},\n  \"weighted\": {\"progress\": "
    << num(completion, 4) << ", \"ttc\": " << ttc_score << ", \"speed_limit_compliance\": " << num(speed_score, 4)
    << ", \"comfort\": " << comfort_score << "},\n  \"measures\": {\"max_outside_drivable_m\": " << num(max_outside_, 3)
    << ", \"max_wrong_way_m_per_s\": " << num(max_wrong_way_window_, 2) << ", \"min_ttc_s\": " << num(min_ttc_, 2)
    << ", \"overspeed_integral\": " << num(overspeed_integral_, 3) << ", \"max_lon_accel\": " << num(max_lon, 2)
    << ", \"min_lon_accel\": " << num(min_lon, 2) << ", \"max_lat_accel\": " << num(max_lat, 2) << ", \"max_lon_jerk\": "
    << num(max_jerk_lon, 2) << ", \"max_jerk\": " << num(max_jerk, 2) << ", \"max_yaw_rate\": " << num(max_yr, 3)
    << ", \"max_yaw_accel\": " << num(max_yacc, 3) << ", \"red_light_violations\": " << red_lights_
    << ", \"collisions\": " << collided_with_.size() << ", \"tracking_error_mean_m\": " << num(lat_n ? lat_sum / lat_n : 0, 3)
    << ", \"tracking_error_max_m\": " << num(lat_max, 3) << "},\n  \"infractions\": [";
  for (std::size_t i = 0; i < infractions_.size(); ++i) {
    const auto& f = infractions_[i];
    j << (i ? "," : "") << "\n    {\"t\": " << num(f.t, 2) << ", \"kind\": \"" << f.kind << "\", \"detail\": \"" << f.detail
      << "\", \"x\": " << num(f.x, 2) << ", \"y\": " << num(f.y, 2) << "}";
  }
  j << "\n  ]\n}\n";
  // The report: a top-down map with the driven path, actors and infractions, and plots.
  double minx = INFINITY, miny = INFINITY, maxx = -INFINITY, maxy = -INFINITY;
  auto grow = [&](double x, double y) { minx = std::min(minx, x), maxx = std::max(maxx, x), miny = std::min(miny, y), maxy = std::max(maxy, y); };
  for (const auto& s : samples_) grow(s.x, s.y);
  for (const auto& p : actor_paths_)
    for (const auto& q : p) grow(q.x, q.y);
  for (const auto& p : route_line_) grow(p.x, p.y);
  if (!std::isfinite(minx)) minx = miny = 0, maxx = maxy = 1;
  minx -= 25, miny -= 25, maxx += 25, maxy += 25;
  const double W = 900, scale = W / std::max(1.0, std::max(maxx - minx, maxy - miny)), H = (maxy - miny) * scale;
  auto px = [&](double x) { return num((x - minx) * scale, 1); };
  auto py = [&](double y) { return num((maxy - y) * scale, 1); };
  std::ofstream h(fs::path(report_dir_) / "report.html");
  h << "<!DOCTYPE html><html><head><meta charset='utf-8'><title>" << scenario_.name << " / " << vehicle_.name
    << "</title><style>body{font-family:sans-serif;margin:20px;background:#fafafa}table{border-collapse:collapse}td,th{padding:3px 10px;"
       "border-bottom:1px solid #ddd;text-align:left}.pass{color:#1a7f37}.fail{color:#c62828}</style></head><body>\n<h1>"
    << scenario_.name << " &mdash; " << vehicle_.name << " <span class='" << (passed ? "pass'>PASSED" : "fail'>FAILED") << "</span></h1>\n<p>"
    << scenario_.description << "</p>\n<p>score <b>" << num(score, 3) << "</b> (minimum " << num(scenario_.min_score, 2)
    << "), route completion " << num(100 * completion, 1) << " %, " << num(duration, 1) << " s simulated</p>\n";
  h << "<table><tr><th>metric</th><th>value</th></tr>";
  auto row = [&](const std::string& k, const std::string& v) { h << "<tr><td>" << k << "</td><td>" << v << "</td></tr>"; };
  row("no at-fault collision", m_collision ? "yes" : "NO");
  row("drivable area (max corner outside)", num(max_outside_, 2) + " m");
  row("driving direction (wrong way in 1 s)", num(max_wrong_way_window_, 2) + " m");
  row("making progress", m_progress ? "yes" : "NO");
  row("red-light violations", std::to_string(red_lights_));
  row("time to collision (min, 0.95 s bound)", std::isfinite(min_ttc_) ? num(min_ttc_, 2) + " s" : "none");
  row("speed-limit compliance", num(speed_score, 3));
  row("comfort", comfortable ? "within nuPlan bounds" : "OUTSIDE nuPlan bounds");
  row("longitudinal acceleration", num(min_lon, 2) + " .. " + num(max_lon, 2) + " m/s&sup2;");
  row("lateral acceleration / jerk / yaw rate", num(max_lat, 2) + " m/s&sup2; / " + num(max_jerk, 2) + " m/s&sup3; / " + num(max_yr, 3) + " rad/s");
  row("tracking error mean / max", num(lat_n ? lat_sum / lat_n : 0, 3) + " / " + num(lat_max, 3) + " m");
  h << "</table>\n<h2>Top-down</h2>\n<svg xmlns='http://www.w3.org/2000/svg' width='" << num(W, 0) << "' height='" << num(H, 0)
    << "' style='background:#eef0e6'>\n";
  if (map_)
    for (const auto& l : map_->lanelets) {
      const auto ring = map_->polygon(l.left, l.right);
      h << "<polygon points='";
      for (const auto& p : ring) h << px(p.x) << "," << py(p.y) << " ";
      h << "' style='fill:" << (l.subtype == "crosswalk" ? "#ddd" : "#9aa0a6") << ";stroke:#777;stroke-width:0.5'/>\n";
    }
  auto polyline = [&](const std::vector<Point2>& pts, const std::string& style) {
    h << "<polyline points='";
    for (const auto& p : pts) h << px(p.x) << "," << py(p.y) << " ";
    h << "' style='fill:none;" << style << "'/>\n";
  };
  polyline(route_line_, "stroke:#2e8b57;stroke-width:6;stroke-opacity:0.35");
  for (const auto& p : actor_paths_) polyline(p, "stroke:#e07b00;stroke-width:2");
  for (const auto& a : first_boxes_) {  // where each actor started
    h << "<polygon points='";
    for (const auto& c : a) h << px(c.x) << "," << py(c.y) << " ";
    h << "' style='fill:#e07b00;fill-opacity:0.6;stroke:#a05000'/>\n";
  }
  std::vector<Point2> ego;
  for (const auto& s : samples_) ego.push_back({s.x, s.y});
  polyline(ego, "stroke:#1f5fd1;stroke-width:2.5");
  for (const auto& f : infractions_)
    h << "<circle cx='" << px(f.x) << "' cy='" << py(f.y) << "' r='7' style='fill:none;stroke:#d00;stroke-width:2.5'><title>"
      << num(f.t, 1) << " s " << f.kind << ": " << f.detail << "</title></circle>\n";
  h << "</svg>\n<p>blue: ego, orange: actors, green: route, red circles: infractions</p>\n<h2>Over time</h2>\n";
  auto plot = [&](const std::string& title, const std::string& unit, auto get) {
    const double pw = 900, ph = 140;
    double lo = INFINITY, hi = -INFINITY;
    for (std::size_t i = 0; i < samples_.size(); ++i) {
      const double v = get(i);
      if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
    }
    if (!std::isfinite(lo)) lo = 0, hi = 1;
    if (hi - lo < 1e-6) hi = lo + 1;
    const double t0 = samples_.empty() ? 0 : samples_.front().t, t1 = samples_.empty() ? 1 : std::max(t0 + 1e-6, samples_.back().t);
    h << "<h3>" << title << " [" << unit << "] (" << num(lo, 2) << " .. " << num(hi, 2) << ")</h3><svg xmlns='http://www.w3.org/2000/svg' width='"
      << pw << "' height='" << ph << "' style='background:#fff;border:1px solid #ccc'><polyline points='";
    for (std::size_t i = 0; i < samples_.size(); ++i) {
      const double v = get(i);
      if (!std::isfinite(v)) continue;
      h << num((samples_[i].t - t0) / (t1 - t0) * pw, 1) << "," << num(ph - 5 - (v - lo) / (hi - lo) * (ph - 10), 1) << " ";
    }
    h << "' style='fill:none;stroke:#1f5fd1;stroke-width:1.5'/></svg>\n";
  };
  plot("speed", "m/s", [&](std::size_t i) { return samples_[i].v; });
  plot("longitudinal acceleration", "m/s²", [&](std::size_t i) { return lon[i]; });
  plot("longitudinal jerk", "m/s³", [&](std::size_t i) { return jerk[i]; });
  plot("lateral error to the guarded trajectory", "m", [&](std::size_t i) { return samples_[i].lat_error; });
  h << "<h2>Infractions</h2><table><tr><th>t [s]</th><th>kind</th><th>detail</th></tr>";
  for (const auto& f : infractions_) h << "<tr><td>" << num(f.t, 1) << "</td><td>" << f.kind << "</td><td>" << f.detail << "</td></tr>";
  h << "</table></body></html>\n";
}

}  // namespace onestack::sim
