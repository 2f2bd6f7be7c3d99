#include "planner.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace onestack::pso {
namespace {
constexpr double kWorst = 1e300;
}  // namespace

Planner::Planner(PlannerParams p) : p_(std::move(p)), pool_(p_.threads) {
  p_.tree.stages = std::clamp<std::size_t>(p_.tree.stages, 1, p_.space.knots);
  const std::size_t branches = p_.tree.lateral.size() * 3;
  // The beam keeps at least one node per action and per target (3 + targets).
  const std::size_t kept = std::max<std::size_t>(std::max<std::size_t>(1, p_.tree.beam), 3 + p_.tree.lateral.size());
  const std::size_t slots = std::max(p_.swarm.particles, kept * branches);
  const std::size_t steps = p_.space.steps() + 1, dims = p_.space.dims();
  poses_.resize(slots), frenet_.resize(slots);
  for (auto& v : poses_) v.reserve(steps);
  for (auto& v : frenet_) v.reserve(steps);
  hard_.assign(slots, 0.0);
  nodes_.resize(slots), next_.resize(slots);
  for (auto* list : {&nodes_, &next_})
    for (auto& n : *list) n.poses.reserve(steps), n.frenet.reserve(steps), n.knots.reserve(dims);
  result_.poses.reserve(steps);
  result_.history.reserve(p_.swarm.iterations + 2);
  seed_d_.resize(p_.tree.seeds), seed_v_.resize(p_.tree.seeds), order_.reserve(slots);
  seeds_.resize(p_.tree.seeds);
  for (auto& sd : seeds_) sd.reserve(dims);
  frenet_scratch_.reserve(steps);
}

void Planner::bounds(const StartState& s, const Scene& scene, std::vector<double>& lo, std::vector<double>& hi) const {
  const auto& cs = p_.space;
  const auto& l = p_.limits;
  const std::size_t n = cs.knots;
  lo.resize(2 * n), hi.resize(2 * n);
  double left = 0, right = 0;
  for (std::size_t k = scene.start_station; k < scene.reference.stations().size(); ++k) {
    left = std::max(left, scene.reference.stations()[k].left - scene.ego.half_width);
    right = std::max(right, scene.reference.stations()[k].right - scene.ego.half_width);
  }
  const double v0 = std::clamp(s.v, 0.0, l.v_max);
  for (std::size_t k = 0; k < n; ++k) {
    const double t = cs.knot_time(k);
    lo[k] = -right, hi[k] = left;
    lo[n + k] = std::max(0.0, v0 - l.d_max * t);
    hi[n + k] = std::min(l.v_max, v0 + l.a_max * t);
  }
}

void Planner::shift_knots(const ControlSpace& cs, const std::vector<double>& knots, double d0, double v0, double elapsed,
                          std::vector<double>& out) {
  const std::size_t n = cs.knots;
  out.resize(2 * n);
  if (knots.size() != 2 * n) return;
  for (std::size_t k = 0; k < n; ++k) {
    const double t = cs.knot_time(k) + elapsed;
    out[k] = knot_value(knots.data(), n, d0, t, cs.horizon);
    out[n + k] = knot_value(knots.data() + n, n, v0, t, cs.horizon);
  }
}

double Planner::score(const std::vector<PoseSample>& poses, const std::vector<Frenet>& frenet, const Scene& scene, double* hard,
                      std::vector<TermValue>* per_term) const {
  const Evaluated e{poses, frenet, p_.space.dt};
  double total = 0, violation = 0;
  if (per_term) per_term->clear();
  for (const auto& t : terms_) {
    const Cost c = t->evaluate(e, scene);
    total += t->weight() * c.soft;
    violation += c.hard;
    if (per_term) per_term->push_back({t->name(), t->weight() * c.soft, c.hard});
  }
  // A term that returns NaN or infinity (bad input it did not catch) makes the rollout the
  // worst infeasible one, never the best.
  if (!std::isfinite(total) || !std::isfinite(violation)) {
    if (hard) *hard = kWorst;
    return kWorst;
  }
  if (hard) *hard = violation;
  if (violation > 0) total += p_.infeasible_cost + p_.violation_factor * violation;
  return total;
}

double Planner::evaluate(const StartState& start, const Scene& scene, double* particle, std::vector<PoseSample>& poses,
                         std::vector<Frenet>& frenet, double* hard) const {
  rollout(p_.space, p_.limits, scene.reference, scene.start_station, start, particle, poses, frenet, false);
  return score(poses, frenet, scene, hard);
}

