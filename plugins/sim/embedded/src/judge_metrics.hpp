#pragma once
// nuPlan's closed-loop score computed from a recorded run (docs/judge.md). The judge
// component records one Frame per evaluation tick and scores the whole log at the end, so
// the metrics see the run as nuPlan's metrics see a simulation history.
#include <array>
#include <cstdint>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "onestack/map/routing_graph.hpp"
#include "onestack/msgs/environment.hpp"
#include "onestack/scenario/scenario.hpp"
#include "onestack/vehicles/vehicle.hpp"

namespace onestack::sim::judge {

using msgs::Point2;
using Box = std::array<Point2, 4>;  // FL, FR, RR, RL (counter-clockwise from front-left is FL, RL, RR, FR)

enum class TrackClass { kVehicle, kVru, kObject };  // nuPlan: VEHICLE; PEDESTRIAN, BICYCLE; static objects

struct Track {
  std::uint64_t id = 0;
  TrackClass cls = TrackClass::kVehicle;
  bool agent = true;  // false: a static object (never moves, always a stopped track)
  double x = 0, y = 0, yaw = 0, v = 0, length = 0, width = 0;  // box centre, box heading, speed along it
};

struct Frame {
  double t = 0;
  double x = 0, y = 0, yaw = 0;  // the vehicle's reference point ("rear axle" in nuPlan's terms)
  double v = 0, a = 0, yaw_rate = 0;
  std::vector<Track> tracks;
};

struct Infraction {
  double t = 0, x = 0, y = 0;
  std::string kind, detail;
};

// Bounds a run must reach to pass (named parameters of sim_judge, docs/judge.md).
struct PassBounds {
  double min_progress = 0.95;          // ego_progress_along_expert_route
  double min_speed_compliance = 0.95;  // speed_limit_compliance
};

struct Result {
  // Multipliers
  double no_at_fault_collisions = 1, drivable_area_compliance = 1, driving_direction_compliance = 1, making_progress = 1,
         no_red_light_violation = 1;
  // Weighted metrics
  double progress = 0, ttc = 1, speed_limit_compliance = 1, comfort = 1;
  double score = 0;
  bool passed = false;
  std::vector<std::string> failed;  // metrics below their bound, with the value
  std::string waived, waive_reason;
  // Measures
  double ego_progress_m = 0, reference_progress_m = 0, route_length_m = 0, route_completion = 0;
  double max_outside_m = 0, max_wrong_way_m = 0, min_ttc_s = std::numeric_limits<double>::infinity(), overspeed_integral = 0;
  double lon_accel_min = 0, lon_accel_max = 0, lat_accel_max = 0, lon_jerk_max = 0, jerk_max = 0, yaw_rate_max = 0,
         yaw_accel_max = 0;
  int red_light_violations = 0, collisions = 0, at_fault_collisions = 0;
  double duration_s = 0;
  bool route_found = false;
  // CommonRoad's own success (scenarios with goal regions)
  bool goal_region_given = false, goal_reached = false;
  double goal_reached_t = NAN;
  std::vector<Point2> route_line;
  std::vector<Infraction> infractions;
  // Filtered signals for the report (one value per frame)
  std::vector<double> lon_accel, lon_jerk;
};

// The map as the judge sees it: passable lanelets (association, baselines, limits), the
// drivable area, stop lines with their light ids.
class JudgeMap {
 public:
  JudgeMap(const map::LaneletMap& map, const std::string& rules);
  const map::RoutingGraph& graph() const { return graph_; }
  const map::LaneletMap& map() const { return map_; }
  // Route objects containing p (routing-graph vertices whose lanelet polygon holds p,
  // direction closest to `yaw`), the `prefer`ed vertex or its successors first.
  std::vector<std::size_t> associate(Point2 p, double yaw, std::optional<std::size_t> prefer = {}) const;
  double distance_to_drivable(Point2 p) const;  // 0 inside
  bool in_intersection(std::size_t vertex) const { return !graph_.conflicting(vertex).empty(); }
  double speed_limit(std::size_t vertex) const;
  const std::vector<Point2>& baseline(std::size_t vertex) const { return baselines_[vertex]; }
  struct StopLine {
    std::int64_t light_id;
    Point2 a, b;
  };
  const std::vector<StopLine>& stop_lines() const { return stop_lines_; }
  bool successor_or_same(std::size_t a, std::size_t b) const;  // b equals a or follows / precedes it

 private:
  const map::LaneletMap& map_;
  map::RoutingGraph graph_;
  std::vector<std::vector<Point2>> polygons_;   // per vertex, closed
  std::vector<std::vector<Point2>> baselines_;  // per vertex, in its driving direction
  std::vector<std::vector<Point2>> drivable_;   // lanelet and parking polygons, closed
  std::vector<StopLine> stop_lines_;
};

Box box(double x, double y, double yaw, double length, double width);
bool boxes_overlap(const Box& a, const Box& b);  // touching counts

// CommonRoad's goal test at one state: the body centre `centre`, speed v, heading yaw.
bool in_goal(const scenario::GoalRegion& g, double t, Point2 centre, double v, double yaw);

// Lateral errors to the guarded trajectory over the frames (NaN: no trajectory then):
// mean, RMS and max of all finite ones, and RMS and max of those at speeds up to `speed_cap`.
struct TrackingStats {
  std::size_t frames = 0, capped_frames = 0;
  double mean = 0, rms = 0, max = 0, capped_rms = 0, capped_max = 0;
};
TrackingStats tracking_stats(const std::vector<double>& error, const std::vector<double>& speed, double speed_cap);

// The goal test done by the caller at every state (finer than the frames), if it was.
struct GoalCheck {
  bool checked = false;
  double reached_at = NAN;
};

// Scores a recorded run.
Result evaluate(const std::vector<Frame>& frames, const JudgeMap& jm, const scenario::Scenario& scenario,
                const vehicles::VehicleDescription& vehicle, const PassBounds& bounds, const GoalCheck& goal = {});

}  // namespace onestack::sim::judge
