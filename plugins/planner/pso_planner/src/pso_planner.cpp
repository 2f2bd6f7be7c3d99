// PSO planner plugin (paper Sec. II-F; Ochs et al., arXiv 2404.02644; design in
// docs/pso_planner.md): the reference is the route's lane centre line, the driving area
// gives the free widths, the maneuver its limits and the required stop, prediction the
// object hypotheses over time, perception the costmap. The core (planner.hpp) plans; this
// file turns the stage's inputs into its scene and its best rollout into Curvepoints.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <optional>
#include <stdexcept>

#include "onestack/map/map_queries.hpp"
#include "onestack/map/routing_graph.hpp"
#include "onestack/stages/planner_stage.hpp"
#include "onestack/vehicles/vehicle.hpp"
#include "capture.hpp"
#include "planner.hpp"
#include "to_curvepoints.hpp"

namespace onestack::plugins {
namespace rt = onestack::runtime;
using msgs::Point2;

class PsoPlanner final : public stages::PlannerStage {
 public:
  static constexpr bool kReportsOwnStatus = true;  // the adapter keeps this plan's status (a fallback's WARN)
  static rt::ParamSchema schema() {
    rt::ParamSchema s;
    s.add_string("vehicle", "", "vehicle file: limits, steering, footprint (required)")
        .add_string("rules", "de", "traffic rules location", {"de", "gb", "jp"})
        .add_double("spacing", 0.5, "m", "distance between trajectory points", 0.1, 2)
        .add_double("horizon", 8.0, "s", "planning horizon T", 2, 15)
        .add_int("knots", 8, "", "lateral-offset and speed knots N over the horizon", 2, 32)
        .add_double("dt", 0.1, "s", "rollout step between equitemporal poses", 0.02, 0.5)
        .add_double("speed_tracking_time", 0.6, "s", "time constant the rollout follows the speed knots with", 0.1, 5)
        .add_int("particles", 40, "", "swarm size", 4, 1000)
        .add_int("iterations", 20, "", "PSO iterations at most", 0, 1000)
        .add_int("stagnation", 6, "", "stop after this many iterations without improvement (0: never)", 0, 1000)
        .add_double("inertia", 0.7298, "", "PSO inertia w", 0, 1.5)
        .add_double("cognitive", 1.49618, "", "PSO pull to the particle's best c1", 0, 4)
        .add_double("social", 1.49618, "", "PSO pull to the swarm's best c2", 0, 4)
        .add_double("velocity_clamp", 0.2, "", "largest particle step, share of the box width", 0.01, 1)
        .add_int("seed", 1, "", "random seed (with the cycle number: same inputs, same plan)", 0, 1 << 30)
        .add_int("threads", 2, "", "threads evaluating particles (the result does not depend on it)", 1, 64)
        .add_double("deadline", 0, "s", "wall time for the PSO loop; 0: none (stopping early breaks determinism)", 0, 1)
        .add_double("lookahead_time", 1.0, "s", "rollout steering: pure-pursuit look-ahead per m/s", 0.2, 5)
        .add_double("min_lookahead", 4.0, "m", "rollout steering: shortest look-ahead", 1, 30)
        .add_int("tree_stages", 4, "", "pre-planner depth M (at most the knots)", 1, 32)
        .add_int("tree_beam", 8, "", "pre-planner nodes kept per stage", 1, 64)
        .add_int("tree_seeds", 6, "", "distinct pre-planner leaves that become particles", 1, 64)
        .add_double("sample_spread", 0.5, "", "random particles: knot increments, share of the rate limits", 0, 2)
        .add_double("max_accel", 1.5, "m/s^2", "acceleration the plan uses (at most the vehicle's)", 0.1, 10)
        .add_double("max_decel", 3.0, "m/s^2", "deceleration the plan uses (at most the vehicle's)", 0.1, 10)
        .add_double("max_jerk", 2.0, "m/s^3", "jerk the plan uses (at most the vehicle's)", 0.1, 20)
        .add_double("max_lateral_accel", 2.5, "m/s^2", "lateral acceleration bound of the rollout", 0.2, 10)
        .add_double("comfort_lateral_accel", 2.0, "m/s^2", "lateral acceleration the reference speed allows in curves", 0.2, 10)
        .add_double("comfort_decel", 2.0, "m/s^2", "deceleration of the reference speed before stops and curves", 0.1, 10)
        .add_double("steer_rate_share", 0.75, "", "share of the vehicle's steering rate the plan may use", 0.1, 1)
        .add_double("stop_margin", 2.5, "m", "stop the front this far before a stop line", 0, 20)
        .add_double("goal_margin", 1.0, "m", "stop the reference point this far before the goal", 0, 20)
        .add_double("fallback_decel", 4.0, "m/s^2", "braking when no particle is feasible (at most the vehicle's; its jerk limit)", 0.5, 10)
        .add_double("min_probability", 0.05, "", "prediction hypotheses below this are ignored", 0, 1)
        .add_double("w_progress", 0.5, "1/m", "weight: distance along the route (negative cost)", 0, 100)
        .add_double("w_lane", 1.0, "1/(m^2 s)", "weight: squared offset from the lane centre", 0, 100)
        .add_double("w_comfort", 1.0, "", "weight of the comfort term", 0, 100)
        .add_double("comfort_accel", 0.2, "s^3/m^2", "comfort: factor of a^2", 0, 100)
        .add_double("comfort_jerk", 0.2, "s^5/m^2", "comfort: factor of jerk^2", 0, 100)
        .add_double("comfort_lateral", 0.2, "s^3/m^2", "comfort: factor of (v^2 kappa)^2", 0, 100)
        .add_double("lateral_bound", 4.0, "m/s^2", "comfort: lateral acceleration that is a hard violation", 0.5, 10)
        .add_double("w_speed", 1.0, "s/m^2", "weight: squared excess over the reference speed", 0, 100)
        .add_double("under_factor", 0.1, "", "speed: factor of the squared shortfall below the reference speed", 0, 100)
        .add_double("overspeed_factor", 20, "", "speed: factor of the squared excess over the legal limit", 0, 1000)
        .add_double("w_stop", 10, "1/m", "weight: overshoot of a required stop", 0, 1000)
        .add_double("w_clearance", 20, "1/(m^2 s)", "weight: clearance shortfall to objects and the time-gap shortfall", 0, 1000)
        .add_double("collision_margin", 0.3, "m", "box distance to an object below which a rollout is infeasible", 0, 3)
        .add_double("vru_margin", 0.5, "m", "added to the margin for pedestrians and cyclists", 0, 3)
        .add_double("soft_clearance", 1.0, "m", "clearance beyond the margin that still costs", 0, 5)
        .add_double("hard_horizon", 4.0, "s", "collisions later than this only cost", 0, 15)
        .add_double("time_gap", 1.5, "s", "time gap to an object ahead in the path", 0, 5)
        .add_double("min_gap", 4.0, "m", "gap to an object ahead at standstill", 0.5, 20)
        .add_double("gap_factor", 0.2, "", "clearance: factor of (shortfall + shortfall^2) of the time gap, m", 0, 100)
        .add_double("w_costmap", 5, "1/s", "weight: lethal costmap cells near the footprint", 0, 1000)
        .add_double("unknown_cost", 0.05, "1/s", "costmap: cost of an unknown cell under the body's centre", 0, 1)
        .add_double("costmap_margin", 0.3, "m", "costmap: distance of a lethal cell to the footprint below which a rollout is infeasible", 0, 3)
        .add_double("costmap_soft", 0.7, "m", "costmap: distance beyond the margin that still costs", 0, 5)
        .add_double("costmap_inset", 0.4, "m", "costmap: lethal cells nearer than this to the driving area's edge (kerbs) are left to the area", 0, 3)
        .add_bool("use_costmap", true, "read perception/costmap")
        .add_double("w_area", 20, "1/(m^2 s)", "weight: footprint closer than area_margin to the driving area's edge", 0, 1000)
        .add_double("area_margin", 0.2, "m", "distance to the driving area's edge that starts to cost", 0, 2)
        .add_double("w_consistency", 0.2, "1/(m^2 s)", "weight: squared lateral distance to the previous plan at the same times", 0, 100)
        .add_string("capture", "", "file the planning inputs of every capture_every-th cycle go to (for onestack_bench_pso); empty: none")
        .add_int("capture_every", 10, "", "capture every n-th cycle", 1, 100000);
    return s;
  }

