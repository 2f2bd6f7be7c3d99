// Mission control (paper Sec. II-D): accepts only compliant missions — every goal must lie
// on a lanelet the vehicle may drive and be reachable — routes from the vehicle's lanelet
// through the goals, supports appending goals to a running mission, and reports progress.
#include <cmath>
#include <optional>

#include "onestack/map/map_queries.hpp"
#include "onestack/map/routing_graph.hpp"
#include "onestack/stages/mission_stage.hpp"

namespace onestack::plugins {
namespace rt = onestack::runtime;
using msgs::MissionStatus;

class RouteMission final : public stages::MissionStage {
 public:
  static rt::ParamSchema schema() {
    rt::ParamSchema s;
    s.add_string("rules", "de", "traffic rules location", {"de", "gb", "jp"})
        .add_double("lane_change_cost", 10, "m", "routing penalty of a lane change", 0, 1000)
        .add_double("goal_tolerance", 4.0, "m", "max distance of a goal from a drivable lanelet", 0.1, 50)
        .add_double("arrival_distance", 3.0, "m", "remaining route length counted as arrived", 0.1, 50);
    return s;
  }
  void configure(rt::Context& ctx) override {
    ctx_ = &ctx;
    rules_ = ctx.params().get_string("rules");
    cost_.lane_change_penalty = ctx.params().get_double("lane_change_cost");
    tolerance_ = ctx.params().get_double("goal_tolerance");
    arrival_ = ctx.params().get_double("arrival_distance");
    map_in_ = ctx.reader<map::LaneletMap>(topics::kMap);
  }

  void update(const stages::MissionInputs& in, stages::MissionOutputs& out) override {
    if (!graph_) {
      map_ = map_in_->latest();
      if (!map_) return;
      graph_.emplace(*map_, map::TrafficRules(rules_, map::Participant::kVehicle), cost_);
    }
    for (const auto& r : in.requests) pending_.push_back(r);
    if (!in.pose) return;
    const msgs::Point2 here{in.pose->pose.position.x, in.pose->pose.position.y};
    while (!pending_.empty()) {
      auto req = pending_.front();
      pending_.erase(pending_.begin());
      handle(*req, here, in.pose->pose.orientation.yaw(), out);
    }
    if (route_ && status_.state == MissionStatus::State::kDriving) {
      const auto c = map::project(centerline_, here);
      const double remaining = std::max(0.0, goal_s_ - c.s);
      status_.remaining_m = remaining;
      if (remaining < arrival_) {
        status_.state = MissionStatus::State::kArrived;
        status_.goals_reached = status_.goals_total;
        out.set_status(status_);
      } else if (std::abs(status_.remaining_m - reported_remaining_) > 10) {
        reported_remaining_ = status_.remaining_m;
        out.set_status(status_);
      }
    }
  }

 private:
  void reject(const msgs::MissionRequest& r, const std::string& why, stages::MissionOutputs& out) {
    MissionStatus st;
    st.mission_id = r.mission_id;
    st.state = MissionStatus::State::kRejected;
    st.reason = why;
    out.set_status(st);
    ctx_->log().warn("mission '{}' rejected: {}", r.mission_id, why);
    ctx_->status().warn("last mission rejected: " + why);
  }

