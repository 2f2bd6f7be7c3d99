#pragma once
// The PSO planner's core (docs/pso_planner.md), free of the runtime: a tree pre-planner
// seeds the swarm, PSO optimises (offset, speed) knots against the sum of the cost terms, and the
// best rollout is the plan (a braking rollout along it when no particle is feasible).
#include <chrono>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "costs.hpp"
#include "rollout.hpp"
#include "scene.hpp"
#include "swarm.hpp"

namespace onestack::pso {

// The pre-planner: a tree over M stages; each node sets the knots of its stage to one
// lateral target (a fraction of the free width on that side) and one speed action (cruise
// at the reference speed, hold, stop), later stages holding them; beam search keeps the
// cheapest nodes per stage, at least one per action and per target.
struct TreeParams {
  std::size_t stages = 4;               // M stages over the horizon (at most the knots)
  std::size_t beam = 8;                 // nodes kept per stage
  std::size_t seeds = 6;                // distinct leaves that become particles
  std::vector<double> lateral = {-1.0, -0.7, -0.4, 0.0, 0.4, 0.7, 1.0};  // targets, fractions of the free width per side
  double comfort_decel = 2.0;           // m/s^2 of the stop action
  double distinct_offset = 0.5;         // m apart at the end (or 2 m/s) for two seeds to be distinct
  double edge_margin = 0.3;             // m kept from the area's edge by the ±1 targets
};

struct PlannerParams {
  ControlSpace space;
  Limits limits;
  SwarmParams swarm;
  TreeParams tree;
  std::size_t threads = 2;
  double infeasible_cost = 1e4;        // added once per infeasible rollout
  double violation_factor = 1e3;       // times the summed hard violation
  double sample_spread = 0.5;          // random particles: increments of this share of the rate limits
  double fallback_decel = 3.0;         // m/s^2 braking when nothing is feasible
  double fallback_jerk = 5.0;          // m/s^3 jerk of that braking
  double deadline = 0;                 // s of wall time for the PSO loop (0: none; stops it early)
};

struct TermValue {
  std::string_view name;
  double weighted = 0, hard = 0;
};

struct Result {
  std::vector<PoseSample> poses;  // the plan (equitemporal)
  std::vector<double> knots;      // its particle
  double cost = 0;
  bool feasible = false;
  bool fallback = false;          // braking: no feasible particle
  bool deadline_hit = false;
  std::size_t iterations = 0;
  std::size_t seeds = 0;          // particles from the tree
  std::vector<double> history;    // g's cost per iteration
  std::vector<TermValue> terms;   // the plan's cost per term
};

class Planner {
 public:
  explicit Planner(PlannerParams p);
  void add_term(std::unique_ptr<CostTerm> term) { terms_.push_back(std::move(term)); }
  const std::vector<std::unique_ptr<CostTerm>>& terms() const { return terms_; }
  const PlannerParams& params() const { return p_; }

  // One planning cycle. `previous` (nullable) is last cycle's best particle already shifted
  // to this cycle's start time (shift_knots). `cycle` keys the random streams.
  const Result& plan(const StartState& start, const Scene& scene, const std::vector<double>* previous, std::uint64_t cycle);

  // Cost of a particle (rolled out); `hard` receives the summed violation.
  double evaluate(const StartState& start, const Scene& scene, double* particle, std::vector<PoseSample>& poses,
                  std::vector<Frenet>& frenet, double* hard = nullptr) const;
  // Σ weight·soft + infeasible penalty of a rollout and its projections.
  double score(const std::vector<PoseSample>& poses, const std::vector<Frenet>& frenet, const Scene& scene, double* hard,
               std::vector<TermValue>* per_term = nullptr) const;

  // The box of each knot: offsets within the widest free width ahead, speeds from the start
  // state and the internal limits.
  void bounds(const StartState& start, const Scene& scene, std::vector<double>& lo, std::vector<double>& hi) const;
  // Last cycle's knots evaluated `elapsed` later (the series held past the horizon).
  static void shift_knots(const ControlSpace& cs, const std::vector<double>& knots, double d0, double v0, double elapsed,
                          std::vector<double>& out);
  // The tree's leaves (as particles) for a scene; exposed for tests.
  std::span<const std::vector<double>> tree_seeds(const StartState& start, const Scene& scene);

 private:
  enum class SpeedAction { kCruise, kHold, kStop };
  struct Node {
    std::vector<double> knots;
    std::vector<PoseSample> poses;
    std::vector<Frenet> frenet;
    double cost = 0;
    double lateral = 0;
    SpeedAction action = SpeedAction::kCruise;
  };
  // The knots of stage m (and all later) of `child` from its parent's rollout.
  void set_stage(const Scene& scene, const StartState& start, const Node& parent, std::size_t m, std::size_t stages, Node& child) const;

  PlannerParams p_;
  std::vector<std::unique_ptr<CostTerm>> terms_;
  WorkPool pool_;
  Swarm swarm_;
  Result result_;
  std::vector<double> lo_, hi_;
  std::vector<std::vector<PoseSample>> poses_;  // per particle
  std::vector<std::vector<Frenet>> frenet_;
  std::vector<Node> nodes_, next_;
  std::vector<std::vector<double>> seeds_;
  std::vector<Frenet> frenet_scratch_;
  std::vector<double> hard_, seed_d_, seed_v_, stop_knots_, fallback_knots_;
  std::vector<std::size_t> order_;
};

}  // namespace onestack::pso