  void configure(rt::Context& ctx) override {
    ctx_ = &ctx;
    const auto& p = ctx.params();
    const std::string vf = p.get_string("vehicle");
    if (vf.empty()) throw std::invalid_argument("vehicle: the vehicle file is needed (limits, steering and footprint)");
    vehicle_ = vehicles::VehicleDescription::load(ctx.resolve_path(vf));
    const auto& v = *vehicle_;
    pso::PlannerParams pp;
    pp.space.horizon = p.get_double("horizon");
    pp.space.knots = static_cast<std::size_t>(p.get_int("knots"));
    pp.space.dt = p.get_double("dt");
    pp.space.tau_v = p.get_double("speed_tracking_time");
    const double lever = v.steering == vehicles::SteeringKind::kDualAxle ? v.wheelbase / 2 : v.wheelbase;
    pp.limits.v_max = v.max_speed;
    pp.limits.a_max = std::min(p.get_double("max_accel"), v.max_acceleration);
    pp.limits.d_max = std::min(p.get_double("max_decel"), v.max_deceleration);
    pp.limits.jerk_max = std::min(p.get_double("max_jerk"), v.max_jerk > 0 ? v.max_jerk : 1e9);
    pp.limits.kappa_max = v.max_curvature();
    pp.limits.kappa_rate_max = p.get_double("steer_rate_share") * v.max_steer_rate / lever;
    pp.limits.a_lat_max = p.get_double("max_lateral_accel");
    pp.swarm.particles = static_cast<std::size_t>(p.get_int("particles"));
    pp.swarm.iterations = static_cast<std::size_t>(p.get_int("iterations"));
    pp.swarm.stagnation = static_cast<std::size_t>(p.get_int("stagnation"));
    pp.swarm.inertia = p.get_double("inertia");
    pp.swarm.cognitive = p.get_double("cognitive");
    pp.swarm.social = p.get_double("social");
    pp.swarm.velocity_clamp = p.get_double("velocity_clamp");
    pp.swarm.seed = static_cast<std::uint64_t>(p.get_int("seed"));
    pp.tree.stages = static_cast<std::size_t>(p.get_int("tree_stages"));
    pp.space.lookahead_time = p.get_double("lookahead_time");
    pp.space.min_lookahead = p.get_double("min_lookahead");
    pp.tree.beam = static_cast<std::size_t>(p.get_int("tree_beam"));
    pp.tree.seeds = static_cast<std::size_t>(p.get_int("tree_seeds"));
    pp.tree.comfort_decel = p.get_double("comfort_decel");
    pp.threads = static_cast<std::size_t>(p.get_int("threads"));
    pp.sample_spread = p.get_double("sample_spread");
    pp.fallback_decel = std::min(p.get_double("fallback_decel"), v.max_deceleration);
    pp.fallback_jerk = v.max_jerk > 0 ? v.max_jerk : 5.0;
    pp.deadline = p.get_double("deadline");
    if (pp.space.steps() < pp.space.knots)
      throw std::invalid_argument("dt: the horizon must hold at least one rollout step per knot");
    planner_.emplace(pp);
    auto& pl = *planner_;
    pso::TermWeights w;
    w.progress = p.get_double("w_progress"), w.lane = p.get_double("w_lane");
    w.comfort = p.get_double("w_comfort"), w.comfort_accel = p.get_double("comfort_accel");
    w.comfort_jerk = p.get_double("comfort_jerk"), w.comfort_lateral = p.get_double("comfort_lateral");
    w.lateral_bound = p.get_double("lateral_bound");
    w.speed = p.get_double("w_speed"), w.under_factor = p.get_double("under_factor");
    w.overspeed_factor = p.get_double("overspeed_factor");
    w.stop = p.get_double("w_stop");
    w.clearance = p.get_double("w_clearance");
    auto& cp = w.clearance_params;
    cp.collision_margin = p.get_double("collision_margin"), cp.vru_margin = p.get_double("vru_margin");
    cp.soft_clearance = p.get_double("soft_clearance"), cp.hard_horizon = p.get_double("hard_horizon");
    cp.time_gap = p.get_double("time_gap"), cp.min_gap = p.get_double("min_gap"), cp.gap_factor = p.get_double("gap_factor");
    w.costmap = p.get_double("w_costmap"), w.unknown_cost = p.get_double("unknown_cost");
    w.costmap_margin = p.get_double("costmap_margin"), w.costmap_soft = p.get_double("costmap_soft");
    costmap_inset_ = p.get_double("costmap_inset");
    w.area = p.get_double("w_area"), w.area_margin = p.get_double("area_margin");
    w.consistency = p.get_double("w_consistency");
    for (auto& t : pso::standard_terms(w, v.width / 2)) pl.add_term(std::move(t));
    scene_.ego.to_centre = v.reference_to_center();
    scene_.ego.half_length = v.length / 2, scene_.ego.half_width = v.width / 2;
    scene_.ego.radius = std::hypot(scene_.ego.half_length, scene_.ego.half_width);
    front_ = v.reference_to_center() + v.length / 2;
    rules_ = p.get_string("rules");
    ds_ = p.get_double("spacing");
    a_lat_comfort_ = p.get_double("comfort_lateral_accel");
    comfort_decel_ = p.get_double("comfort_decel");
    stop_margin_ = p.get_double("stop_margin");
    goal_margin_ = p.get_double("goal_margin");
    min_probability_ = p.get_double("min_probability");
    use_costmap_ = p.get_bool("use_costmap");
    map_in_ = ctx.reader<map::LaneletMap>(topics::kMap);
    route_in_ = ctx.reader<msgs::Route>(topics::kRoute);
    if (const std::string c = p.get_string("capture"); !c.empty()) {
      capture_.open(ctx.resolve_path(c), std::ios::binary | std::ios::trunc);
      if (!capture_) throw std::invalid_argument("capture: cannot write " + c);
      capture_every_ = static_cast<std::uint64_t>(p.get_int("capture_every"));
    }
    const std::size_t steps = pp.space.steps() + 1;
    scene_.previous.resize(steps);
    scene_.obstacles.reserve(64);
    prev_knots_.reserve(pp.space.dims()), shifted_.reserve(pp.space.dims()), prev_poses_.reserve(steps);
  }