  void handle(const msgs::MissionRequest& r, msgs::Point2 here, double yaw, stages::MissionOutputs& out) {
    if (r.kind == msgs::MissionRequest::Kind::kCancel) {
      route_.reset();
      status_ = MissionStatus{};
      status_.mission_id = r.mission_id;
      out.set_status(status_);
      msgs::Route none;
      none.revision = ++revision_;
      out.set_route(none);
      return;
    }
    if (r.goals.empty()) return reject(r, "no goals", out);
    if (r.goals.size() > 64) return reject(r, "more than 64 goals", out);
    std::vector<std::size_t> stops;
    for (std::size_t i = 0; i < r.goals.size(); ++i) {
      const auto& g = r.goals[i];
      if (!std::isfinite(g.x) || !std::isfinite(g.y)) return reject(r, "goal " + std::to_string(i) + " is not finite", out);
      auto m = map::nearest_lanelets(*graph_, {g.x, g.y}, g.heading,
                                     {.max_distance = tolerance_, .heading_weight = g.has_heading ? 2.0 : 0.0, .max_results = 1});
      if (m.empty())
        return reject(r, "goal " + std::to_string(i) + " (" + std::to_string(g.x) + ", " + std::to_string(g.y) +
                             ") is farther than " + std::to_string(tolerance_) + " m from any drivable lanelet", out);
      stops.push_back(m.front().vertex);
    }
    std::size_t from = 0;
    if (r.kind == msgs::MissionRequest::Kind::kAppend && route_ && !path_.steps.empty()) {
      from = *graph_->vertex(map_->lanelets[path_.steps.back().vertex.lanelet].id, path_.steps.back().vertex.inverted);
    } else {
      auto m = map::nearest_lanelets(*graph_, here, yaw, {.max_distance = 5, .heading_weight = 2, .max_results = 1});
      if (m.empty()) return reject(r, "the vehicle is not on a drivable lanelet", out);
      from = m.front().vertex;
    }
    std::vector<std::size_t> via(stops.begin(), stops.end() - 1);
    auto path = graph_->shortest_path(from, stops.back(), via);
    if (!path) return reject(r, "no route to the goals", out);
    if (r.kind == msgs::MissionRequest::Kind::kAppend && route_) {
      // Continuity: the running route stays as it is and the new part starts at its end.
      path_.steps.back().change_to_next = path->steps.front().change_to_next;
      path_.steps.insert(path_.steps.end(), path->steps.begin() + 1, path->steps.end());
      status_.goals_total += static_cast<std::uint32_t>(r.goals.size());
    } else {
      path_ = *path;
      status_ = MissionStatus{};
      status_.mission_id = r.mission_id;
      status_.goals_total = static_cast<std::uint32_t>(r.goals.size());
    }
    path_.length = 0;
    for (const auto& s : path_.steps) path_.length += map_->lanelets[s.vertex.lanelet].length;
    centerline_ = map::route_centerline(*graph_, path_);
    msgs::Route route;
    route.mission_id = status_.mission_id;
    route.revision = ++revision_;
    for (const auto& s : path_.steps) {
      msgs::RouteSegment seg;
      seg.lanelet_id = map_->lanelets[s.vertex.lanelet].id;
      seg.change_after = s.change_to_next == map::LaneChange::kToLeft    ? msgs::RouteSegment::Change::kLeft
                         : s.change_to_next == map::LaneChange::kToRight ? msgs::RouteSegment::Change::kRight
                                                                          : msgs::RouteSegment::Change::kNone;
      seg.length = map_->lanelets[s.vertex.lanelet].length;
      route.segments.push_back(seg);
    }
    route.length = path_.length;
    route.has_goal = true;
    route.goal = {r.goals.back().x, r.goals.back().y};
    goal_s_ = map::project(centerline_, route.goal).s;
    route_ = route;
    out.set_route(route);
    status_.state = MissionStatus::State::kDriving;
    status_.remaining_m = route.length;
    out.set_status(status_);
    ctx_->status().ok("driving mission '" + status_.mission_id + "'");
  }

  rt::Context* ctx_ = nullptr;
  std::string rules_;
  map::RoutingCost cost_;
  double tolerance_ = 4, arrival_ = 3, reported_remaining_ = 0, goal_s_ = 0;
  rt::Reader<map::LaneletMap>* map_in_ = nullptr;
  std::shared_ptr<const map::LaneletMap> map_;
  std::optional<map::RoutingGraph> graph_;
  std::vector<std::shared_ptr<const msgs::MissionRequest>> pending_;
  std::optional<msgs::Route> route_;
  map::RoutePath path_;
  std::vector<msgs::Point2> centerline_;
  MissionStatus status_;
  std::uint64_t revision_ = 0;
};

}  // namespace onestack::plugins

ONESTACK_PLUGIN("route_mission", ONESTACK_STAGE(onestack::plugins::RouteMission, "route_mission",
                                                 "validates mission requests and routes through their goals"))
