#pragma once
// The driving area (paper Sec. II-A): the left and right boundaries of where the vehicle
// may drive along a route — the route's lanes, widened to a neighbouring lane where the
// traffic rules permit the transition ("not necessarily only the actual lane"). Left and
// right are taken in driving direction, so the same code serves right- and left-hand
// traffic: oncoming lanes never share a bound in the same orientation and are never added.
#include <vector>

#include "onestack/map/routing_graph.hpp"
#include "onestack/msgs/planning.hpp"

namespace onestack::map {

struct DrivingAreaOptions {
  bool widen_to_neighbours = true;
};

struct DrivingAreaBounds {
  std::vector<msgs::Point2> left, right;   // in driving direction
  std::vector<msgs::Point2> polygon;       // left, then right reversed
  std::vector<double> speed_limit;         // m/s per point of `left`
  std::vector<Id> lanelets;                // every lanelet inside, route and widening
};

DrivingAreaBounds driving_area(const RoutingGraph& graph, const RoutePath& route, const DrivingAreaOptions& options = {});
// The same as the driving-area message.
msgs::DrivingArea to_message(const DrivingAreaBounds& area);

}  // namespace onestack::map
