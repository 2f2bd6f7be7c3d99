#pragma once
// Map queries: heading-aware nearest lanelets (localization checks, prediction's lane
// association) and arc length / lateral offset along a polyline or a route.
#include <vector>

#include "onestack/map/routing_graph.hpp"
#include "onestack/msgs/planning.hpp"

namespace onestack::map {

struct ArcCoordinates {
  double s = 0;        // arc length along the polyline, m
  double d = 0;        // lateral offset, positive to the left, m
  double heading = 0;  // polyline heading at the projection, rad
  std::size_t segment = 0;
};

ArcCoordinates project(const std::vector<msgs::Point2>& polyline, msgs::Point2 p);

// Arc length at each point of a polyline (0 at the first).
std::vector<double> arc_lengths(const std::vector<msgs::Point2>& polyline);

struct LaneletMatch {
  std::size_t vertex = 0;  // routing-graph vertex (lanelet + direction)
  Id lanelet = 0;
  bool inverted = false;
  bool inside = false;       // the point lies within the lanelet's polygon
  double distance = 0;       // to the centerline, m
  double heading_error = 0;  // |yaw - lane heading|, rad
  double score = 0;          // distance + heading_weight * heading_error; lower is better
  ArcCoordinates arc;
};

struct MatchOptions {
  double max_distance = 5.0;    // m from the centerline
  double heading_weight = 2.0;  // m per rad
  std::size_t max_results = 5;
};

// Passable lanelets near (x, y) for a participant heading `yaw`, best first.
std::vector<LaneletMatch> nearest_lanelets(const RoutingGraph& graph, msgs::Point2 p, double yaw,
                                           const MatchOptions& options = {});

// The routing-graph path of a route message (lanelets the graph does not know are skipped
// and counted in `missing`).
RoutePath route_path(const RoutingGraph& graph, const msgs::Route& route, std::size_t* missing = nullptr);

// The concatenated centerline of a route (lane changes cross between 40 % and 60 %).
std::vector<msgs::Point2> route_centerline(const RoutingGraph& graph, const RoutePath& route);

// A route as the planners drive it: its centre line (route_centerline), the arc length at
// each point, the legal speed limit at each point (of the nearest route lanelet) and where it
// ends: at the mission's goal projected onto the line, or at the line's end.
struct RouteLine {
  std::vector<msgs::Point2> line;
  std::vector<double> s, limit;
  double goal_s = 0;
};
RouteLine route_line(const RoutingGraph& graph, const msgs::Route& route);

bool point_in_polygon(const std::vector<msgs::Point2>& ring, msgs::Point2 p);

// The stop lines of the route's traffic lights: where each line's midpoint projects onto
// `line` (the route's centre line), with the light's regulatory element id (its SPaT signal
// group), in route order.
struct RouteStopLine {
  double s = 0;
  Id regulatory = 0;
};
std::vector<RouteStopLine> route_stop_lines(const LaneletMap& map, const RoutePath& route, const std::vector<msgs::Point2>& line);

}  // namespace onestack::map