  bool plan(const stages::PlannerInputs& in, msgs::Curvepoints& out) override {
    if (!graph_) {
      map_ = map_in_->latest();
      if (!map_) return false;
      graph_.emplace(*map_, map::TrafficRules(rules_, map::Participant::kVehicle));
    }
    auto route = route_in_->latest();
    if (!route || route->segments.empty()) {
      ctx_->status().warn("no route");
      return false;
    }
    if (!in.area || in.area->left.size() < 2 || in.area->right.size() < 2) {
      ctx_->status().warn("no driving area: not planning without one");
      return false;
    }
    if (route->revision != revision_) rebuild(*route);
    if (line_.size() < 2) {
      ctx_->status().warn("the route's centre line is shorter than two points");
      return false;
    }
    const auto& pose = in.pose->pose;
    pso::StartState start;
    start.x = pose.position.x, start.y = pose.position.y, start.heading = pose.orientation.yaw();
    start.v = in.vehicle ? in.vehicle->speed : in.pose->linear_velocity.x;  // clamped after the finiteness check
    start.a = in.vehicle ? in.vehicle->acceleration : 0.0;
    start.kappa = in.vehicle ? vehicle_->curvature_for_steering(in.vehicle->front_steering, in.vehicle->rear_steering) : 0.0;
    if (!std::isfinite(start.x) || !std::isfinite(start.y) || !std::isfinite(start.heading) || !std::isfinite(start.v) ||
        !std::isfinite(start.a) || !std::isfinite(start.kappa)) {
      ctx_->status().error("start state is not finite (pose or vehicle state)");
      return false;
    }
    start.v = std::max(0.0, start.v);
    const auto finite = [](const Point2& q) { return std::isfinite(q.x) && std::isfinite(q.y); };
    if (!std::all_of(in.area->left.begin(), in.area->left.end(), finite) ||
        !std::all_of(in.area->right.begin(), in.area->right.end(), finite)) {
      ctx_->status().error("maneuver/driving_area has a non-finite point: not planning with it");
      return false;
    }
    const auto& pp = planner_->params();
    const double s_here = map::project(line_, {start.x, start.y}).s;
    const double s0 = std::max(0.0, s_here - 10.0);
    const double reach = std::max(40.0, pp.limits.v_max * pp.space.horizon + 20.0);
    auto& ref = scene_.reference;
    ref.build(line_, s_, limits_, s0, s_here + reach, 0.5);
    if (ref.empty()) {
      ctx_->status().warn("no route left ahead of the vehicle");
      return false;
    }
    if (!ref.set_area(in.area->left, in.area->right, 0.0)) {
      ctx_->status().warn("the driving area does not cover the route ahead");
      return false;
    }
    // The required stop in the reference's arc length (it starts at s0): the earlier of a
    // stop line (the front at stop_margin before it) and the goal. The actuator delay is
    // covered by stopping that much earlier.
    const double reaction = start.v * vehicle_->actuator_delay;
    double stop = goal_s_ - goal_margin_ - s0 - reaction;
    if (in.limits && in.limits->stop_distance >= 0)
      stop = std::min(stop, s_here - s0 + in.limits->stop_distance - front_ - stop_margin_ - reaction);
    scene_.has_stop = true, scene_.stop_s = stop;
    scene_.can_stop = stop - (s_here - s0) >= pso::braking_distance(start, pp.limits);
    const double cap = std::min(pp.limits.v_max, in.limits && in.limits->max_speed > 0 ? in.limits->max_speed : pp.limits.v_max);
    ref.set_speed(cap, a_lat_comfort_, comfort_decel_, stop);
    const std::size_t steps = pp.space.steps();
    const double age = in.objects ? rt::to_seconds(in.now - in.objects->stamp) : 0.0;
    scene_.set_objects(in.objects.get(), std::max(0.0, age), steps, pp.space.dt, min_probability_);
    scene_.project_objects();
    scene_.set_costmap(use_costmap_ && in.costmap && in.costmap->valid() ? in.costmap.get() : nullptr, costmap_inset_);
    const pso::Frenet f0 = ref.project_global(start.x, start.y);
    scene_.start_station = f0.station;
    const pso::PoseSample p0 = pso::PoseSample::at(start.x, start.y, start.heading, start.kappa, start.v, start.a);
    scene_.start_area_violation = pso::area_violation(p0, f0, scene_);
    // The previous best, shifted by the time since it was planned.
    const std::vector<double>* previous = nullptr;
    scene_.previous_count = 0;
    if (!prev_knots_.empty()) {
      const double elapsed = rt::to_seconds(in.now - prev_time_);
      if (elapsed > 0 && elapsed < pp.space.horizon / 2) {
        pso::Planner::shift_knots(pp.space, prev_knots_, prev_d0_, prev_v0_, elapsed, shifted_);
        previous = &shifted_;
        std::size_t hint = f0.station;
        for (std::size_t i = 0; i <= steps; ++i) {
          const double t = static_cast<double>(i) * pp.space.dt + elapsed;
          const auto j = static_cast<std::size_t>(t / pp.space.dt);
          if (j + 1 >= prev_poses_.size()) break;
          const double f = t / pp.space.dt - static_cast<double>(j);
          const double x = prev_poses_[j].x + f * (prev_poses_[j + 1].x - prev_poses_[j].x);
          const double y = prev_poses_[j].y + f * (prev_poses_[j + 1].y - prev_poses_[j].y);
          hint = i == 0 ? ref.project(x, y, f0.station, 40).station : hint;
          const pso::Frenet fp = ref.project_near(x, y, hint);
          hint = fp.station;
          scene_.previous[i] = fp.d;
          scene_.previous_count = i + 1;
        }
      }
    }
    if (capture_.is_open() && cycle_ % capture_every_ == 0) pso::write_capture(capture_, pp.limits, start, scene_, previous);
    const pso::Result& r = planner_->plan(start, scene_, previous, cycle_++);
    prev_knots_.assign(r.knots.begin(), r.knots.end());
    prev_d0_ = f0.d, prev_v0_ = start.v, prev_time_ = in.now;
    prev_poses_.assign(r.poses.begin(), r.poses.end());
    scene_.set_costmap(nullptr, 0);  // the grid is the input's; not kept past this cycle
    pso::to_curvepoints(r.poses, ds_, out);
    const char* what = r.fallback ? "no feasible plan: braking along the best path" : "planned";
    ctx_->status().report(r.fallback ? rt::Level::kWarn : rt::Level::kOk, what,
                          {{"cost", std::to_string(r.cost)},
                           {"iterations", std::to_string(r.iterations)},
                           {"seeds", std::to_string(r.seeds)},
                           {"deadline_hit", r.deadline_hit ? "yes" : "no"}});
    return true;
  }

