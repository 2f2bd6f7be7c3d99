#include "lane_predictor.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/LU>

namespace onestack::plugins::lane_prediction {
namespace {

double wrap(double a) { return std::remainder(a, 2 * M_PI); }
constexpr double kMaxSpeed = 70;  // m/s: faster is a bad measurement, held to this

bool is_vehicle(msgs::ObjectClass c) {
  using C = msgs::ObjectClass;
  return c == C::kCar || c == C::kTruck || c == C::kBus || c == C::kMotorcycle || c == C::kBicycle;
}

// Heading of the polyline at arc length `at` (clamped to its ends).
double heading_at(const std::vector<msgs::Point2>& line, const std::vector<double>& s, double at) {
  if (line.size() < 2) return 0;
  const auto it = std::upper_bound(s.begin(), s.end(), std::clamp(at, 0.0, s.back()));
  std::size_t i = static_cast<std::size_t>(std::max<std::ptrdiff_t>(1, it - s.begin()));
  i = std::min(i, line.size() - 1);
  return std::atan2(line[i].y - line[i - 1].y, line[i].x - line[i - 1].x);
}

std::size_t index_at(const std::vector<double>& s, double at) {
  const auto it = std::upper_bound(s.begin(), s.end(), at);
  return static_cast<std::size_t>(std::clamp<std::ptrdiff_t>((it - s.begin()) - 1, 0, static_cast<std::ptrdiff_t>(s.size()) - 1));
}

}  // namespace

double idm_accel(const Params& p, double v, double v0, double gap, double dv) {
  v0 = std::max(v0, 0.1);
  double a = p.idm_accel * (1 - std::pow(std::max(v, 0.0) / v0, p.idm_delta));
  if (std::isfinite(gap)) {
    const double s_star = p.idm_jam + std::max(0.0, v * p.idm_time_gap + v * dv / (2 * std::sqrt(p.idm_accel * p.idm_decel)));
    const double s = std::max(gap, 0.1);
    a -= p.idm_accel * (s_star / s) * (s_star / s);
  }
  return std::max(a, -p.max_decel);
}

// ---- the filter -------------------------------------------------------------------------
void ObjectFilter::init(const msgs::Object& o, double t, const Params& p) {
  const auto finite_or_0 = [](double v) { return std::isfinite(v) ? v : 0.0; };
  x_ << o.position.x, o.position.y, wrap(finite_or_0(o.heading)), std::clamp(finite_or_0(o.velocity), -kMaxSpeed, kMaxSpeed),
      std::clamp(finite_or_0(o.yaw_rate), -1.5, 1.5), std::clamp(finite_or_0(o.acceleration), -p.max_decel, 4.0);
  P_.setZero();
  P_.diagonal() << p.meas_position * p.meas_position, p.meas_position * p.meas_position, p.meas_heading * p.meas_heading,
      p.meas_speed * p.meas_speed, 0.3 * 0.3, 1.0;
  t_ = t;
}

void ObjectFilter::predict_to(double t, const Params& p) {
  double left = t - t_;
  while (left > 1e-9) {
    const double dt = std::min(left, 0.1);
    left -= dt;
    const double psi = x_(2), v = x_(3);
    Mat F = Mat::Identity();
    F(0, 2) = -v * std::sin(psi) * dt;
    F(0, 3) = std::cos(psi) * dt;
    F(1, 2) = v * std::cos(psi) * dt;
    F(1, 3) = std::sin(psi) * dt;
    F(2, 4) = dt;
    F(3, 5) = dt;
    x_(0) += v * std::cos(psi) * dt;
    x_(1) += v * std::sin(psi) * dt;
    x_(2) = wrap(psi + x_(4) * dt);
    x_(3) += x_(5) * dt;
    Mat Q = Mat::Zero();
    const double j2 = p.sigma_jerk * p.sigma_jerk, w2 = p.sigma_yaw_accel * p.sigma_yaw_accel;
    Q(5, 5) = j2 * dt, Q(3, 3) = j2 * dt * dt * dt / 3, Q(3, 5) = Q(5, 3) = j2 * dt * dt / 2;
    Q(4, 4) = w2 * dt, Q(2, 2) = w2 * dt * dt * dt / 3, Q(2, 4) = Q(4, 2) = w2 * dt * dt / 2;
    Q(0, 0) = Q(1, 1) = 0.01 * dt;
    P_ = F * P_ * F.transpose() + Q;
  }
  t_ = std::max(t_, t);
}

void ObjectFilter::update(const msgs::Object& o, double t, const Params& p) {
  if (t <= t_ + 1e-9) return;  // this stamp (or an older one) is in already: not fused twice
  predict_to(t, p);
  Eigen::Matrix<double, 4, 6> H = Eigen::Matrix<double, 4, 6>::Zero();
  H(0, 0) = H(1, 1) = H(2, 2) = H(3, 3) = 1;
  Eigen::Vector4d z(o.position.x, o.position.y, o.heading, std::clamp(o.velocity, -kMaxSpeed, kMaxSpeed));
  Eigen::Vector4d y = z - H * x_;
  y(2) = wrap(y(2));
  // Gate: a jump no motion explains (an id reused, a heading flipped) starts afresh.
  if (std::hypot(y(0), y(1)) > 5.0 + 3.0 * std::sqrt(P_(0, 0) + P_(1, 1)) || std::abs(y(2)) > 2.0) return init(o, t, p);
  // The object's own covariance (x, y, heading, v of its 5 x 5) where it has one.
  const auto var = [&](int i, double fallback) {
    const double c = o.covariance[static_cast<std::size_t>(i * 5 + i)];
    return std::isfinite(c) && c > 1e-6 ? c : fallback * fallback;
  };
  Eigen::Matrix4d R = Eigen::Matrix4d::Zero();
  R(0, 0) = var(0, p.meas_position), R(1, 1) = var(1, p.meas_position), R(2, 2) = var(2, p.meas_heading), R(3, 3) = var(3, p.meas_speed);
  const Eigen::Matrix4d S = H * P_ * H.transpose() + R;
  const Eigen::Matrix<double, 6, 4> K = P_ * H.transpose() * S.inverse();
  x_ += K * y;
  x_(2) = wrap(x_(2));
  x_(3) = std::clamp(x_(3), -kMaxSpeed, kMaxSpeed);
  x_(4) = std::clamp(x_(4), -1.5, 1.5);
  x_(5) = std::clamp(x_(5), -p.max_decel, 4.0);
  const Mat IKH = Mat::Identity() - K * H;  // Joseph form: stays symmetric, positive
  P_ = IKH * P_ * IKH.transpose() + K * R * K.transpose();
  if (!x_.allFinite() || !P_.allFinite()) init(o, t, p);  // never let a bad sample poison the state
}

// ---- the predictor ----------------------------------------------------------------------
void LanePredictor::set_map(const map::LaneletMap* m, const std::string& rules) {
  map_ = m;
  graph_.reset();
  crosswalks_.clear();
  if (!m) return;
  graph_.emplace(*m, map::TrafficRules(rules, map::Participant::kVehicle));
  for (std::size_t i = 0; i < m->lanelets.size(); ++i)
    if (m->lanelets[i].subtype == "crosswalk" && m->lanelets[i].centerline.size() >= 2) crosswalks_.push_back(i);
}

void LanePredictor::predict(const msgs::ObjectList& objects, double t, std::vector<std::vector<Hypothesis>>& out) {
  out.resize(objects.objects.size());
  for (std::size_t i = 0; i < objects.objects.size(); ++i) {
    const auto& o = objects.objects[i];
    auto& out_i = out[i];
    out_i.clear();
    if (!std::isfinite(o.position.x) || !std::isfinite(o.position.y)) continue;  // nowhere to predict from
    if (!std::isfinite(o.heading) || !std::isfinite(o.velocity)) {  // where it is, it stays
      Hypothesis h;
      h.probability = 1;
      h.model = "standing";
      const double heading = std::isfinite(o.heading) ? o.heading : 0.0;
      for (double tt = 0; tt <= p_.horizon + 1e-9; tt += p_.step) h.points.push_back({tt, o.position.x, o.position.y, heading, 0});
      out_i.push_back(std::move(h));
      continue;
    }
    auto it = filters_.find(o.id);
    if (it == filters_.end() || t - it->second.last_update() > p_.track_timeout || t < it->second.last_update()) {
      it = filters_.try_emplace(o.id).first;
      it->second.init(o, t, p_);
    } else {
      it->second.update(o, t, p_);
    }
    const auto& x = it->second.state();
    if (o.classification == msgs::ObjectClass::kPedestrian) pedestrian(o, x, out_i);
    else if (is_vehicle(o.classification) || (o.classification == msgs::ObjectClass::kUnknown && std::abs(x(3)) > 2.0))
      vehicle(o, x, objects, out_i);
    else fallback(x, out_i);
  }
  for (auto it = filters_.begin(); it != filters_.end();)
    it = t - it->second.last_update() > p_.track_timeout ? filters_.erase(it) : std::next(it);
}

// Integration steps: the output spacing cut into whole steps of at most `dt`.
LanePredictor::Steps LanePredictor::steps() const {
  const int every = std::max(1, static_cast<int>(std::ceil(p_.step / p_.dt - 1e-9)));
  const double dt = p_.step / every;
  return {static_cast<int>(std::round(p_.horizon / p_.step)) * every, every, dt};
}

void LanePredictor::fallback(const ObjectFilter::Vec& x, std::vector<Hypothesis>& out, double probability) {
  Hypothesis h;
  h.probability = probability;
  // Constant acceleration while it is clear (capped, and only down to a standstill), else velocity.
  const double a = std::isfinite(x(5)) && std::abs(x(5)) > 0.3 ? std::clamp(x(5), -6.0, 2.0) : 0.0;
  const double w = std::isfinite(x(4)) ? std::clamp(x(4), -0.5, 0.5) : 0.0;
  h.model = a != 0 ? "ca" : "cv";
  double px = x(0), py = x(1), psi = x(2), v = std::max(0.0, x(3));
  const auto [n, every, dt] = steps();
  for (int k = 0; k <= n; ++k) {
    if (k % every == 0) h.points.push_back({k * dt, px, py, psi, v});
    px += v * std::cos(psi) * dt;
    py += v * std::sin(psi) * dt;
    psi = wrap(psi + w * dt);
    v = std::max(0.0, v + a * dt);
  }
  out.push_back(std::move(h));
}

void LanePredictor::routes_from(std::size_t vertex, double along, double need, std::vector<Route>& routes) const {
  struct Partial {
    std::vector<std::size_t> vertices;
    double length;  // ahead of the object
  };
  // Breadth first: every branch grows a lanelet at a time, so no branch (straight on among
  // them) is cut short because another was followed deep first.
  std::vector<Partial> queue{{{vertex}, graph_->map().lanelets[graph_->at(vertex).lanelet].length - along}};
  constexpr std::size_t kMaxRoutes = 8, kMaxOpen = 32;
  for (std::size_t head = 0; head < queue.size() && routes.size() < kMaxRoutes; ++head) {
    Partial p = std::move(queue[head]);
    const auto& next = graph_->following(p.vertices.back());
    if (p.length >= need || next.empty() || p.vertices.size() >= 12) {
      Route r;
      r.vertices = std::move(p.vertices);
      routes.push_back(std::move(r));
      continue;
    }
    for (std::size_t n : next) {
      if (std::find(p.vertices.begin(), p.vertices.end(), n) != p.vertices.end()) continue;  // no loops
      if (queue.size() - head > kMaxOpen) break;
      Partial q{p.vertices, p.length + graph_->map().lanelets[graph_->at(n).lanelet].length};
      q.vertices.push_back(n);
      queue.push_back(std::move(q));
    }
  }
}

void LanePredictor::vehicle(const msgs::Object& o, const ObjectFilter::Vec& x, const msgs::ObjectList& all,
                            std::vector<Hypothesis>& out) {
  if (!graph_) return fallback(x, out);
  const double v = std::max(0.0, x(3));
  if (v < p_.standing_speed) {  // standing: it stays within the horizon
    Hypothesis h;
    h.probability = 1;
    h.model = "standing";
    for (double t = 0; t <= p_.horizon + 1e-9; t += p_.step) h.points.push_back({t, x(0), x(1), x(2), 0});
    out.push_back(std::move(h));
    return;
  }
  const msgs::Point2 here{x(0), x(1)};
  auto matches = map::nearest_lanelets(*graph_, here, x(2), {.max_distance = p_.match_distance, .heading_weight = 2.0, .max_results = 4});
  std::vector<Route> routes;
  const double need = v * p_.horizon + 20;
  for (const auto& m : matches) {
    if (m.heading_error > p_.match_heading) continue;
    std::vector<Route> more;
    routes_from(m.vertex, std::max(0.0, m.arc.s), need, more);
    for (auto& r : more) {
      // The same way ahead from two matches (the approach lanelet and the junction's): once.
      const auto same_way = [&](const Route& q) {
        const auto& a = q.vertices.size() >= r.vertices.size() ? q.vertices : r.vertices;
        const auto& b = q.vertices.size() >= r.vertices.size() ? r.vertices : q.vertices;
        return std::equal(b.rbegin(), b.rend(), a.rbegin()) ||
               std::search(a.begin(), a.end(), b.begin(), b.end()) != a.end();
      };
      if (!std::any_of(routes.begin(), routes.end(), same_way)) routes.push_back(std::move(r));
    }
  }
  if (routes.empty()) return fallback(x, out);
  const auto& map = graph_->map();
  double total = 0;
  for (auto& r : routes) {
    for (std::size_t vtx : r.vertices) {
      const auto& ll = map.lanelets[graph_->at(vtx).lanelet];
      const double limit = graph_->rules().speed_limit(map, ll);
      auto c = ll.centerline;
      if (graph_->at(vtx).inverted) std::reverse(c.begin(), c.end());
      for (const auto& pt : c) {
        if (!r.line.empty() && std::hypot(pt.x - r.line.back().x, pt.y - r.line.back().y) < 1e-3) continue;
        r.line.push_back(pt);
        r.limit.push_back(limit);
      }
    }
    if (r.line.size() < 2) continue;
    // Past the route's end (a dead end, or the search's limit) straight on, so nothing
    // steers back towards its last point.
    {
      const auto& a = r.line[r.line.size() - 2];
      const auto& b = r.line.back();
      const double len = std::hypot(b.x - a.x, b.y - a.y);
      if (len > 1e-6) {
        const double ext = v * p_.horizon + 10;
        r.line.push_back({b.x + (b.x - a.x) / len * ext, b.y + (b.y - a.y) / len * ext});
        r.limit.push_back(r.limit.back());
      }
    }
    r.s = map::arc_lengths(r.line);
    // The speed it may have at each point: the limit, the curve speed, and what braking at
    // idm_decel allows for the curves further on.
    r.allowed.assign(r.line.size(), 0.0);
    for (std::size_t i = r.line.size(); i-- > 0;) {
      const double ds = 2.0;
      const double kappa = std::abs(wrap(heading_at(r.line, r.s, r.s[i] + ds) - heading_at(r.line, r.s, r.s[i] - ds)) / (2 * ds));
      double vmax = std::min(r.limit[i], kappa > 1e-3 ? std::max(2.0, std::sqrt(p_.lat_accel / kappa)) : r.limit[i]);
      if (i + 1 < r.line.size())
        vmax = std::min(vmax, std::sqrt(r.allowed[i + 1] * r.allowed[i + 1] + 2 * p_.idm_decel * (r.s[i + 1] - r.s[i])));
      r.allowed[i] = vmax;
    }
    const auto arc = map::project(r.line, here);
    const double dpsi = wrap(x(2) - arc.heading);
    const double expected_rate = wrap(heading_at(r.line, r.s, arc.s + v * p_.preview) - heading_at(r.line, r.s, arc.s)) / p_.preview;
    const double zo = arc.d / p_.sigma_offset, zh = dpsi / p_.sigma_heading, zw = (x(4) - expected_rate) / p_.sigma_yaw_rate;
    // Prior: the less a route turns in all, the likelier (straight on before a turn).
    const double turn = std::abs(wrap(heading_at(r.line, r.s, r.s.back()) - arc.heading));
    r.likelihood = std::exp(-0.5 * (zo * zo + zh * zh + zw * zw) - turn / p_.turn_prior);
    total += r.likelihood;
  }
  if (!(total > 1e-300)) return fallback(x, out);
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < routes.size(); ++i)
    if (routes[i].line.size() >= 2) order.push_back(i);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return routes[a].likelihood > routes[b].likelihood; });
  if (order.size() > p_.max_hypotheses) order.resize(p_.max_hypotheses);
  std::vector<std::size_t> kept;
  double kept_total = 0;
  for (std::size_t i : order)
    if (routes[i].likelihood / total >= p_.min_probability || kept.empty()) {
      kept.push_back(i);
      kept_total += routes[i].likelihood;
    }
  for (std::size_t i : kept) {
    Hypothesis h;
    h.probability = routes[i].likelihood / kept_total;
    h.vertices = routes[i].vertices;
    h.model = "lane";
    follow(o, x, routes[i], all, h);
    out.push_back(std::move(h));
  }
}

