// Maneuver (paper Sec. II-E, first version): the driving area of the route from the map and
// the traffic rules, and the maneuver limits: the lane's speed limit and the distance to
// the stop line of the next red light on the route (SPaT from V2X, paper Sec. II-H).
#include <cmath>
#include <optional>

#include "onestack/maneuver/signals.hpp"
#include "onestack/map/driving_area.hpp"
#include "onestack/map/map_queries.hpp"
#include "onestack/stages/maneuver_stage.hpp"

namespace onestack::plugins {
namespace rt = onestack::runtime;

class RouteArea final : public stages::ManeuverStage {
 public:
  static rt::ParamSchema schema() {
    rt::ParamSchema s;
    s.add_string("rules", "de", "traffic rules location", {"de", "gb", "jp"})
        .add_bool("widen_to_neighbours", true, "extend the area to neighbouring lanes the rules allow changing to")
        .add_double("max_speed", 16.7, "m/s", "upper bound on top of the lane limits", 0.1, 70)
        .add_double("amber_decel", 3.0, "m/s^2", "stop at amber only if this deceleration suffices", 0.5, 10)
        .add_double("lookahead", 150, "m", "stop lines farther than this are ignored", 10, 1000);
    return s;
  }
  void configure(rt::Context& ctx) override {
    ctx_ = &ctx;
    rules_ = ctx.params().get_string("rules");
    widen_ = ctx.params().get_bool("widen_to_neighbours");
    max_speed_ = ctx.params().get_double("max_speed");
    amber_decel_ = ctx.params().get_double("amber_decel");
    lookahead_ = ctx.params().get_double("lookahead");
    map_in_ = ctx.reader<map::LaneletMap>(topics::kMap);
  }

  bool decide(const stages::ManeuverInputs& in, msgs::DrivingArea& area, msgs::ManeuverLimits& limits) override {
    if (!graph_) {
      map_ = map_in_->latest();
      if (!map_) return false;
      graph_.emplace(*map_, map::TrafficRules(rules_, map::Participant::kVehicle));
    }
    if (in.route->segments.empty()) return false;
    if (in.route->revision != revision_) rebuild(*in.route);
    if (path_.steps.empty()) return false;
    area.left = bounds_.left;
    area.right = bounds_.right;
    area.speed_limit = bounds_.speed_limit;
    const msgs::Point2 here{in.pose->pose.position.x, in.pose->pose.position.y};
    const auto c = map::project(centerline_, here);
    // Speed limit of the route lanelet we are on.
    std::size_t k = 0;
    while (k + 1 < starts_.size() && starts_[k + 1] <= c.s) ++k;
    const double v = in.pose->linear_velocity.x;
    limits.max_speed = std::min(max_speed_, graph_->rules().speed_limit(*map_, map_->lanelets[path_.steps[k].vertex.lanelet]));
    limits.max_acceleration = 2.0;
    limits.max_deceleration = 3.0;
    limits.stop_distance = -1;
    for (const auto& stop : stops_) {
      const double d = stop.s - c.s;
      if (d < -0.5 || d > lookahead_) continue;
      if (maneuver::stop_for_signal(in.spat.get(), static_cast<std::uint32_t>(stop.regulatory), v, d, amber_decel_)) {
        limits.stop_distance = std::max(0.0, d);
        break;
      }
    }
    return true;
  }

 private:
  void rebuild(const msgs::Route& route) {
    revision_ = route.revision;
    std::size_t missing = 0;
    path_ = map::route_path(*graph_, route, &missing);
    if (missing) {
      ctx_->status().error(std::to_string(missing) + " route lanelets are not drivable here");
      path_ = {};
      return;
    }
    bounds_ = map::driving_area(*graph_, path_, {.widen_to_neighbours = widen_});
    centerline_ = map::route_centerline(*graph_, path_);
    // Where each route lanelet starts along the centerline, and the stop lines of its lights.
    starts_.clear();
    double s = 0;
    for (const auto& st : path_.steps) {
      starts_.push_back(s);
      if (st.change_to_next == map::LaneChange::kNone) s += map_->lanelets[st.vertex.lanelet].length;
    }
    stops_ = map::route_stop_lines(*map_, path_, centerline_);
  }

  rt::Context* ctx_ = nullptr;
  std::string rules_;
  bool widen_ = true;
  double max_speed_ = 16.7, amber_decel_ = 3, lookahead_ = 150;
  rt::Reader<map::LaneletMap>* map_in_ = nullptr;
  std::shared_ptr<const map::LaneletMap> map_;
  std::optional<map::RoutingGraph> graph_;
  std::uint64_t revision_ = ~0ull;
  map::RoutePath path_;
  map::DrivingAreaBounds bounds_;
  std::vector<msgs::Point2> centerline_;
  std::vector<double> starts_;
  std::vector<map::RouteStopLine> stops_;
};

}  // namespace onestack::plugins

ONESTACK_PLUGIN("route_area", ONESTACK_STAGE(onestack::plugins::RouteArea, "route_area",
                                              "driving area of the route, speed limit and red-light stops"))
