#pragma once
// What the PSO planner's costs look at (docs/pso_planner.md): the reference line ahead
// (stations every `ds` with heading, curvature, the reference speed and the free width to
// the driving area's edges), the predicted objects as boxes at the rollout's time steps, the
// costmap, the required stop and the previous plan.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "onestack/msgs/environment.hpp"
#include "onestack/msgs/geometry.hpp"
#include "rollout.hpp"

namespace onestack::pso {

struct Station {
  double x = 0, y = 0, heading = 0, kappa = 0;
  double nx = 0, ny = 1;  // unit normal to the left
  double s = 0;           // m along the reference (0 at its first station)
  double limit = 0;       // m/s legal limit here (lane, maneuver, vehicle)
  double v_ref = 0;       // m/s the speed term aims for: limit, curve and stop bounds
  double left = 0, right = 0;  // m free to the driving area's left / right edge (>= 0 inside)
};

struct Frenet {
  std::size_t station = 0;
  double s = 0, d = 0;   // along the reference, left positive
  double heading_error = 0;
};

class Reference {
 public:
  // Samples `line` (with cumulative arc lengths `s`) from s0 to s1 every ds.
  void build(const std::vector<msgs::Point2>& line, const std::vector<double>& s, const std::vector<double>& limit,
             double s0, double s1, double ds);
  // Free widths from a driving area's boundaries (left and right in driving direction);
  // stations the area does not cover take the nearest covered station's widths.
  // Returns false when the area covers no station (then every width is `fallback`).
  bool set_area(const std::vector<msgs::Point2>& left, const std::vector<msgs::Point2>& right, double fallback);
  // Caps the legal limit at `cap`, then the reference speed: min(limit, sqrt(a_lat / |κ|),
  // the stop profile with `decel` before `stop_s`, which may be +inf), every bound reached
  // at `decel`.
  void set_speed(double cap, double a_lat, double decel, double stop_s);
  // Projection with a monotone window search around `hint` (a station index).
  Frenet project(double x, double y, std::size_t hint, std::size_t window = 40) const;
  Frenet project_global(double x, double y) const;
  // Local descent from `hint` (a point that moved at most a few stations since): walks to
  // the nearest segment while the distance falls. For consecutive rollout poses.
  Frenet project_near(double x, double y, std::size_t hint) const;

  const std::vector<Station>& stations() const { return st_; }
  void assign(std::vector<Station> stations, double ds) { st_ = std::move(stations), ds_ = ds; }  // a captured reference
  double ds() const { return ds_; }
  bool empty() const { return st_.size() < 2; }

 private:
  std::vector<Station> st_;
  std::vector<double> lbuf_, rbuf_;
  double ds_ = 0.5;
};

// An object hypothesis at every rollout step: box centre, heading, half extents.
struct ObstacleTrack {
  std::vector<msgs::Point2> centre;
  std::vector<double> heading;
  std::vector<double> s, d;  // the centre projected onto the reference (Scene::project_objects)
  std::vector<double> along, across;  // half extents along and across the reference there
  double half_length = 0, half_width = 0, radius = 0;
  double probability = 1;
  bool vulnerable = false;  // pedestrian or cyclist: the VRU margin applies
  std::uint64_t id = 0;
};

struct EgoShape {
  double to_centre = 0;  // m, reference point to body centre along the heading
  double half_length = 2.3, half_width = 0.95, radius = 2.5;
};

struct Scene {
  Reference reference;
  std::vector<ObstacleTrack> obstacles;
  std::size_t obstacle_count = 0;  // tracks in use (the vector keeps its buffers)
  const msgs::OccupancyGrid* costmap = nullptr;
  // Lethal costmap cells inside the driving area (at least `inset` from its edges: kerbs are
  // the area's business), as lateral offsets per station: station k's are
  // lethal_d[lethal_begin[k] .. lethal_begin[k + 1]).
  std::vector<std::uint32_t> lethal_begin;
  std::vector<float> lethal_d;
  double stop_s = 0;               // m along the reference the reference point must not pass; inf = none
  bool has_stop = false;
  bool can_stop = true;            // the start state can still stop before stop_s (braking_distance)
  std::vector<double> previous;  // the previous best's lateral offsets at this cycle's step times
  std::size_t previous_count = 0;
  EgoShape ego;
  std::size_t start_station = 0;
  double start_area_violation = 0;  // how far the start pose already is outside the area

  // Fills the obstacle tracks for `steps + 1` poses at dt from the object list (`age`: now
  // minus the list's stamp). Hypotheses below `min_probability` are skipped; objects
  // without predictions move at constant velocity.
  void set_objects(const msgs::ObjectList* list, double age, std::size_t steps, double dt, double min_probability);
  // Projects every track's centres onto the reference (after set_objects and the reference).
  void project_objects();
  // Collects the lethal cells (after the reference and its widths); nullptr clears them.
  void set_costmap(const msgs::OccupancyGrid* grid, double inset);
};

// Rolls a particle (N offsets, N speeds) out into `poses` and their projections `frenet`
// (steps + 1 each, the start first). With `write_back` the knots become the offset and
// speed the rollout reached at their times.
void rollout(const ControlSpace& cs, const Limits& lim, const Reference& ref, std::size_t start_station, const StartState& s0,
             double* particle, std::vector<PoseSample>& poses, std::vector<Frenet>& frenet, bool write_back = true);

// Box-box distance (0 when they overlap); centres, headings, half extents.
double box_distance(msgs::Point2 ca, double ha, double la, double wa, msgs::Point2 cb, double hb, double lb, double wb);

}  // namespace onestack::pso
