#pragma once
// What the maneuver traits look at (docs/maneuver.md): the route in its own coordinates
// (arc length s along the route's centre line, lateral d, positive to the left), sampled
// every metre with the lane's edges and the road beside them, the junction conflicts and
// crosswalks on the route, and the objects and static obstacles of this step projected
// onto it. RouteModel is rebuilt when the route changes; the Situation is refilled per
// step into buffers that keep their capacity.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "onestack/map/driving_area.hpp"
#include "onestack/map/map_queries.hpp"
#include "onestack/msgs/environment.hpp"
#include "onestack/msgs/pose.hpp"
#include "onestack/msgs/v2x.hpp"
#include "onestack/runtime/time.hpp"

namespace onestack::maneuver {

// One side of the lane at a sample.
struct Side {
  double edge = 0;          // |d| of the lane's bound on this side, m
  double room = 0;          // width of the road beyond that bound (the lanelet sharing it), 0 = kerb
  bool oncoming = false;    // that lanelet carries traffic the other way
  bool permitted = false;   // the rules allow a lane change onto it
  double area = 0;          // |d| of the base driving area's bound on this side
};

struct Sample {
  msgs::Point2 p;           // on the route's centre line
  double heading = 0;
  Side left, right;
  double limit = 0;         // legal speed, m/s
};

// A route lanelet of a junction without lights (it has conflicting lanelets): the vehicle
// waits at its start for participants with right of way, as the simulator's actors do
// (docs/scenarios.md): the map's right_of_way / yield roles, else right before left (left
// before right in left-hand traffic).
struct JunctionEntry {
  double s = 0;          // route arc length where the junction lanelet begins
  msgs::Point2 at;       // that point
  int our_role = 0;      // -1 yield, +1 right of way, 0 none (from the map)
  struct Other {
    std::vector<msgs::Point2> polygon;     // the conflicting lanelet
    std::vector<msgs::Point2> approach;    // its predecessor's polygon (empty: none)
    std::vector<msgs::Point2> line;        // the predecessor's centre line, then its own
    double start = 0;                      // where the conflicting lanelet begins along `line`
    double length = 0;                     // its length
    int role = 0;
  };
  std::vector<Other> others;
};

struct Crosswalk {
  double s0 = 0, s1 = 0;     // route arc lengths where the crosswalk begins and ends
  std::vector<msgs::Point2> polygon;
};

struct RouteModelOptions {
  bool widen_to_neighbours = true;
};

class RouteModel {
 public:
  // Builds from a route; returns false (with `error`) when route lanelets are unknown here.
  bool build(const map::RoutingGraph& graph, const msgs::Route& route, const RouteModelOptions& options, std::string& error);
  bool empty() const { return samples_.size() < 2; }
  double length() const { return samples_.empty() ? 0 : static_cast<double>(samples_.size() - 1) * kStep; }
  // The sample at arc length s (clamped).
  const Sample& at(double s) const;
  map::ArcCoordinates project(msgs::Point2 p) const { return map::project(line_, p); }
  // A point at (s, d) in the world.
  msgs::Point2 point(double s, double d) const;

  static constexpr double kStep = 1.0;  // m between samples
  const std::vector<Sample>& samples() const { return samples_; }
  const std::vector<JunctionEntry>& junctions() const { return junctions_; }
  const std::vector<Crosswalk>& crosswalks() const { return crosswalks_; }
  const std::vector<map::RouteStopLine>& stop_lines() const { return stop_lines_; }
  const map::DrivingAreaBounds& base_area() const { return base_; }
  const std::vector<double>& base_left_s() const { return base_left_s_; }
  const std::vector<double>& base_right_s() const { return base_right_s_; }

 private:
  std::vector<msgs::Point2> line_;  // the sampled centre line (one point per sample)
  std::vector<Sample> samples_;
  std::vector<JunctionEntry> junctions_;
  std::vector<Crosswalk> crosswalks_;
  std::vector<map::RouteStopLine> stop_lines_;
  map::DrivingAreaBounds base_;
  std::vector<double> base_left_s_, base_right_s_;  // route arc length of each base bound point
};

// An object or a static obstacle in route coordinates.
struct Obstacle {
  double s0 = 0, s1 = 0;     // along the route, m (s0 < s1)
  double d_lo = 0, d_hi = 0; // lateral extent, m (d_lo < d_hi)
  double speed = 0;          // along the route, m/s (negative: towards us)
  bool standing = false;
  bool from_costmap = false;
  msgs::ObjectClass cls = msgs::ObjectClass::kUnknown;
  std::uint64_t id = 0;
};

struct Ego {
  double s = 0, d = 0, v = 0;
  double front = 3.7, rear = 1.0, half_width = 0.95;  // from the reference point, m
};

struct Situation {
  runtime::Time now{0};
  Ego ego;
  const RouteModel* route = nullptr;
  std::vector<Obstacle> obstacles;
  const msgs::ObjectList* objects = nullptr;  // predicted
  const msgs::V2xSpat* spat = nullptr;
  map::Handedness handedness = map::Handedness::kRight;
  double lookahead = 80;      // m
  double max_speed = 16.7;    // m/s
};

// Projects the objects (their box corners) onto the route, between `behind` m behind the
// ego and the lookahead. Objects standing slower than `standing_speed` are marked standing.
void add_objects(Situation& sit, const msgs::ObjectList& objects, double behind, double standing_speed);
// Lethal costmap cells in the lane and the road beside it (at least `inset` inside), joined
// along the route into static obstacles (one run per band: our lane, left room, right room).
void add_costmap(Situation& sit, const msgs::OccupancyGrid& grid, double behind, double inset);

}  // namespace onestack::maneuver