void Planner::set_stage(const Scene& scene, const StartState& start, const Node& parent, std::size_t m, std::size_t stages,
                        Node& child) const {
  const auto& cs = p_.space;
  const auto& tp = p_.tree;
  const auto& st = scene.reference.stations();
  const std::size_t n = cs.knots, first = m * n / stages;
  const double seg = cs.horizon / static_cast<double>(n);
  if (&parent != &child) child.knots.assign(parent.knots.begin(), parent.knots.end());
  const auto pose_at = [&](double t) {
    return std::min(parent.poses.size() - 1, static_cast<std::size_t>(std::lround(t / cs.dt)));
  };
  const double t_stage = static_cast<double>(first) * seg;
  const double v_stage = parent.poses[pose_at(t_stage)].v;
  double v_prev = first == 0 ? std::max(0.0, start.v) : child.knots[n + first - 1];
  for (std::size_t k = first; k < n; ++k) {
    const double t = cs.knot_time(k);
    const std::size_t i = pose_at(t);
    const auto& at = st[parent.frenet[i].station];
    const double free = child.lateral >= 0 ? at.left : at.right;
    child.knots[k] = child.lateral * std::max(0.0, free - scene.ego.half_width - tp.edge_margin);
    double v = v_stage;
    if (child.action == SpeedAction::kCruise) v = at.v_ref;
    if (child.action == SpeedAction::kStop) v = std::max(0.0, v_stage - tp.comfort_decel * (t - t_stage));
    v = std::clamp(v, std::max(0.0, v_prev - p_.limits.d_max * seg), std::min(p_.limits.v_max, v_prev + p_.limits.a_max * seg));
    child.knots[n + k] = v_prev = v;
  }
}

std::span<const std::vector<double>> Planner::tree_seeds(const StartState& s, const Scene& scene) {
  const auto& tp = p_.tree;
  const auto& cs = p_.space;
  const std::size_t stages = tp.stages, n = cs.knots;
  static constexpr SpeedAction kActions[] = {SpeedAction::kCruise, SpeedAction::kHold, SpeedAction::kStop};
  const std::size_t branches = tp.lateral.size() * 3;
  // The root: keep the current offset and speed.
  Node& root = nodes_[0];
  root.knots.assign(2 * n, 0.0);
  const double d0 = scene.reference.project(s.x, s.y, scene.start_station, 40).d;
  for (std::size_t k = 0; k < n; ++k) root.knots[k] = d0, root.knots[n + k] = std::max(0.0, s.v);
  rollout(cs, p_.limits, scene.reference, scene.start_station, s, root.knots.data(), root.poses, root.frenet, false);
  std::size_t alive = 1;
  for (std::size_t m = 0; m < stages; ++m) {
    const std::size_t children = alive * branches;
    auto expand = [&](std::size_t c) {
      const Node& parent = nodes_[c / branches];
      Node& child = next_[c];
      const std::size_t b = c % branches;
      child.lateral = tp.lateral[b / 3];
      child.action = kActions[b % 3];
      set_stage(scene, s, parent, m, stages, child);
      rollout(cs, p_.limits, scene.reference, scene.start_station, s, child.knots.data(), child.poses, child.frenet, false);
      // Cruise reads the reference speed where the vehicle is at each knot: once more from
      // the child's own rollout (the parent's positions differ once the speed changes).
      if (child.action == SpeedAction::kCruise) {
        set_stage(scene, s, child, m, stages, child);
        rollout(cs, p_.limits, scene.reference, scene.start_station, s, child.knots.data(), child.poses, child.frenet, false);
      }
      child.cost = score(child.poses, child.frenet, scene, nullptr);
    };
    pool_.run(children, expand);
    // The cheapest child of each speed action and of each lateral target first, then the
    // rest by cost: the swarm starts with stop, follow and both sides.
    order_.resize(children);
    std::iota(order_.begin(), order_.end(), 0);
    // By cost, ties by index (std::sort: stable_sort allocates a buffer on every call).
    const auto cheaper = [&](std::size_t a, std::size_t b) {
      return next_[a].cost < next_[b].cost || (next_[a].cost == next_[b].cost && a < b);
    };
    std::sort(order_.begin(), order_.end(), cheaper);
    std::size_t front = 0;
    const auto promote = [&](auto same) {
      for (std::size_t q = 0; q < front; ++q)
        if (same(next_[order_[q]])) return;
      for (std::size_t k = front; k < children; ++k)
        if (same(next_[order_[k]])) {
          std::rotate(order_.begin() + static_cast<std::ptrdiff_t>(front), order_.begin() + static_cast<std::ptrdiff_t>(k),
                      order_.begin() + static_cast<std::ptrdiff_t>(k + 1));
          ++front;
          return;
        }
    };
    for (SpeedAction a : kActions) promote([a](const Node& x) { return x.action == a; });
    for (double l : tp.lateral) promote([l](const Node& x) { return x.lateral == l; });
    std::sort(order_.begin(), order_.begin() + static_cast<std::ptrdiff_t>(front), cheaper);
    alive = m + 1 < stages ? std::max(front, std::min(tp.beam, children)) : children;
    for (std::size_t k = 0; k < alive; ++k) std::swap(nodes_[k], next_[order_[k]]);
  }
  // Distinct leaves in that order.
  std::size_t chosen = 0;
  for (std::size_t k = 0; k < alive && chosen < tp.seeds; ++k) {
    const Node& x = nodes_[k];
    const double d = x.frenet.back().d, v = x.poses.back().v;
    bool distinct = true;
    for (std::size_t c = 0; c < chosen && distinct; ++c)
      distinct = std::abs(d - seed_d_[c]) >= tp.distinct_offset || std::abs(v - seed_v_[c]) >= 2.0;
    if (!distinct) continue;
    seed_d_[chosen] = d, seed_v_[chosen] = v;
    seeds_[chosen++].assign(x.knots.begin(), x.knots.end());
  }
  return {seeds_.data(), chosen};
}

