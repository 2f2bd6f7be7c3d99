#pragma once
// The PSO planner's cost terms: an open set of classes. A term looks at one rollout (its
// poses and their projections onto the reference) and the scene, and returns a soft cost
// (weighted by the term) and a hard violation (> 0: the rollout is infeasible by that
// much). A partner adds a term by deriving from CostTerm and handing it to the optimiser;
// nothing in the optimiser changes. Weights are parameters of the plugin (README).
#include <memory>
#include <string_view>
#include <vector>

#include "rollout.hpp"
#include "scene.hpp"

namespace onestack::pso {

struct Cost {
  double soft = 0;  // unweighted; the optimiser multiplies by the term's weight
  double hard = 0;  // >= 0; any > 0 makes the rollout infeasible
};

struct Evaluated {
  const std::vector<PoseSample>& poses;
  const std::vector<Frenet>& frenet;
  double dt = 0.1;
};

class CostTerm {
 public:
  explicit CostTerm(double weight) : weight_(weight) {}
  virtual ~CostTerm() = default;
  virtual std::string_view name() const = 0;
  virtual Cost evaluate(const Evaluated& e, const Scene& s) const = 0;
  double weight() const { return weight_; }

 private:
  double weight_;
};

// Minus the distance gained along the reference (m).
class ProgressTerm final : public CostTerm {
 public:
  using CostTerm::CostTerm;
  std::string_view name() const override { return "progress"; }
  Cost evaluate(const Evaluated& e, const Scene& s) const override;
};

// Integral of the squared lateral offset from the lane centre (m² s).
class LaneOffsetTerm final : public CostTerm {
 public:
  using CostTerm::CostTerm;
  std::string_view name() const override { return "lane_offset"; }
  Cost evaluate(const Evaluated& e, const Scene& s) const override;
};

// Integral of a², jerk² and (v²κ)² with their own factors; hard above the lateral bound.
class ComfortTerm final : public CostTerm {
 public:
  ComfortTerm(double weight, double accel_factor, double jerk_factor, double lateral_factor, double lateral_bound)
      : CostTerm(weight), fa_(accel_factor), fj_(jerk_factor), fl_(lateral_factor), lat_bound_(lateral_bound) {}
  std::string_view name() const override { return "comfort"; }
  Cost evaluate(const Evaluated& e, const Scene& s) const override;

 private:
  double fa_, fj_, fl_, lat_bound_;
};

// Integral of (v − v_ref)² above the reference speed, `under_factor` × (v_ref − v)² below
// it (small, so that a clearance or a stop outweighs it) and `overspeed_factor` × (v − limit)²
// above the legal limit.
class SpeedTerm final : public CostTerm {
 public:
  SpeedTerm(double weight, double under_factor, double overspeed_factor)
      : CostTerm(weight), under_(under_factor), over_(overspeed_factor) {}
  std::string_view name() const override { return "speed"; }
  Cost evaluate(const Evaluated& e, const Scene& s) const override;

 private:
  double under_, over_;
};

// A required stop (red light's stop line, the route's goal): passing it is hard, unless the
// start state cannot stop before it any more (Scene::can_stop, from braking_distance with
// the jerk limit): then the overshoot is soft.
class StopTerm final : public CostTerm {
 public:
  using CostTerm::CostTerm;
  std::string_view name() const override { return "stop"; }
  Cost evaluate(const Evaluated& e, const Scene& s) const override;
};

struct ClearanceParams {
  double collision_margin = 0.3;  // m between boxes that is hard up to hard_horizon
  double vru_margin = 0.5;        // m added for pedestrians and cyclists
  double soft_clearance = 1.0;    // m beyond the margin where the soft cost starts
  double hard_horizon = 4.0;      // s
  double time_gap = 1.5;          // s to an object ahead in the path
  double min_gap = 4.0;           // m at standstill
  double gap_factor = 0.2;        // of (shortfall + shortfall²) of the gap against the clearance²
  double lateral_overlap = 0.3;   // m: an object this close sideways is "in the path"
};

// Clearance of the footprint box to every predicted object box at the same time (hard unless
// the object is behind the body: braking for one closing from behind makes it worse); the
// time gap to objects ahead in the path.
class ClearanceTerm final : public CostTerm {
 public:
  ClearanceTerm(double weight, ClearanceParams p) : CostTerm(weight), p_(p) {}
  std::string_view name() const override { return "clearance"; }
  Cost evaluate(const Evaluated& e, const Scene& s) const override;

 private:
  ClearanceParams p_;
};

// Lethal costmap cells inside the driving area (Scene::set_costmap) under the footprint
// grown by `margin`: hard (after the first `grace` m driven, so that a start already that
// close can still leave); within `margin + soft` they cost (linear in the shortfall). Cells
// ahead in the footprint's lane closer than the gap (min_gap + time_gap · v) cost
// gap_factor · (shortfall + shortfall²) (ClearanceParams; standard_terms rescales the factor
// so that it costs what an object's gap costs). An unknown cell under the body's centre costs
// `unknown_cost` per second.
class CostmapTerm final : public CostTerm {
 public:
  CostmapTerm(double weight, double margin, double soft, double unknown_cost, double grace, ClearanceParams gap)
      : CostTerm(weight), margin_(margin), soft_(soft), unknown_(unknown_cost), grace_(grace), gap_(gap) {}
  std::string_view name() const override { return "costmap"; }
  Cost evaluate(const Evaluated& e, const Scene& s) const override;

 private:
  double margin_, soft_, unknown_, grace_;
  ClearanceParams gap_;
};

// The footprint's corners against the driving area's free widths: outside is hard (beyond
// where the start already was), closer than `margin` to an edge is soft.
class AreaTerm final : public CostTerm {
 public:
  AreaTerm(double weight, double margin) : CostTerm(weight), margin_(margin) {}
  std::string_view name() const override { return "driving_area"; }
  Cost evaluate(const Evaluated& e, const Scene& s) const override;

 private:
  double margin_;
};

// Squared lateral distance to the previous best at the same times (no path jitter between
// cycles; lateral only, so that the previous plan's speed never holds the vehicle back).
class ConsistencyTerm final : public CostTerm {
 public:
  using CostTerm::CostTerm;
  std::string_view name() const override { return "consistency"; }
  Cost evaluate(const Evaluated& e, const Scene& s) const override;
};

// The shipped set of terms and their weights (the plugin's parameters; README).
struct TermWeights {
  double progress = 0.5, lane = 1.0;
  double comfort = 1.0, comfort_accel = 0.2, comfort_jerk = 0.2, comfort_lateral = 0.2, lateral_bound = 4.0;
  double speed = 1.0, under_factor = 0.1, overspeed_factor = 20;
  double stop = 10;
  double clearance = 20;
  ClearanceParams clearance_params;
  double costmap = 5, costmap_margin = 0.3, costmap_soft = 0.7, unknown_cost = 0.05;
  double area = 20, area_margin = 0.2;
  double consistency = 0.2;
};
// The shipped terms in their order; `costmap_grace` is the distance after which an occupied
// cell is hard (the half width).
std::vector<std::unique_ptr<CostTerm>> standard_terms(const TermWeights& w, double costmap_grace);

// How far the footprint at `p` reaches beyond the area (m; <= 0 inside).
double area_violation(const PoseSample& p, const Frenet& f, const Scene& s);

}  // namespace onestack::pso