 private:
  void rebuild(const msgs::Route& route) {
    revision_ = route.revision;
    map::RouteLine r = map::route_line(*graph_, route);
    line_ = std::move(r.line);
    s_ = std::move(r.s);
    goal_s_ = r.goal_s;
    limits_ = std::move(r.limit);
    for (auto& l : limits_) l = l > 0 ? l : vehicle_->max_speed;  // no lanelet found: the vehicle's top speed
  }

  rt::Context* ctx_ = nullptr;
  std::optional<vehicles::VehicleDescription> vehicle_;
  std::optional<pso::Planner> planner_;
  pso::Scene scene_;
  std::string rules_;
  double ds_ = 0.5, a_lat_comfort_ = 2, comfort_decel_ = 2, stop_margin_ = 2.5, goal_margin_ = 1, min_probability_ = 0.05;
  double front_ = 3.7;
  bool use_costmap_ = true;
  double costmap_inset_ = 0.4;
  rt::Reader<map::LaneletMap>* map_in_ = nullptr;
  rt::Reader<msgs::Route>* route_in_ = nullptr;
  std::shared_ptr<const map::LaneletMap> map_;
  std::optional<map::RoutingGraph> graph_;
  std::uint64_t revision_ = ~0ull, cycle_ = 0;
  std::vector<Point2> line_;
  std::vector<double> s_, limits_;
  double goal_s_ = 0;
  std::vector<double> prev_knots_, shifted_;
  std::vector<pso::PoseSample> prev_poses_;
  double prev_d0_ = 0, prev_v0_ = 0;
  rt::Time prev_time_{0};
  std::ofstream capture_;
  std::uint64_t capture_every_ = 10;
};

}  // namespace onestack::plugins

ONESTACK_PLUGIN("pso_planner", ONESTACK_STAGE(onestack::plugins::PsoPlanner, "pso_planner",
                                               "particle swarm planner over lateral-offset and speed knots, seeded by a tree pre-planner"))
