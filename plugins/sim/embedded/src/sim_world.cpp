// World and traffic: parked cars, vehicles that follow lanelet routes under the intelligent
// driver model (Treiber et al. 2000; see shared/reference/algorithms/prediction.md),
// pedestrians walking their paths, and traffic lights cycling through their phases.
#include <algorithm>

#include "onestack/map/map_queries.hpp"
#include "sim_components.hpp"

namespace onestack::sim {

rt::ParamSchema SimWorld::schema() {
  rt::ParamSchema s;
  add_scenario_params(s, false);
  s.add_double("rate_hz", 20, "Hz", "world update rate", 1, 200);
  s.add_double("ego_length", 4.6, "m", "ego length used as a leader by the IDM vehicles", 1, 30);
  return s;
}

void SimWorld::configure(rt::Context& ctx) {
  ctx_ = &ctx;
  scenario_ = load_scenario(ctx);
  dt_ = 1.0 / ctx.params().get_double("rate_hz");
  ego_length_ = ctx.params().get_double("ego_length");
  map_in_ = ctx.reader<map::LaneletMap>(topics::kMap);
  ego_in_ = ctx.reader<msgs::Pose>(kGroundTruth);
  objects_out_ = ctx.writer<msgs::ObjectList>(kSimObjects, {.pool_slots = 4});
  spat_out_ = ctx.writer<msgs::V2xSpat>(topics::kV2xSpat);
  ctx.set_default_trigger(rt::Trigger::periodic(1.0 / dt_));
}

void SimWorld::start() {
  built_ = false;
  actors_.clear();
}

void SimWorld::build_actors() {
  map::RoutingGraph g(*map_, map::TrafficRules(scenario_.rules, map::Participant::kVehicle));
  for (const auto& spec : scenario_.actors) {
    ActorState a;
    a.spec = spec;
    if (spec.type == scenario::Actor::Type::kVehicle) {
      auto from = map::nearest_lanelets(g, {spec.start.x, spec.start.y}, spec.start.yaw);
      std::vector<std::size_t> stops;
      bool ok = !from.empty();
      for (const auto& goal : spec.path) {
        auto m = map::nearest_lanelets(g, goal, 0, {.max_distance = 5, .heading_weight = 0, .max_results = 1});
        if (m.empty()) ok = false;
        else stops.push_back(m.front().vertex);
      }
      std::optional<map::RoutePath> route;
      if (ok) {
        std::vector<std::size_t> via(stops.begin(), stops.end() - 1);
        route = g.shortest_path(from.front().vertex, stops.back(), via, false);
      }
      if (route) {
        a.path = map::route_centerline(g, *route);
      } else {
        ctx_->log().warn("actor '{}': no lane route to its goal, driving straight", spec.id);
        a.path = {{spec.start.x, spec.start.y},
                  {spec.start.x + 300 * std::cos(spec.start.yaw), spec.start.y + 300 * std::sin(spec.start.yaw)}};
      }
    } else if (spec.type == scenario::Actor::Type::kPedestrian) {
      a.path = spec.path;
    }
    a.s_at.assign(a.path.size(), 0);
    for (std::size_t i = 1; i < a.path.size(); ++i)
      a.s_at[i] = a.s_at[i - 1] + std::hypot(a.path[i].x - a.path[i - 1].x, a.path[i].y - a.path[i - 1].y);
    if (spec.type == scenario::Actor::Type::kVehicle && !a.path.empty())
      a.s = std::max(0.0, map::project(a.path, {spec.start.x, spec.start.y}).s);
    a.x = spec.start.x, a.y = spec.start.y, a.yaw = spec.start.yaw;
    if (spec.type == scenario::Actor::Type::kVehicle) a.v = spec.initial_speed;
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

double SimWorld::idm_accel(const ActorState& a, double t) const {
  const auto& sp = a.spec;
  double gap = INFINITY, lead_v = 0;
  auto consider = [&](double x, double y, double length, double v) {
    const auto c = map::project(a.path, {x, y});
    const double ds = c.s - a.s;
    if (std::abs(c.d) > 2.0 || ds <= 0) return;
    const double g = ds - (sp.length + length) / 2;
    if (g < gap) gap = g, lead_v = v;
  };
  if (auto ego = ego_in_->latest())
    consider(ego->pose.position.x, ego->pose.position.y, ego_length_, ego->linear_velocity.x);
  for (const auto& o : actors_)
    if (&o != &a && !o.done) consider(o.x, o.y, o.spec.length, o.v);
  for (const auto& l : lights_) {
    const std::string st = scenario_.light_state(l.id, t);
    if (st == "green") continue;
    consider((l.a.x + l.b.x) / 2, (l.a.y + l.b.y) / 2, 0.0, 0.0);
  }
  const double v0 = std::max(0.1, sp.speed), b = sp.idm_decel, am = sp.idm_accel;
  double acc = am * (1 - std::pow(a.v / v0, 4));
  if (std::isfinite(gap)) {
    const double s_star = sp.idm_min_gap + std::max(0.0, a.v * sp.idm_time_gap + a.v * (a.v - lead_v) / (2 * std::sqrt(am * b)));
    acc -= am * std::pow(s_star / std::max(0.1, gap), 2);
  }
  return std::max(acc, -9.0);
}

void SimWorld::step() {
  if (!map_) map_ = map_in_->latest();
  if (!map_) {
    ctx_->status().warn("waiting for the map");
    return;
  }
  if (!built_) build_actors();
  const double t = rt::to_seconds(ctx_->now());
  for (auto& a : actors_) {
    if (a.done || t < a.spec.trigger_s) continue;
    if (a.spec.type == scenario::Actor::Type::kVehicle) {
      a.a = idm_accel(a, t);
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
      if (a.spec.type == scenario::Actor::Type::kVehicle) a.done = true;  // left the scene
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
    if (a.done) continue;
    msgs::Object o;
    o.id = i + 1;
    o.classification = a.spec.type == scenario::Actor::Type::kPedestrian     ? msgs::ObjectClass::kPedestrian
                       : a.spec.type == scenario::Actor::Type::kStaticObject ? msgs::ObjectClass::kUnknown
                                                                             : msgs::ObjectClass::kCar;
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
