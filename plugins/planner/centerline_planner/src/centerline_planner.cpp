// Centerline planner: follows the route's lane centerline inside the driving area with a
// speed profile that respects curvature (lateral acceleration), the lane and maneuver
// speed limits, red-light stop lines, objects ahead (stop or follow at a time gap), and
// passes a standing obstacle through a permitted neighbouring lane when the driving area
// allows it. The paper's PSO planner (Sec. II-F) replaces it in a later plugin.
#include <algorithm>
#include <cmath>
#include <optional>

#include "onestack/map/map_queries.hpp"
#include "onestack/map/routing_graph.hpp"
#include "onestack/stages/planner_stage.hpp"
#include "onestack/vehicles/vehicle.hpp"

namespace onestack::plugins {
namespace rt = onestack::runtime;
using msgs::Point2;

class CenterlinePlanner final : public stages::PlannerStage {
 public:
  static rt::ParamSchema schema() {
    rt::ParamSchema s;
    s.add_string("vehicle", "", "vehicle file (dimensions, limits)")
        .add_string("rules", "de", "traffic rules location", {"de", "gb", "jp"})
        .add_double("spacing", 0.5, "m", "distance between trajectory points", 0.1, 5)
        .add_double("horizon_time", 8.0, "s", "trajectory length at the current speed", 1, 30)
        .add_double("min_horizon", 40, "m", "shortest trajectory", 5, 250)
        .add_double("max_lateral_accel", 2.0, "m/s^2", "curve speed limit", 0.2, 10)
        .add_double("accel", 1.5, "m/s^2", "comfortable acceleration", 0.1, 10)
        .add_double("decel", 2.5, "m/s^2", "comfortable deceleration", 0.1, 10)
        .add_double("time_gap", 1.8, "s", "following distance per m/s of the lead", 0, 10)
        .add_double("min_gap", 4.0, "m", "standstill distance to an object ahead", 0.5, 50)
        .add_double("stop_margin", 2.5, "m", "stop this far before a stop line", 0, 20)
        .add_double("corridor", 1.6, "m", "lateral half width in which objects block the path", 0.5, 10)
        .add_bool("pass_obstacles", true, "pass standing obstacles through a permitted neighbouring lane")
        .add_double("pass_ramp", 25, "m", "length of each lateral transition when passing", 5, 100)
        .add_bool("hard_stops_behind_lead", false, "the goal and the maneuver's stop also hold when a nearer vehicle is followed at its speed")
        .add_double("pass_clearance", 0.5, "m", "least lateral clearance to an obstacle being passed", 0, 3)
        .add_double("pass_moving_max", 6.0, "m/s", "road users slower than this are passed where the maneuver stage extended the area", 0, 30)
        .add_bool("use_costmap", true, "lethal costmap cells inside the driving area are standing obstacles")
        .add_double("costmap_inset", 0.4, "m", "lethal cells nearer than this to the driving area's edge (kerbs) are ignored", 0, 3);
    return s;
  }