const Result& Planner::plan(const StartState& start, const Scene& scene, const std::vector<double>* previous, std::uint64_t cycle) {
  const auto t0 = std::chrono::steady_clock::now();
  const auto& cs = p_.space;
  const std::size_t n = cs.knots, dims = cs.dims(), particles = std::max<std::size_t>(2, p_.swarm.particles);
  bounds(start, scene, lo_, hi_);
  const auto seeds = tree_seeds(start, scene);
  swarm_.reset(particles, dims);
  std::size_t filled = 0;
  for (const auto& sd : seeds)
    if (filled + 2 < particles) std::copy(sd.begin(), sd.end(), swarm_.position(filled++));
  result_.seeds = filled;
  if (previous && previous->size() == dims) std::copy(previous->begin(), previous->end(), swarm_.position(filled++));
  {  // a stop particle: the current offset, braking at the comfort deceleration
    double* x = swarm_.position(filled++);
    const double d0 = scene.reference.project(start.x, start.y, scene.start_station, 40).d;
    for (std::size_t k = 0; k < n; ++k)
      x[k] = d0, x[n + k] = std::max(0.0, start.v - p_.tree.comfort_decel * cs.knot_time(k));
  }
  // The rest: random walks around the seeds, increments within a share of the rate limits.
  const std::size_t bases = std::max<std::size_t>(1, filled);
  const double seg = cs.horizon / static_cast<double>(n);
  const double lateral_step = p_.sample_spread * 0.5 * (hi_[0] - lo_[0]);
  for (std::size_t i = filled; i < particles; ++i) {
    double* x = swarm_.position(i);
    const double* base = swarm_.position(i % bases);
    double dd = 0, dv = 0;
    for (std::size_t k = 0; k < n; ++k) {
      dd += lateral_step * (2 * uniform(key(p_.swarm.seed, cycle, i, ~0ull, k)) - 1) / static_cast<double>(n);
      dv += p_.sample_spread * seg *
            (uniform(key(p_.swarm.seed, cycle, i, ~0ull, n + k)) * (p_.limits.a_max + p_.limits.d_max) - p_.limits.d_max);
      x[k] = base[k] + dd;
      x[n + k] = base[n + k] + dv;
    }
  }
  auto eval = [&](std::size_t i, double* x) { return evaluate(start, scene, x, poses_[i], frenet_[i], &hard_[i]); };
  double best_hard = 0;
  auto improved = [&](std::size_t i) {
    result_.poses.assign(poses_[i].begin(), poses_[i].end());
    frenet_scratch_.assign(frenet_[i].begin(), frenet_[i].end());
    best_hard = hard_[i];
  };
  const auto deadline = p_.deadline > 0 ? t0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                                   std::chrono::duration<double>(p_.deadline))
                                        : std::chrono::steady_clock::time_point::max();
  swarm_.run(p_.swarm, lo_.data(), hi_.data(), cycle, pool_, eval, improved, deadline);
  result_.knots.assign(swarm_.best(), swarm_.best() + dims);
  result_.cost = swarm_.best_cost();
  result_.iterations = swarm_.iterations_run();
  result_.deadline_hit = swarm_.deadline_hit();
  result_.history.assign(swarm_.history().begin(), swarm_.history().end());
  result_.feasible = best_hard <= 0;
  result_.fallback = false;
  if (!result_.feasible) {
    // Nothing feasible: brake at the fallback deceleration and jerk, along the best path's
    // offsets or holding the current offset, whichever violates less; never the least-bad
    // colliding plan at speed.
    Limits braking = p_.limits;
    braking.d_max = std::max(braking.d_max, p_.fallback_decel);
    braking.jerk_max = std::max(braking.jerk_max, p_.fallback_jerk);
    const double d0 = scene.reference.project(start.x, start.y, scene.start_station, 40).d;
    double best = kWorst;
    for (int option = 0; option < 2; ++option) {
      fallback_knots_ = result_.knots;
      for (std::size_t k = 0; k < n; ++k) {
        if (option == 1) fallback_knots_[k] = d0;
        fallback_knots_[n + k] = 0.0;
      }
      rollout(cs, braking, scene.reference, scene.start_station, start, fallback_knots_.data(), poses_[option], frenet_[option], false);
      double hard = 0;
      score(poses_[option], frenet_[option], scene, &hard);
      if (hard < best) best = hard, result_.poses.assign(poses_[option].begin(), poses_[option].end()),
                                   frenet_scratch_.assign(frenet_[option].begin(), frenet_[option].end());
    }
    result_.fallback = true;
  }
  score(result_.poses, frenet_scratch_, scene, nullptr, &result_.terms);
  return result_;
}

}  // namespace onestack::pso