void LanePredictor::follow(const msgs::Object& o, const ObjectFilter::Vec& x, const Route& r, const msgs::ObjectList& all,
                           Hypothesis& h) const {
  const double length = o.extent.x > 0.5 ? o.extent.x : 4.5;
  const double wheelbase = std::clamp(0.6 * length, 1.0, 6.0);
  double px = x(0), py = x(1), psi = x(2), v = std::max(0.0, x(3));
  const double v_start = v;
  const auto start = map::project(r.line, {px, py});
  // The nearest object ahead on this route, moving along it at its speed (constant).
  double lead_s = INFINITY, lead_v = 0, lead_half = 0;
  for (const auto& other : all.objects) {
    if (other.id == o.id || !std::isfinite(other.position.x) || !std::isfinite(other.position.y)) continue;
    if (std::hypot(other.position.x - px, other.position.y - py) > v * p_.horizon + 30) continue;
    const auto a = map::project(r.line, {other.position.x, other.position.y});
    if (std::abs(a.d) > p_.leader_lateral || a.s <= start.s + 0.5 || a.s >= lead_s) continue;
    if (a.s >= r.s.back() - 0.1 && std::abs(a.d) > 0.5) continue;  // beyond the route's end, off it
    lead_s = a.s;
    lead_v = std::max(0.0, other.velocity * std::cos(wrap(other.heading - a.heading)));
    lead_half = 0.5 * (other.extent.x > 0.1 ? other.extent.x : 4.5);
  }
  const auto [n, every, dt] = steps();
  for (int k = 0; k <= n; ++k) {
    const double t = k * dt;
    if (k % every == 0) h.points.push_back({t, px, py, psi, v});
    const auto arc = map::project(r.line, {px, py});
    // Lateral: Stanley on the centre line with the route's curvature as feed-forward.
    const double ds = 2.0;
    const double kappa = wrap(heading_at(r.line, r.s, arc.s + ds) - heading_at(r.line, r.s, arc.s - ds)) / (2 * ds);
    double delta = wrap(arc.heading - psi) - std::atan(p_.stanley_k * arc.d / (p_.stanley_soft + v)) + std::atan(wheelbase * kappa);
    delta = std::clamp(delta, -p_.max_steer, p_.max_steer);
    // Longitudinal: IDM towards the speed it had, within what the route allows here (limit,
    // curve speed, braking for the curves ahead); a car seen braking keeps braking a while.
    const double v0 = std::min(std::max(v_start, p_.standing_speed), r.allowed[index_at(r.s, arc.s)]);
    const double gap = std::isfinite(lead_s) ? lead_s + lead_v * t - arc.s - 0.5 * length - lead_half : INFINITY;
    double a = idm_accel(p_, v, v0, gap, v - lead_v);
    if (x(5) < -0.5 && t < p_.braking_memory) a = std::min(a, x(5));
    psi = wrap(psi + v * std::tan(delta) / wheelbase * dt);
    px += v * std::cos(psi) * dt;
    py += v * std::sin(psi) * dt;
    v = std::max(0.0, v + a * dt);
  }
}