  void configure(rt::Context& ctx) override {
    ctx_ = &ctx;
    const auto& p = ctx.params();
    if (const std::string v = p.get_string("vehicle"); !v.empty()) {
      vehicle_ = vehicles::VehicleDescription::load(ctx.resolve_path(v));
      front_ = vehicle_->wheelbase + vehicle_->front_overhang;
      if (vehicle_->reference == vehicles::ReferencePoint::kAxlesCenter) front_ = vehicle_->length / 2;
      half_width_ = vehicle_->width / 2;
      v_max_ = vehicle_->max_speed;
      max_curvature_ = vehicle_->max_curvature();
      delay_ = vehicle_->actuator_delay;
      jerk_ = vehicle_->max_jerk;
    }
    rules_ = p.get_string("rules");
    ds_ = p.get_double("spacing");
    horizon_time_ = p.get_double("horizon_time");
    min_horizon_ = p.get_double("min_horizon");
    a_lat_ = p.get_double("max_lateral_accel");
    accel_ = p.get_double("accel");
    decel_ = p.get_double("decel");
    time_gap_ = p.get_double("time_gap");
    min_gap_ = p.get_double("min_gap");
    stop_margin_ = p.get_double("stop_margin");
    corridor_ = p.get_double("corridor");
    pass_ = p.get_bool("pass_obstacles");
    pass_ramp_ = p.get_double("pass_ramp");
    pass_clearance_ = p.get_double("pass_clearance");
    hard_stops_ = p.get_bool("hard_stops_behind_lead");
    pass_moving_max_ = p.get_double("pass_moving_max");
    use_costmap_ = p.get_bool("use_costmap");
    costmap_inset_ = p.get_double("costmap_inset");
    map_in_ = ctx.reader<map::LaneletMap>(topics::kMap);
    route_in_ = ctx.reader<msgs::Route>(topics::kRoute);
    // Buffers for the longest horizon (top speed), so that planning allocates nothing;
    // lists that depend on the scene (objects, the area's ring) are reserved to named sizes
    // and grow beyond them only in a busier scene.
    const auto most = static_cast<std::size_t>(std::ceil(std::max(min_horizon_, v_max_ * horizon_time_) / ds_)) + 4;
    for (auto* b : {&scratch_.pts, &scratch_.path, &scratch_.res}) b->reserve(most);
    for (auto* b : {&scratch_.ss, &scratch_.limit, &scratch_.offset, &scratch_.head, &scratch_.curv, &scratch_.v, &scratch_.trial})
      b->reserve(most);
    obstacles_.reserve(kObstacleReserve), costmap_objects_.reserve(kObstacleReserve);
    scratch_.where.reserve(64), scratch_.pass_ring.reserve(1024);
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
    if (route->revision != revision_) rebuild(*route);
    if (line_.size() < 2) return false;
    const Point2 here{in.pose->pose.position.x, in.pose->pose.position.y};
    const double v0 = std::max(0.0, in.vehicle ? in.vehicle->speed : in.pose->linear_velocity.x);
    const auto c = map::project(line_, here);
    // Samples along the lane centerline from one spacing behind the vehicle.
    const double s_begin = std::max(0.0, c.s - ds_);
    const double length = std::max(min_horizon_, v0 * horizon_time_);
    const double s_end = std::min(s_.back(), s_begin + length);
    // Scratch buffers are members: they keep their capacity, so planning allocates nothing
    // once they have grown to the longest horizon.
    auto& pts = scratch_.pts;
    auto& ss = scratch_.ss;
    auto& limit = scratch_.limit;
    pts.clear(), ss.clear(), limit.clear();
    for (double s = s_begin; s <= s_end + 1e-9; s += ds_) {
      pts.push_back(at(s));
      ss.push_back(s);
      limit.push_back(0.97 * limit_at(s));  // a small margin below the legal limit
    }
    if (pts.size() < 3) return finish_stop(in, out, here);
    // Objects: standing ones in the corridor may be passed; everything else is followed.
    auto& offset = scratch_.offset;
    offset.assign(pts.size(), 0.0);
    double stop_s = INFINITY, lead_v = 0;
    obstacles_.clear();
    if (in.objects)
      for (const auto& o : in.objects->objects) obstacles_.push_back(&o);
    if (use_costmap_ && in.costmap && in.area) costmap_obstacles(*in.costmap, *in.area, c.s, s_end);
    for (const auto& o : costmap_objects_) obstacles_.push_back(&o);
    pass_seen_ = false;
    {
      for (const msgs::Object* op : obstacles_) {
        const auto& o = *op;
        const double r = std::hypot(o.extent.x, o.extent.y) / 2;
        // Where the object is now and where it will be within the horizon.
        // Pedestrians get a wider corridor and a longer look: they change their minds.
        const bool walker = o.classification == msgs::ObjectClass::kPedestrian;
        const double widen = walker ? 1.0 : 0.0, look = walker ? 6.0 : 4.0;
        auto& where = scratch_.where;
        where.assign(1, Point2{o.position.x, o.position.y});
        for (const auto& tr : o.predictions)
          for (const auto& p : tr.points)
            if (p.t <= look) where.push_back({p.x, p.y});
        double best = INFINITY, best_d = 0, farthest = -INFINITY;  // nearest / farthest point in the corridor, now or predicted
        bool now_blocking = false;
        const bool standing = std::abs(o.velocity) < 0.3 && o.classification != msgs::ObjectClass::kPedestrian;
        // A slow road user is passed only on a side the maneuver stage extended the area to.
        const double ext_left = in.limits ? in.limits->left_extension : 0, ext_right = in.limits ? in.limits->right_extension : 0;
        const bool slow = !standing && !walker && o.velocity > 0 && o.velocity < pass_moving_max_ && (ext_left > 0 || ext_right > 0);
        // Obstacles being passed stay relevant while the vehicle passes them (the offset must hold).
        const double behind = standing || slow ? o.extent.x + pass_ramp_ + front_ : 2.0;
        for (std::size_t w = 0; w < where.size(); ++w) {
          const auto oc = map::project(line_, where[w]);
          if (oc.s < c.s - behind || oc.s > s_end + 20) continue;
          const double lateral = std::abs(oc.d) - o.extent.y / 2 - half_width_;
          if (lateral > corridor_ - half_width_ + 0.3 + widen) continue;
          if (oc.s < best) best = oc.s, best_d = oc.d;
          farthest = std::max(farthest, oc.s);
          now_blocking = now_blocking || w == 0;
        }
        if (!std::isfinite(best)) continue;
        if ((standing || slow) && now_blocking && pass_ && in.area &&
            try_pass(pts, ss, offset, best, o.extent.x, o.extent.y / 2, best_d, in.area.get(), !slow || ext_left > 0, !slow || ext_right > 0,
                     c.s, c.d, ext_left > 0, ext_right > 0, slow ? farthest - best : 0.0,
                     in.limits ? std::max(pass_clearance_, in.limits->pass_clearance) : pass_clearance_))
          continue;
        if (best < c.s - 1.0) continue;  // beside or behind the vehicle: nothing to stop for
        const double gap = min_gap_ + time_gap_ * std::max(0.0, o.velocity);
        const double s_stop = best - r - front_ - gap - v0 * (delay_ + decel_ / (2 * jerk_));
        // A pedestrian only predicted to come, when we can no longer stop before the crossing
        // point: clearing it is safer than stopping on the crosswalk.
        if (walker && !now_blocking && s_stop < c.s - 0.5) continue;
        if (s_stop < stop_s) stop_s = s_stop, lead_v = walker ? 0.0 : std::max(0.0, o.velocity);
        if (walker) {  // hold the stop a while after the pedestrian seems clear (no creeping into them)
          hold_until_ = in.now + std::chrono::seconds(2);
          hold_s_ = std::min(hold_s_, s_stop);
        }
      }
    }
    if (!pass_seen_) pass_obj_s_ = NAN;  // no pass in this plan: the next one starts afresh
    if (in.now < hold_until_ && hold_s_ < stop_s) stop_s = hold_s_, lead_v = 0;
    if (in.now >= hold_until_) hold_s_ = INFINITY;
    // The vehicle answers late: actuator delay, and the jerk limit ramps the deceleration up.
    // Stop that much earlier, so that the executed stop lands where the plan put it.
    const double reaction = v0 * (delay_ + decel_ / (2 * jerk_));
    // Hard stops (the goal, the maneuver's stop): the nearest constraint wins; with
    // hard_stops_behind_lead they also hold behind a nearer vehicle followed at its speed.
    double hard_s = goal_s_ - reaction;  // the mission's goal (or the route's end)
    if (in.limits && in.limits->stop_distance >= 0)
      hard_s = std::min(hard_s, c.s + in.limits->stop_distance - front_ - stop_margin_ - reaction);
    if (hard_s < stop_s) stop_s = hard_s, lead_v = 0;
    // Shift by the passing offsets and resample to exact spacing (the Curvepoints contract).
    auto& path = scratch_.path;
    path.resize(pts.size());
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const double h = heading(ss[i]);
      path[i] = {pts[i].x - std::sin(h) * offset[i], pts[i].y + std::cos(h) * offset[i]};
    }
    auto& res = scratch_.res;
    resample(path, res);
    const std::size_t n = std::min<std::size_t>(res.size(), msgs::Curvepoints::kCapacity);
    if (n < 3) return finish_stop(in, out, here);
    auto& head = scratch_.head;
    auto& curv = scratch_.curv;
    auto& v = scratch_.v;
    head.resize(n), curv.assign(n, 0.0), v.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t a = i == 0 ? 0 : i - 1, b = i + 1 < n ? i + 1 : n - 1;
      head[i] = std::atan2(res[b].y - res[a].y, res[b].x - res[a].x);
    }
    // Curvature over a 4 m baseline: the heading change between the chords 2 m behind and
    // 2 m ahead. Point-to-point differences see every small kink where lanelets join and
    // would dent the curve speed limit there.
    const std::size_t half = std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(2.0 / ds_)));
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t a = i >= half ? i - half : 0, b = std::min(n - 1, i + half);
      if (b <= a + 1) continue;
      const double h0 = std::atan2(res[i].y - res[a].y, res[i].x - res[a].x);
      const double h1 = std::atan2(res[b].y - res[i].y, res[b].x - res[i].x);
      const double arc = 0.5 * (static_cast<double>(b - a)) * ds_;
      if (i > a && b > i) curv[i] = std::remainder(h1 - h0, 2 * M_PI) / arc;
    }
    // Arc length of the resampled points, measured from the vehicle's projection.
    const double s0 = s_begin - c.s;  // <= 0: the first point is history
    std::size_t car = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double si = s0 + i * ds_;
      if (si <= 0) car = i;
      const double li = limit[std::min(i, limit.size() - 1)];
      double vi = std::min({li, v_max_, in.limits ? in.limits->max_speed : v_max_});
      if (std::abs(curv[i]) > 1e-4) vi = std::min(vi, std::sqrt(a_lat_ / std::abs(curv[i])));
      const double to_stop = (c.s + si) - stop_s;
      if (to_stop >= 0) vi = std::min(vi, lead_v);
      if (hard_stops_ && (c.s + si) >= hard_s) vi = 0;
      v[i] = std::max(0.0, vi);
    }
    // Stops: the speed must reach the stop speed at the stop point (backward pass), and the
    // profile starts from the current speed (forward pass).
    if (std::isfinite(stop_s)) {
      for (std::size_t i = 0; i < n; ++i) {
        const double dist = stop_s - (c.s + s0 + i * ds_);
        if (dist >= 0) v[i] = std::min(v[i], std::sqrt(lead_v * lead_v + 2 * decel_ * dist));
        const double to_hard = hard_s - (c.s + s0 + i * ds_);
        if (hard_stops_ && to_hard >= 0) v[i] = std::min(v[i], std::sqrt(2 * decel_ * to_hard));
      }
    }
    for (std::size_t i = n - 1; i-- > 0;) v[i] = std::min(v[i], std::sqrt(v[i + 1] * v[i + 1] + 2 * decel_ * ds_));
    v[car] = std::min(v[car], v0);  // the forward pass starts from the current speed
    for (std::size_t i = car; i + 1 < n; ++i) v[i + 1] = std::min(v[i + 1], std::sqrt(v[i] * v[i] + 2 * accel_ * ds_));
    for (std::size_t i = car; i-- > 0;) v[i] = v[i + 1];
    out.spacing = ds_;
    for (std::size_t i = 0; i < n; ++i) {
      const double a = i + 1 < n ? (v[i + 1] * v[i + 1] - v[i] * v[i]) / (2 * ds_) : 0;
      out.push_back({res[i].x, res[i].y, head[i], std::clamp(curv[i], -max_curvature_, max_curvature_), v[i], a});
    }
    out.car_index = static_cast<std::uint32_t>(car);
    ctx_->status().report(rt::Level::kOk, std::isfinite(stop_s) ? "stopping / following" : "following the lane",
                          {{"stop_in_m", std::isfinite(stop_s) ? std::to_string(stop_s - c.s) : "-"}});
    return true;
  }

 private:
  bool finish_stop(const stages::PlannerInputs& in, msgs::Curvepoints& out, Point2 here) {
    // End of the route: a short standstill trajectory straight ahead.
    const double yaw = in.pose->pose.orientation.yaw();
    out.spacing = ds_;
    for (int i = 0; i < 4; ++i) out.push_back({here.x + i * ds_ * std::cos(yaw), here.y + i * ds_ * std::sin(yaw), yaw, 0, 0, 0});
    out.car_index = 0;
    ctx_->status().ok("end of route");
    return true;
  }

  // Static obstacles come from the costmap (perception keeps only moving objects in its
  // list): lethal cells inside the driving area, at least costmap_inset from its edges,
  // within the corridor of the lane. Each run of blocked samples along the lane becomes one
  // standing obstacle (a box along the lane) for the same follow / stop / pass logic as
  // objects. The scan starts a pass's length behind the vehicle, so an obstacle being passed
  // holds the offset until the vehicle is clear of it.
  void costmap_obstacles(const msgs::OccupancyGrid& g, const msgs::DrivingArea& area, double s_here, double s_end) {
    costmap_objects_.clear();
    ring_ = area.left;
    ring_.insert(ring_.end(), area.right.rbegin(), area.right.rend());
    if (ring_.size() < 3) return;
    if (!g.valid()) {
      ctx_->status().warn("perception/costmap: unusable grid (resolution, origin or cell count); its obstacles are ignored");
      return;
    }
    const auto lethal = [&](double x, double y) {
      const std::uint8_t* c = g.cell_at(x, y);
      return c && *c == msgs::OccupancyGrid::kLethal;
    };
    const double reach = corridor_ + 0.3;
    bool open = false;
    double s0 = 0, s1 = 0, d0 = 0, d1 = 0;
    const auto close_run = [&]() {
      if (!open) return;
      open = false;
      const double sm = 0.5 * (s0 + s1), dm = 0.5 * (d0 + d1), h = heading(sm);
      const Point2 m = at(sm);
      msgs::Object o;
      o.position = {m.x - std::sin(h) * dm, m.y + std::cos(h) * dm, 0};
      o.extent = {s1 - s0 + g.resolution, d1 - d0 + g.resolution, 1.0};
      o.heading = h;
      costmap_objects_.push_back(o);
    };
    const double behind = pass_ramp_ + 2 * front_ + 2 * min_gap_;
    for (double si = std::max(0.0, s_here - behind); si <= s_end + 1e-9; si += ds_) {
      const Point2 here = at(si);
      const double h = heading(si), nx = -std::sin(h), ny = std::cos(h);
      bool hit = false;
      double lo = 0, hi = 0;
      for (double d = -reach; d <= reach + 1e-9; d += g.resolution) {
        const double x = here.x + nx * d, y = here.y + ny * d;
        if (!lethal(x, y)) continue;
        const double in_x = costmap_inset_ * nx, in_y = costmap_inset_ * ny;
        if (!map::point_in_polygon(ring_, {x + in_x, y + in_y}) || !map::point_in_polygon(ring_, {x - in_x, y - in_y})) continue;
        if (!hit) lo = hi = d, hit = true;
        lo = std::min(lo, d), hi = std::max(hi, d);
      }
      if (hit && !open) open = true, s0 = s1 = si, d0 = lo, d1 = hi;
      else if (hit) s1 = si, d0 = std::min(d0, lo), d1 = std::max(d1, hi);
      else close_run();
    }
    close_run();
  }

  // Tries to move the path sideways past an obstacle at arc length s_obj (half width obj_hw,
  // centre obj_d off the line). On a side the maneuver stage extended the area to
  // (close_left / close_right): by a lane's width (3.5 m, into the next lane) or else by the
  // least shift that clears the obstacle by `clearance` (the larger of pass_clearance and the
  // maneuver's), the pass kept while under way.
  // On other sides: by a lane's width with the ramp anchored at the obstacle.
  bool try_pass(const std::vector<Point2>& pts, const std::vector<double>& ss, std::vector<double>& offset, double s_obj,
                double obj_len, double obj_hw, double obj_d, const msgs::DrivingArea* area, bool left_ok, bool right_ok,
                double s_here, double d_here, bool close_left, bool close_right, double moves, double clearance) {
    auto& ring = scratch_.pass_ring;
    ring.assign(area->left.begin(), area->left.end());
    ring.insert(ring.end(), area->right.rbegin(), area->right.rend());
    if (ring.size() < 3) return false;
    for (double side : {1.0, -1.0}) {
      if (!(side > 0 ? left_ok : right_ok)) continue;
      // A side the maneuver stage did not extend: the lane's width, the ramp anchored at the
      // obstacle (this planner's first behaviour, unchanged).
      if (!(side > 0 ? close_left : close_right)) {
        if (std::abs(obj_d - side * 3.5) < half_width_ + pass_clearance_ + 0.9) continue;  // would not clear it
        if (try_shift(pts, ss, offset, s_obj, obj_len, side, side * 3.5, ring, -INFINITY, 0.0)) return true;
        continue;
      }
      // The approach ramp of a pass under way stays where it began, and its shift does not
      // shrink (perception sees less of the obstacle from beside it); a new pass nearer the
      // obstacle than a ramp's length begins where the vehicle is.
      // The obstacle's rear identifies the pass (its centre moves as more of it is seen).
      const double rear = s_obj - obj_len / 2;
      const bool same = std::isfinite(pass_obj_s_) && std::abs(rear - pass_obj_s_) < 3 && pass_side_ == side;
      // Out to this side already (a pass that lost its anchor): on from where the vehicle is.
      const bool out = !same && side * d_here > 0.3;
      const double start = same ? pass_start_ : s_here, from = same ? pass_from_ : out ? d_here : 0.0;
      // The smallest shift that clears the obstacle on this side.
      const double least = std::max(side * obj_d + obj_hw + half_width_ + clearance, same ? pass_shift_ : 0.0);
      const auto attempt = [&](double mag) {
        if (!try_shift(pts, ss, offset, s_obj, obj_len, side, side * mag, ring, start, from, moves)) return false;
        pass_obj_s_ = rear, pass_side_ = side, pass_start_ = std::max(start, s_obj - obj_len / 2 - front_ - 4 - pass_ramp_), pass_from_ = from;
        pass_shift_ = mag;
        pass_seen_ = true;
        return true;
      };
      // Into the next lane if the area has it, else as close as the clearance allows: the
      // area may be extended just for this pass, and its margin is the tracking's.
      if (attempt(3.5)) return true;
      if (least < 3.5 && attempt(least)) return true;
    }
    return false;
  }

  // One shift: cosine ramps of pass_ramp before and after the hold region around the
  // obstacle. The approach ramp begins at `start` (later than hold0 - pass_ramp when the
  // vehicle waited nearer than that); it fails when that ramp bends more than the vehicle
  // can steer (a cosine ramp of lateral change h over length L bends by at most
  // h pi^2 / (2 L^2)) or the shifted footprint leaves the area.
  bool try_shift(const std::vector<Point2>& pts, const std::vector<double>& ss, std::vector<double>& offset, double s_obj,
                 double obj_len, double side, double shift, const std::vector<Point2>& ring, double start, double from,
                 double moves = 0) {
    auto& trial = scratch_.trial;
    trial.assign(offset.begin(), offset.end());
    // Full shift 4 m before the obstacle's rear reaches the front; a pass continued from an
    // offset needs it only just before the rear.
    // A road user passed while it moves on: the shift holds over where it is predicted to be.
    const double hold0 = s_obj - obj_len / 2 - front_ - (from != 0 ? 0.5 : 4.0), hold1 = s_obj + std::max(0.0, moves) + obj_len / 2 + 4;
    const bool moved = start > hold0 - pass_ramp_;
    start = moved ? start : hold0 - pass_ramp_;
    const double ramp = moved ? hold0 - start : pass_ramp_, change = std::abs(shift - from);
    if (moved) {
      if (ramp <= 0.5 ? change > 0.5 : change * M_PI * M_PI / (2 * ramp * ramp) > 0.7 * max_curvature_) return false;
    }
    for (std::size_t i = 0; i < pts.size(); ++i) {
      double want = 0;
      if (ss[i] >= start && ss[i] < hold0) want = from + (shift - from) * (0.5 - 0.5 * std::cos(M_PI * (ss[i] - start) / ramp));
      else if (ss[i] >= hold0 && ss[i] <= hold1) want = shift;
      else if (ss[i] > hold1 && ss[i] <= hold1 + pass_ramp_) want = shift * (0.5 + 0.5 * std::cos(M_PI * (ss[i] - hold1) / pass_ramp_));
      else if (from != 0 && ss[i] < start && ss[i] >= start - 2 * ds_) want = from;  // the history point
      if (want == 0) continue;
      trial[i] = std::abs(trial[i]) > std::abs(want) ? trial[i] : want;
      const double h = heading(ss[i]);
      const double o = trial[i] + side * half_width_;
      if (!map::point_in_polygon(ring, {pts[i].x - std::sin(h) * o, pts[i].y + std::cos(h) * o})) return false;
    }
    offset = trial;
    return true;
  }

  void rebuild(const msgs::Route& route) {
    revision_ = route.revision;
    map::RouteLine r = map::route_line(*graph_, route);
    line_ = std::move(r.line);
    s_ = std::move(r.s);
    goal_s_ = line_.empty() ? 0 : std::min(s_.back() - 1.0, r.goal_s);  // the mission's goal (or just before the route's end)
    // Speed limit along the line: the limit of the nearest route lanelet at each point (the
    // vehicle's top speed where no lanelet is found).
    limits_ = std::move(r.limit);
    for (auto& l : limits_) l = l > 0 ? l : v_max_;
  }

  std::size_t index_at(double s) const {
    std::size_t i = std::upper_bound(s_.begin(), s_.end(), s) - s_.begin();
    return std::clamp<std::size_t>(i, 1, line_.size() - 1);
  }
  Point2 at(double s) const {
    const std::size_t i = index_at(s);
    const double seg = std::max(1e-9, s_[i] - s_[i - 1]);
    const double t = std::clamp((s - s_[i - 1]) / seg, 0.0, 1.0);
    return {line_[i - 1].x + t * (line_[i].x - line_[i - 1].x), line_[i - 1].y + t * (line_[i].y - line_[i - 1].y)};
  }
  double heading(double s) const {
    const std::size_t i = index_at(s);
    return std::atan2(line_[i].y - line_[i - 1].y, line_[i].x - line_[i - 1].x);
  }
  double limit_at(double s) const { return limits_[std::min(index_at(s), limits_.size() - 1)]; }

  void resample(const std::vector<Point2>& p, std::vector<Point2>& out) const {
    out.assign(1, p.front());
    for (std::size_t i = 1; i < p.size(); ++i) {
      Point2 a = out.back();
      const Point2 b = p[i];
      double d = std::hypot(b.x - a.x, b.y - a.y);
      while (d >= ds_) {
        const double t = ds_ / d;
        a = {a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)};
        out.push_back(a);
        d = std::hypot(b.x - a.x, b.y - a.y);
      }
    }
  }

  rt::Context* ctx_ = nullptr;
  std::optional<vehicles::VehicleDescription> vehicle_;
  double front_ = 3.7, half_width_ = 0.95, v_max_ = 16.7, max_curvature_ = 0.25, delay_ = 0.1, jerk_ = 5.0;
  std::string rules_;
  double ds_ = 0.5, horizon_time_ = 8, min_horizon_ = 40, a_lat_ = 2, accel_ = 1.5, decel_ = 2.5, time_gap_ = 1.8,
         min_gap_ = 4, stop_margin_ = 2.5, corridor_ = 1.6;
  bool pass_ = true;
  double pass_ramp_ = 25, pass_clearance_ = 0.5, pass_moving_max_ = 6.0;
  // The pass under way: its obstacle, side and where its approach ramp began.
  double pass_obj_s_ = NAN, pass_side_ = 0, pass_start_ = 0, pass_from_ = 0, pass_shift_ = 0;
  bool pass_seen_ = false;
  bool hard_stops_ = false;
  rt::Reader<map::LaneletMap>* map_in_ = nullptr;
  rt::Reader<msgs::Route>* route_in_ = nullptr;
  std::shared_ptr<const map::LaneletMap> map_;
  std::optional<map::RoutingGraph> graph_;
  bool use_costmap_ = true;
  double costmap_inset_ = 0.4;
  static constexpr std::size_t kObstacleReserve = 256;  // objects and costmap runs without growing
  std::vector<const msgs::Object*> obstacles_;
  struct Scratch {
    std::vector<Point2> pts, where, path, res, pass_ring;
    std::vector<double> ss, limit, offset, head, curv, v, trial;
  } scratch_;
  std::vector<msgs::Object> costmap_objects_;
  std::vector<Point2> ring_;
  std::uint64_t revision_ = ~0ull;
  std::vector<Point2> line_;
  std::vector<double> s_, limits_;
  double goal_s_ = 0;
  rt::Time hold_until_{0};
  double hold_s_ = INFINITY;
};

}  // namespace onestack::plugins

ONESTACK_PLUGIN("centerline_planner", ONESTACK_STAGE(onestack::plugins::CenterlinePlanner, "centerline_planner",
                                                      "follows the route centerline with a speed profile"))
