// World and traffic. Vehicles and cyclists follow lanelet routes under the intelligent
// driver model (Treiber et al. 2000; shared/reference/algorithms/prediction.md) with the
// ego, the other actors, red lights' stop lines and right-of-way waits as leaders; they
// change lanes by MOBIL (Kesting, Treiber, Helbing 2007: incentive a~c - a_c + p (a~n - a_n)
// above a threshold, new follower's deceleration within a safe bound) or on the scenario's
// cue (a cut-in), and brake to a standstill on cue. At junctions without lights they yield
// by right of way: the map's right_of_way / yield roles, else the vehicle from the right
// (from the left in left-hand traffic) goes first, and nobody enters a junction lanelet
// another participant occupies. Pedestrians walk their paths; traffic lights cycle.
#include <algorithm>

#include "onestack/map/map_queries.hpp"
#include "sim_components.hpp"

namespace onestack::sim {

namespace {
using msgs::Point2;
}  // namespace

rt::ParamSchema SimWorld::schema() {
  rt::ParamSchema s;
  add_scenario_params(s, false);
  s.add_double("rate_hz", 20, "Hz", "world update rate", 1, 200)
      .add_double("ego_length", 4.6, "m", "ego length as a leader when no vehicle file is given", 1, 30)
      .add_string("vehicle", "", "vehicle file: the ego's length and body centre (set by `onestack scenario run`)")
      .add_double("mobil_politeness", 0.3, "", "MOBIL politeness factor p", 0, 1)
      .add_double("mobil_threshold", 0.1, "m/s^2", "MOBIL change threshold (Kesting et al.: 0.1)", 0, 5)
      .add_double("mobil_safe_decel", 4.0, "m/s^2", "deceleration the new follower may be asked for (Kesting et al.: 4)", 0.5, 10)
      .add_double("mobil_keep_lane_bias", 0.3, "m/s^2", "bias towards the outer lane, keep right / left (Kesting et al.: 0.3)", 0, 2);
  return s;
}

void SimWorld::configure(rt::Context& ctx) {
  ctx_ = &ctx;
  scenario_ = load_scenario(ctx);
  dt_ = 1.0 / ctx.params().get_double("rate_hz");
  ego_length_ = ctx.params().get_double("ego_length");
  if (!ctx.params().get_string("vehicle").empty()) {
    const auto v = load_vehicle(ctx);
    ego_length_ = v.length;
    ego_ahead_ = v.reference_to_center();
  }
  politeness_ = ctx.params().get_double("mobil_politeness");
  change_threshold_ = ctx.params().get_double("mobil_threshold");
  safe_decel_ = ctx.params().get_double("mobil_safe_decel");
  keep_lane_bias_ = ctx.params().get_double("mobil_keep_lane_bias");
  right_hand_ = scenario_.rules == "de";
  map_in_ = ctx.reader<map::LaneletMap>(topics::kMap);
  ego_in_ = ctx.reader<msgs::Pose>(kGroundTruth);
  objects_out_ = ctx.writer<msgs::ObjectList>(kSimObjects, {.pool_slots = 4});
  spat_out_ = ctx.writer<msgs::V2xSpat>(topics::kV2xSpat);
  ctx.set_default_trigger(rt::Trigger::periodic(1.0 / dt_));
}

void SimWorld::start() {
  built_ = false;
  actors_.clear();
  lights_.clear();
}

bool SimWorld::moving(const ActorState& a) const {
  return a.spec.type == scenario::Actor::Type::kVehicle || a.spec.type == scenario::Actor::Type::kCyclist;
}

void SimWorld::set_path(ActorState& a, std::vector<Point2> path) const {
  a.path = std::move(path);
  a.s_at.assign(a.path.size(), 0);
  for (std::size_t i = 1; i < a.path.size(); ++i)
    a.s_at[i] = a.s_at[i - 1] + std::hypot(a.path[i].x - a.path[i - 1].x, a.path[i].y - a.path[i - 1].y);
}

bool SimWorld::set_route(ActorState& a, std::size_t from, const std::vector<std::size_t>& stops) const {
  if (stops.empty()) return false;
  std::vector<std::size_t> via(stops.begin(), stops.end() - 1);
  // In lane if possible; else with the lane changes the route needs (driven where the route's
  // centreline crosses over).
  auto route = graph_->shortest_path(from, stops.back(), via, false);
  if (!route) route = graph_->shortest_path(from, stops.back(), via, true);
  if (!route) return false;
  set_path(a, map::route_centerline(*graph_, *route));
  a.route.clear();
  a.entry_s.clear();
  double s = 0;
  for (const auto& st : route->steps) {
    a.route.push_back(*graph_->vertex(map_->lanelets[st.vertex.lanelet].id, st.vertex.inverted));
    a.entry_s.push_back(s);
    s += map_->lanelets[st.vertex.lanelet].length;
  }
  a.goal_vertex = stops.back();
  return true;
}

void SimWorld::follow_lane(ActorState& a, std::size_t from, double length) const {
  std::vector<std::size_t> chain{from};
  double total = map_->lanelets[graph_->at(from).lanelet].length;
  while (total < length) {
    const auto& next = graph_->following(chain.back());
    if (next.empty()) break;
    // The straightest successor.
    const auto& cl = map_->lanelets[graph_->at(chain.back()).lanelet].centerline;
    const double h = cl.size() >= 2 ? std::atan2(cl.back().y - cl[cl.size() - 2].y, cl.back().x - cl[cl.size() - 2].x) : 0;
    std::size_t best = next.front();
    double best_turn = INFINITY;
    for (auto v : next) {
      auto c = map_->lanelets[graph_->at(v).lanelet].centerline;
      if (graph_->at(v).inverted) std::reverse(c.begin(), c.end());
      const double turn = c.size() >= 2 ? std::abs(wrap_angle(std::atan2(c.back().y - c.front().y, c.back().x - c.front().x) - h)) : 0;
      if (turn < best_turn) best_turn = turn, best = v;
    }
    if (std::find(chain.begin(), chain.end(), best) != chain.end()) break;  // a loop (roundabout)
    chain.push_back(best);
    total += map_->lanelets[graph_->at(best).lanelet].length;
  }
  map::RoutePath rp;
  for (auto v : chain) rp.steps.push_back({graph_->at(v), map::LaneChange::kNone});
  set_path(a, map::route_centerline(*graph_, rp));
  a.route = chain;
  a.entry_s.clear();
  double s = 0;
  for (auto v : chain) {
    a.entry_s.push_back(s);
    s += map_->lanelets[graph_->at(v).lanelet].length;
  }
}

void SimWorld::build_actors() {
  graph_ = std::make_unique<map::RoutingGraph>(*map_, map::TrafficRules(scenario_.rules, map::Participant::kVehicle));
  polygons_.assign(graph_->size(), {});
  for (std::size_t v = 0; v < graph_->size(); ++v) {
    const auto& l = map_->lanelets[graph_->at(v).lanelet];
    polygons_[v] = map_->polygon(l.left, l.right);
  }
  lit_.assign(map_->lanelets.size(), false);
  for (std::size_t i = 0; i < map_->lanelets.size(); ++i) lit_[i] = map::has_traffic_light(*map_, i);
  for (const auto& spec : scenario_.actors) {
    ActorState a;
    a.spec = spec;
    if (moving(a)) {
      auto from = map::nearest_lanelets(*graph_, {spec.start.x, spec.start.y}, spec.start.yaw);
      std::vector<std::size_t> stops;
      bool ok = !from.empty();
      for (const auto& goal : spec.path) {
        auto m = map::nearest_lanelets(*graph_, goal, 0, {.max_distance = 5, .heading_weight = 0, .max_results = 1});
        if (m.empty()) ok = false;
        else stops.push_back(m.front().vertex);
      }
      if (!ok || !set_route(a, from.front().vertex, stops)) {
        ctx_->log().warn("actor '{}': no lane route to its goal, driving straight", spec.id);
        set_path(a, {{spec.start.x, spec.start.y},
                     {spec.start.x + 300 * std::cos(spec.start.yaw), spec.start.y + 300 * std::sin(spec.start.yaw)}});
      }
      if (!a.path.empty()) a.s = std::max(0.0, map::project(a.path, {spec.start.x, spec.start.y}).s);
      a.v = spec.initial_speed;
    } else if (spec.type == scenario::Actor::Type::kPedestrian) {
      set_path(a, spec.path);
    }
    a.x = spec.start.x, a.y = spec.start.y, a.yaw = spec.start.yaw;
    place(a);
    actors_.push_back(std::move(a));
  }
  for (const auto& r : map_->regulatory)
    if (auto sl = map_->stop_line(r)) lights_.push_back({r.id, sl->first, sl->second});
  built_ = true;
}

void SimWorld::place(ActorState& a) const {
  if (a.path.size() < 2) return;
  const double s = std::clamp(a.s, 0.0, a.s_at.back());
  std::size_t i = std::upper_bound(a.s_at.begin(), a.s_at.end(), s) - a.s_at.begin();
  i = std::clamp<std::size_t>(i, 1, a.path.size() - 1);
  const auto& p = a.path[i - 1];
  const auto& q = a.path[i];
  const double seg = std::max(1e-9, a.s_at[i] - a.s_at[i - 1]);
  const double t = (s - a.s_at[i - 1]) / seg;
  a.x = p.x + t * (q.x - p.x);
  a.y = p.y + t * (q.y - p.y);
  a.yaw = std::atan2(q.y - p.y, q.x - p.x);
}

std::size_t SimWorld::current_vertex(const ActorState& a) const {
  std::size_t k = 0;
  while (k + 1 < a.entry_s.size() && a.entry_s[k + 1] <= a.s) ++k;
  return k;
}

// The nearest participant ahead on `path` from arc length s (within 2 m of it), and red
// lights' stop lines.
SimWorld::Lead SimWorld::leader(const ActorState& self, const std::vector<Point2>& path, double s, double t) const {
  Lead best;
  const auto& sp = self.spec;
  auto consider = [&](double x, double y, double length, double v) {
    const auto c = map::project(path, {x, y});
    const double ds = c.s - s;
    if (std::abs(c.d) > 2.0 || ds <= 0) return;
    const double g = ds - (sp.length + length) / 2;
    if (g < best.gap) best.gap = g, best.v = v;
  };
  if (ego_) consider(ego_x(), ego_y(), ego_length_, ego_->linear_velocity.x);
  for (const auto& o : actors_)
    if (&o != &self && !o.done && o.present) consider(o.x, o.y, o.spec.length, o.v);
  for (const auto& l : lights_) {
    const std::string st = scenario_.light_state(l.id, t);
    if (st == "green") continue;
    consider((l.a.x + l.b.x) / 2, (l.a.y + l.b.y) / 2, 0.0, 0.0);
  }
  return best;
}

double SimWorld::idm(const scenario::Actor& sp, double v, const Lead& l) const {
  const double v0 = std::max(0.1, sp.speed), b = sp.idm_decel, am = sp.idm_accel;
  double acc = am * (1 - std::pow(v / v0, 4));
  if (std::isfinite(l.gap)) {
    const double s_star = sp.idm_min_gap + std::max(0.0, v * sp.idm_time_gap + v * (v - l.v) / (2 * std::sqrt(am * b)));
    acc -= am * std::pow(s_star / std::max(0.1, l.gap), 2);
  }
  return std::max(acc, -9.0);
}

// The gap to where the actor must wait for a participant with right of way (INFINITY: go).
double SimWorld::yield_gap(ActorState& a, double t) const {
  if (!a.spec.yields || a.route.empty() || t < a.ignore_yield_until) return INFINITY;
  const double front = a.s + a.spec.length / 2;
  const auto& g = *graph_;
  for (std::size_t j = current_vertex(a) + 1; j < a.route.size(); ++j) {
    const double entry = a.entry_s[j];
    if (entry - front > 30) break;
    if (entry - front < 0.5) continue;  // committed
    const std::size_t vj = a.route[j], va = a.route[j - 1];
    const auto& conflicts = g.conflicting(vj);
    if (conflicts.empty() || lit_[g.at(va).lanelet] || lit_[g.at(vj).lanelet]) continue;
    const double t_a = (entry - front) / std::max(a.v, 1.0);
    const Point2 at = a.path[std::min<std::size_t>(a.path.size() - 1, std::upper_bound(a.s_at.begin(), a.s_at.end(), entry) - a.s_at.begin())];
    const double heading = a.yaw;
    // Right of way from the map: is this approach a yield or a right_of_way lanelet?
    auto role = [&](std::size_t v) { return map::right_of_way_role(*map_, g.at(v).lanelet); };
    auto approach_role = [&](std::size_t before, std::size_t at) { return map::approach_role(role(before), role(at)); };
    const int mine = approach_role(va, vj);
    auto has_priority = [&](double px, double py, int theirs) {
      if (mine != theirs) return theirs > mine;
      const double cross = std::cos(heading) * (py - at.y) - std::sin(heading) * (px - at.x);
      return right_hand_ ? cross < 0 : cross > 0;  // from the right (left-hand traffic: the left)
    };
    bool wait = false;
    // Other actors on or approaching a conflicting lanelet.
    for (const auto& b : actors_) {
      if (&b == &a || b.done || !moving(b) || b.route.empty()) continue;
      const double bf = b.s + b.spec.length / 2, br = b.s - b.spec.length / 2;
      for (std::size_t k = current_vertex(b); k < b.route.size() && !wait; ++k) {
        if (b.entry_s[k] - bf > 30) break;
        if (std::find(conflicts.begin(), conflicts.end(), b.route[k]) == conflicts.end()) continue;
        const double len = map_->lanelets[g.at(b.route[k]).lanelet].length;
        if (br > b.entry_s[k] + len) continue;  // already through
        const bool inside = bf >= b.entry_s[k];
        const double t_b = inside ? 0 : (b.entry_s[k] - bf) / std::max(b.v, 0.5);
        const int theirs = k > 0 ? approach_role(b.route[k - 1], b.route[k]) : role(b.route[k]);
        if (inside || (t_b < t_a + 2.5 && has_priority(b.x, b.y, theirs))) wait = true;
      }
      if (wait) break;
    }
    // The ego: where its constant-velocity motion enters a conflicting lanelet.
    if (!wait && ego_) {
      const double ex = ego_x(), ey = ego_y(), eyaw = ego_->pose.orientation.yaw(),
                   ev = std::abs(ego_->linear_velocity.x);
      for (double tt = 0; tt <= 6.0 && !wait; tt += 0.25) {
        const Point2 p{ex + ev * tt * std::cos(eyaw), ey + ev * tt * std::sin(eyaw)};
        for (auto c : conflicts) {
          if (!map::point_in_polygon(polygons_[c], p)) continue;
          if (std::abs(wrap_angle(eyaw - map::project(map_->lanelets[g.at(c).lanelet].centerline, p).heading)) > M_PI / 2 && !g.at(c).inverted)
            continue;  // not driving along it
          if (tt == 0 || (tt < t_a + 2.5 && has_priority(ex, ey, role(c)))) wait = true;
          break;
        }
        if (ev < 0.1) break;
      }
    }
    if (!wait) continue;
    // Courtesy against deadlocks: after 6 s of waiting at a standstill, go.
    if (a.v < 0.1) {
      if (a.waiting_since < 0) a.waiting_since = t;
      if (t - a.waiting_since > 6) {
        a.ignore_yield_until = t + 4;
        a.waiting_since = -1;
        return INFINITY;
      }
    }
    return entry - 0.5 - front;
  }
  a.waiting_since = -1;
  return INFINITY;
}

// A lane change to the neighbour lane: MOBIL's decision (forced = 0) or on cue (+1 left,
// -1 right). The new path runs diagonally to the neighbour's centreline over max(12 m, 2.5 s).
void SimWorld::lane_change(ActorState& a, double t, int forced) const {
  if (a.route.empty()) return;
  const auto& g = *graph_;
  const std::size_t cv = a.route[current_vertex(a)];
  if (!forced && (!g.conflicting(cv).empty() || t - a.last_lane_change < 5)) return;
  const double a_cur = idm(a.spec, a.v, leader(a, a.path, a.s, t));
  for (int side : {1, -1}) {
    if (forced && side != forced) continue;
    const auto nv = side > 0 ? g.left(cv) : g.right(cv);
    if (!nv || (!forced && !g.conflicting(*nv).empty())) continue;
    ActorState cand = a;
    // The new lane's route to the goal without lane changes; failing that (an overtake: the
    // goal lies in the old lane), follow the new lane for 300 m and let MOBIL bring it back.
    const bool in_lane = (!g.shortest_path(*nv, a.goal_vertex, {}, false) ? false : set_route(cand, *nv, {a.goal_vertex}));
    if (!in_lane) {
      if (forced) {
        if (!set_route(cand, *nv, {a.goal_vertex})) continue;
      } else {
        follow_lane(cand, *nv, 300);
      }
    }
    cand.goal_vertex = a.goal_vertex;
    const double s_new = map::project(cand.path, {a.x, a.y}).s;
    const Lead lead_new = leader(a, cand.path, s_new, t);
    const double a_new = idm(a.spec, a.v, lead_new);
    // The new follower: the nearest participant behind on the new lane.
    double back_gap = INFINITY, back_v = 0;
    const scenario::Actor* back_spec = nullptr;
    auto behind = [&](double x, double y, double length, double v, const scenario::Actor* spec) {
      const auto c = map::project(cand.path, {x, y});
      if (std::abs(c.d) > 2.0 || c.s >= s_new) return;
      const double gap = s_new - c.s - (a.spec.length + length) / 2;
      if (gap < back_gap) back_gap = gap, back_v = v, back_spec = spec;
    };
    if (ego_) behind(ego_x(), ego_y(), ego_length_, ego_->linear_velocity.x, nullptr);
    for (const auto& o : actors_)
      if (&o != &a && !o.done) behind(o.x, o.y, o.spec.length, o.v, &o.spec);
    static const scenario::Actor kDefaultFollower{};
    const scenario::Actor& fs = back_spec ? *back_spec : kDefaultFollower;
    double follower_gain = 0;
    if (std::isfinite(back_gap)) {
      if (back_gap < 1.0 && !forced) continue;
      const double an_new = idm(fs, back_v, {back_gap, a.v});
      if (an_new < -safe_decel_ && !forced) continue;  // unsafe for the new follower
      const double an_old = idm(fs, back_v, {lead_new.gap + back_gap + a.spec.length, lead_new.v});
      follower_gain = an_new - an_old;
    }
    const bool outward = right_hand_ ? side < 0 : side > 0;
    const double incentive = a_new - a_cur + politeness_ * follower_gain + (outward ? keep_lane_bias_ : -keep_lane_bias_);
    if (!forced && incentive <= change_threshold_) continue;
    // Go: a diagonal from here to the neighbour's centreline, then the new route.
    const double along = std::max(12.0, 2.5 * a.v);
    if (cand.s_at.empty() || cand.s_at.back() < s_new + along + 1) continue;
    ActorState end = cand;
    end.s = s_new + along;
    place(end);
    std::vector<Point2> path{{a.x, a.y}, {end.x, end.y}};
    for (std::size_t i = 0; i < cand.path.size(); ++i)
      if (cand.s_at[i] > s_new + along + 0.01) path.push_back(cand.path[i]);
    const auto route = cand.route;
    auto entry = cand.entry_s;
    // Arc lengths past the diagonal move by the difference between it and the lane's stretch.
    const double shift = s_new + along - std::hypot(end.x - a.x, end.y - a.y);
    set_path(a, std::move(path));
    a.route = route;
    a.goal_vertex = cand.goal_vertex;
    a.entry_s.clear();
    for (double e : entry) a.entry_s.push_back(std::max(0.0, e - shift));
    a.s = 0;
    a.last_lane_change = t;
    ctx_->log().debug("actor '{}' changes lane {} at {:.1f} s", a.spec.id, side > 0 ? "left" : "right", t);
    return;
  }
}

void SimWorld::step() {
  if (!map_) map_ = map_in_->latest();
  if (!map_) {
    ctx_->status().warn("waiting for the map");
    return;
  }
  if (!built_) build_actors();
  ego_ = ego_in_->latest();
  const double t = rt::to_seconds(ctx_->now());
  for (auto& a : actors_) {
    if (a.done) continue;
    if (a.spec.type == scenario::Actor::Type::kReplay) {
      // Along the recording (linear between states); absent before its first and after its
      // last state, as CommonRoad's obstacles.
      const auto& tr = a.spec.trajectory;
      a.present = t >= tr.front().t - 1e-9 && t <= tr.back().t + 1e-9;
      if (!a.present) continue;
      std::size_t k = 0;
      while (k + 1 < tr.size() && tr[k + 1].t < t) ++k;
      const auto& p = tr[k];
      const auto& q = tr[std::min(k + 1, tr.size() - 1)];
      const double u = q.t > p.t ? std::clamp((t - p.t) / (q.t - p.t), 0.0, 1.0) : 0.0;
      a.x = p.x + u * (q.x - p.x);
      a.y = p.y + u * (q.y - p.y);
      a.yaw = p.yaw + u * wrap_angle(q.yaw - p.yaw);
      a.v = p.v + u * (q.v - p.v);
      continue;
    }
    if (!a.started) {
      bool go = t >= a.spec.trigger_s;
      if (go && a.spec.trigger_ego_within_m > 0)
        go = ego_ && std::hypot(ego_x() - a.x, ego_y() - a.y) <= a.spec.trigger_ego_within_m;
      if (!go) continue;
      a.started = true;
    }
    if (moving(a)) {
      if (a.spec.lane_change_at_s >= 0 && t >= a.spec.lane_change_at_s && a.last_lane_change < a.spec.lane_change_at_s) {
        lane_change(a, t, a.spec.lane_change_to);
        if (a.last_lane_change < a.spec.lane_change_at_s)
          ctx_->log().warn("actor '{}': the lane change to the {} at {:.1f} s is not possible here (no such lane, or too little road)",
                           a.spec.id, a.spec.lane_change_to > 0 ? "left" : "right", t);
        a.last_lane_change = std::max(a.last_lane_change, a.spec.lane_change_at_s);  // once, done or not
      } else if (a.spec.mobil && a.v > 1) {
        lane_change(a, t, 0);
      }
      if (a.spec.brake_at_s >= 0 && t >= a.spec.brake_at_s) {
        a.a = a.v > 0 ? -a.spec.brake_decel : 0;
      } else {
        Lead l = leader(a, a.path, a.s, t);
        const double wait = yield_gap(a, t);
        if (wait < l.gap) l = {wait, 0};
        a.a = idm(a.spec, a.v, l);
      }
      const double v = std::max(0.0, a.v + a.a * dt_);
      a.s += 0.5 * (a.v + v) * dt_;
      a.v = v;
    } else if (a.spec.type == scenario::Actor::Type::kPedestrian) {
      a.v = a.spec.speed;
      a.s += a.v * dt_;
    }
    if (!a.s_at.empty() && a.s >= a.s_at.back()) {
      a.s = a.s_at.back();
      a.v = 0;
      if (moving(a)) a.done = true;  // left the scene
    }
    place(a);
  }
  auto list = objects_out_.loan();
  if (!list) {
    ctx_->status().warn("object-list pool exhausted: a reader holds every slot");
    return;
  }
  list->stamp = ctx_->now();
  list->objects.clear();
  for (std::size_t i = 0; i < actors_.size(); ++i) {
    const auto& a = actors_[i];
    if (a.done || !a.present) continue;
    msgs::Object o;
    o.id = i + 1;
    using T = scenario::Actor::Type;
    o.classification = a.spec.type == T::kPedestrian     ? msgs::ObjectClass::kPedestrian
                       : a.spec.type == T::kCyclist      ? msgs::ObjectClass::kBicycle
                       : a.spec.type == T::kStaticObject ? msgs::ObjectClass::kUnknown
                                                         : msgs::ObjectClass::kCar;
    if (a.spec.type == T::kReplay) {
      const auto& c = a.spec.replay_class;
      o.classification = c == "truck"        ? msgs::ObjectClass::kTruck
                         : c == "bus"        ? msgs::ObjectClass::kBus
                         : c == "motorcycle" ? msgs::ObjectClass::kMotorcycle
                         : c == "bicycle"    ? msgs::ObjectClass::kBicycle
                         : c == "pedestrian" ? msgs::ObjectClass::kPedestrian
                                             : msgs::ObjectClass::kCar;  // unknown movers count as vehicles
    }
    o.class_confidence = 1;
    o.position = {a.x, a.y, a.spec.height / 2};
    o.extent = {a.spec.length, a.spec.width, a.spec.height};
    o.heading = a.yaw;
    o.velocity = a.v;
    o.acceleration = a.a;
    list->objects.push_back(std::move(o));
  }
  objects_out_.publish(std::move(list));
  msgs::V2xSpat spat;
  spat.stamp = ctx_->now();
  for (const auto& l : lights_) {
    const std::string st = scenario_.light_state(l.id, t);
    msgs::SignalState s;
    s.signal_group = static_cast<std::uint32_t>(l.id);
    s.phase = st == "red" ? msgs::SignalState::Phase::kRed
              : st == "amber" ? msgs::SignalState::Phase::kAmber
              : st == "red_amber" ? msgs::SignalState::Phase::kRedAmber
                                  : msgs::SignalState::Phase::kGreen;
    spat.signals.push_back(s);
  }
  spat_out_.publish(std::move(spat));
  ctx_->status().report(rt::Level::kOk, "running", {{"actors", std::to_string(actors_.size())}});
}

}  // namespace onestack::sim