void LanePredictor::pedestrian(const msgs::Object& o, const ObjectFilter::Vec& x, std::vector<Hypothesis>& out) {
  // The nearest crosswalk within reach, if any: crossing it is one hypothesis, walking on as now the other.
  const msgs::Point2 here{x(0), x(1)};
  const map::Lanelet* best = nullptr;
  double best_d = p_.crosswalk_distance;
  map::ArcCoordinates best_arc;
  for (std::size_t i : crosswalks_) {
    const auto& ll = map_->lanelets[i];
    const auto arc = map::project(ll.centerline, here);
    const double len = ll.length;
    // Distance to the crosswalk's centre segment, its ends included.
    const double d = arc.s <= 0 || arc.s >= len ? std::min(std::hypot(here.x - ll.centerline.front().x, here.y - ll.centerline.front().y),
                                                          std::hypot(here.x - ll.centerline.back().x, here.y - ll.centerline.back().y))
                                                : std::abs(arc.d);
    if (d < best_d) best = &ll, best_d = d, best_arc = arc;
  }
  if (!best) return fallback(x, out);
  const double v = std::max(0.0, x(3));
  // The crossing direction nearer the pedestrian's heading (standing: towards the far end).
  const auto& c = best->centerline;
  const double along = std::atan2(c.back().y - c.front().y, c.back().x - c.front().x);
  const bool forward = v >= p_.standing_speed ? std::cos(wrap(x(2) - along)) >= 0 : best_arc.s < 0.5 * best->length;
  const double dir = forward ? along : wrap(along + M_PI);
  const msgs::Point2 far = forward ? c.back() : c.front();
  // Already at or past its far end: nothing left to cross.
  if ((far.x - here.x) * std::cos(dir) + (far.y - here.y) * std::sin(dir) < 0.5) return fallback(x, out);
  const double aligned = std::cos(wrap(x(2) - dir));
  const double p_cross = v < p_.standing_speed ? 0.5 : aligned > 0.5 ? 0.7 : 0.3;
  Hypothesis h;
  h.probability = p_cross;
  h.model = "crosswalk";
  const msgs::Point2 goal = far;
  const double speed = std::max(v, p_.walk_speed);
  double px = here.x, py = here.y;
  for (double t = 0; t <= p_.horizon + 1e-9; t += p_.step) {
    const double dx = goal.x - px, dy = goal.y - py, dist = std::hypot(dx, dy);
    const double heading = dist > 1e-6 ? std::atan2(dy, dx) : dir;
    h.points.push_back({t, px, py, heading, dist > 0.05 ? speed : 0.0});
    const double stepd = std::min(dist, speed * p_.step);
    if (dist > 1e-6) px += dx / dist * stepd, py += dy / dist * stepd;
  }
  out.push_back(std::move(h));
  fallback(x, out, 1 - p_cross);
}

}  // namespace onestack::plugins::lane_prediction
