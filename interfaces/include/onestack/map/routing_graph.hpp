#pragma once
// Routing over lanelets for one participant (Lanelet2's routing graph semantics).
// A vertex is a passable lanelet in one direction (two-way lanelets give two vertices).
// Edges: successor (bounds continue point for point), left / right neighbour sharing a
// bound with a permitted lane change, adjacent neighbours without one, and conflicts
// (overlapping lanelets that are not neighbours or successors). A successor edge costs half
// the cost of each of its two lanelets, a lane change a fixed penalty (Lanelet2's routing
// costs); a lanelet's cost is, by kind:
// - kDistance (Lanelet2's RoutingCostDistance): its length as Lanelet2's
//   approximatedLength2d takes it, the 2-D length of the left bound in the driving
//   direction sampled every max(1, n / 10) points (an inverted lanelet's left bound is its
//   right bound reversed);
// - kTravelTime (RoutingCostTravelTime): that length over the speed limit (a limit of 0,
//   which Lanelet2 takes as the largest double, costs nothing; so does a negative one);
// - kCenterline: the centerline's length (this project's cost before it followed Lanelet2).
#include <optional>
#include <vector>

#include "onestack/map/lanelet_map.hpp"
#include "onestack/map/traffic_rules.hpp"

namespace onestack::map {

struct RoutingCost {
  enum class Kind { kDistance, kTravelTime, kCenterline };
  Kind kind = Kind::kDistance;
  double lane_change_penalty = 10.0;  // m (distance, centerline) or s (travel time)
  // A kind with Lanelet2's default lane-change penalty: 10 m, or 5 s for travel time.
  static RoutingCost of(Kind k) { return {k, k == Kind::kTravelTime ? 5.0 : 10.0}; }
};

struct Vertex {
  Index lanelet = kNoIndex;
  bool inverted = false;
  bool operator==(const Vertex&) const = default;
};

// A route: the lanelets driven, each with the lane change to the next one (if any).
struct RoutePath {
  struct Step {
    Vertex vertex;
    LaneChange change_to_next = LaneChange::kNone;  // kToLeft / kToRight, or kNone (successor)
  };
  std::vector<Step> steps;
  double cost = 0;    // in the cost's unit
  double length = 0;  // sum of the route lanelets' centerline lengths, m
  std::size_t lane_changes() const;
};

class RoutingGraph {
 public:
  RoutingGraph(const LaneletMap& map, const TrafficRules& rules, RoutingCost cost = {});

  const LaneletMap& map() const { return map_; }
  const TrafficRules& rules() const { return rules_; }
  std::size_t size() const { return vertices_.size(); }
  // Vertex id of a lanelet in a direction; nullopt if not passable.
  std::optional<std::size_t> vertex(Id lanelet, bool inverted = false) const;
  const Vertex& at(std::size_t v) const { return vertices_[v]; }
  Id id(std::size_t v) const { return map_.lanelets[vertices_[v].lanelet].id; }

  const std::vector<std::size_t>& following(std::size_t v) const { return nodes_[v].following; }
  const std::vector<std::size_t>& previous(std::size_t v) const { return nodes_[v].previous; }
  std::optional<std::size_t> left(std::size_t v) const { return nodes_[v].left; }            // lane change allowed
  std::optional<std::size_t> right(std::size_t v) const { return nodes_[v].right; }
  std::optional<std::size_t> adjacent_left(std::size_t v) const { return nodes_[v].adjacent_left; }  // no change allowed
  std::optional<std::size_t> adjacent_right(std::size_t v) const { return nodes_[v].adjacent_right; }
  const std::vector<std::size_t>& conflicting(std::size_t v) const { return nodes_[v].conflicting; }
  // Lanes reachable by repeated lane changes to each side, plus v itself (left to right).
  std::vector<std::size_t> besides(std::size_t v) const;

  // Shortest route through every via point in order; nullopt if there is none.
  std::optional<RoutePath> shortest_path(std::size_t from, std::size_t to, const std::vector<std::size_t>& via = {},
                                         bool allow_lane_changes = true) const;
  // Vertices reachable from `from` within `max_cost` (cost to enter each vertex).
  std::vector<std::size_t> reachable(std::size_t from, double max_cost, bool allow_lane_changes = true) const;

  // Left / right bound of a vertex in its driving direction.
  LineRef left_bound(std::size_t v) const;
  LineRef right_bound(std::size_t v) const;
  double cost_of(std::size_t v) const { return nodes_[v].cost; }  // full traversal cost of the lanelet

 private:
  struct Node {
    std::vector<std::size_t> following, previous, conflicting;
    std::optional<std::size_t> left, right, adjacent_left, adjacent_right;
    double cost = 0;
  };
  std::optional<RoutePath> dijkstra(std::size_t from, std::size_t to, bool lane_changes) const;

  const LaneletMap& map_;
  TrafficRules rules_;
  RoutingCost cost_;
  std::vector<Vertex> vertices_;
  std::vector<Node> nodes_;
  std::vector<std::size_t> forward_, backward_;  // lanelet index -> vertex (or npos)
};

}  // namespace onestack::map
