// PSO planner: plan time per cycle and final cost against swarm size and iterations, on
// planning inputs captured from scenario runs (pso_planner's `capture` parameter; the script
// tools/bench-pso makes them from the suite).
//   onestack_bench_pso CAPTURE... [--threads N] [--json FILE]
//   onestack_bench_pso CAPTURE... --explain     (each scene's plan with the shipped
//                                                settings, cost per term and per seed;
//                                                PSO_DEBUG_COSTMAP=1 also lists the lethal
//                                                cells and the first occupied pose)
// Every configuration plans every captured scene with a fresh planner (the shipped terms
// and weights), one thread unless --threads; times are wall time of Planner::plan.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "capture.hpp"
#include "planner.hpp"

using Clock = std::chrono::steady_clock;
using namespace onestack::pso;

namespace {
double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
}
}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> files;
  std::size_t threads = 1;
  std::string json;
  bool explain = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--threads" && i + 1 < argc) threads = std::stoul(argv[++i]);
    else if (a == "--json" && i + 1 < argc) json = argv[++i];
    else if (a == "--explain") explain = true;
    else files.push_back(a);
  }
  std::vector<Capture> scenes;
  try {
    for (const auto& f : files) {
      std::ifstream in(f, std::ios::binary);
      if (!in) {
        std::fprintf(stderr, "error: cannot read %s\n", f.c_str());
        return 2;
      }
      for (std::size_t k = 0;; ++k) {
        Capture c;
        if (!read_capture(in, c, k)) break;
        scenes.push_back(std::move(c));
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
  if (scenes.empty()) {
    std::printf("skipped: no captured scenes given\n");
    return 0;
  }
  for (auto& c : scenes) c.scene.costmap = c.scene.costmap ? &c.costmap : nullptr;  // after the vector moved
  std::printf("%zu scenes, %zu thread(s)\n", scenes.size(), threads);
  if (explain) {
    for (std::size_t k = 0; k < scenes.size(); ++k) {
      const auto& c = scenes[k];
      PlannerParams p;
      p.limits = c.limits;
      p.threads = threads;
      Planner pl(p);
      for (auto& t : standard_terms(TermWeights{}, c.scene.ego.half_width)) pl.add_term(std::move(t));
      const Result& r = pl.plan(c.start, c.scene, c.previous.empty() ? nullptr : &c.previous, 1);
      std::printf("scene %zu: v0 %.2f at (%.1f, %.1f) objects %zu stop %.1f  cost %.2f %s, end v %.2f after %.1f m\n", k,
                  c.start.v, c.start.x, c.start.y, c.scene.obstacle_count, c.scene.has_stop ? c.scene.stop_s : -1.0, r.cost,
                  r.fallback ? "FALLBACK" : "feasible", r.poses.back().v, r.poses.back().s);
      for (const auto& t : r.terms) std::printf("    %-13s %10.3f  hard %.3f\n", std::string(t.name).c_str(), t.weighted, t.hard);
      if (getenv("PSO_DEBUG_COSTMAP") && !c.scene.lethal_begin.empty()) {
        const auto& st = c.scene.reference.stations();
        for (std::size_t q = 0; q + 1 < c.scene.lethal_begin.size(); ++q)
          for (auto j = c.scene.lethal_begin[q]; j < c.scene.lethal_begin[q + 1]; ++j)
            std::printf("    lethal at station %zu (%.2f, %.2f) d %.2f (left %.2f right %.2f)\n", q, st[q].x + st[q].nx * c.scene.lethal_d[j],
                        st[q].y + st[q].ny * c.scene.lethal_d[j], c.scene.lethal_d[j], st[q].left, st[q].right);
      }
      // The pre-planner's seeds: what each would have cost.
      std::vector<PoseSample> poses;
      std::vector<Frenet> fr;
      std::vector<TermValue> terms;
      for (auto knots : pl.tree_seeds(c.start, c.scene)) {
        double hard = 0;
        const double cost = pl.evaluate(c.start, c.scene, knots.data(), poses, fr, &hard);
        pl.score(poses, fr, c.scene, &hard, &terms);
        std::printf("  seed: cost %.2f, end v %.2f d %.2f after %.1f m; hard:", cost, poses.back().v, fr.back().d, poses.back().s);
        for (const auto& t : terms)
          if (t.hard > 0) std::printf(" %s %.3f", std::string(t.name).c_str(), t.hard);
        std::printf("; soft:");
        for (const auto& t : terms)
          if (t.weighted != 0) std::printf(" %s %.2f", std::string(t.name).c_str(), t.weighted);
        std::printf("\n");
        if (c.scene.costmap && getenv("PSO_DEBUG_COSTMAP"))
          for (const auto& q : poses) {
            const auto* cell = c.scene.costmap->cell_at(q.x + c.scene.ego.to_centre * q.ch, q.y + c.scene.ego.to_centre * q.sh);
            if (cell && *cell >= 253) {
              std::printf("    first occupied body centre at t %.1f (%.2f, %.2f) value %d\n", q.t, q.x, q.y, *cell);
              break;
            }
          }
      }
    }
    return 0;
  }
  std::printf("%9s %10s %10s %10s %10s %12s %9s\n", "particles", "iterations", "median_ms", "p99_ms", "max_ms", "mean_cost", "feasible");
  std::string out = "[";
  for (std::size_t particles : {20, 40, 80})
    for (std::size_t iterations : {5, 10, 20, 40}) {
      std::vector<double> ms, cost;
      std::size_t feasible = 0;
      for (const auto& c : scenes) {
        PlannerParams p;
        p.limits = c.limits;
        p.threads = threads;
        p.swarm.particles = particles;
        p.swarm.iterations = iterations;
        Planner pl(p);
        for (auto& t : standard_terms(TermWeights{}, c.scene.ego.half_width)) pl.add_term(std::move(t));
        const auto t0 = Clock::now();
        const Result& r = pl.plan(c.start, c.scene, c.previous.empty() ? nullptr : &c.previous, 1);
        ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
        cost.push_back(r.cost);
        feasible += r.feasible;
      }
      double mean = 0;
      for (double x : cost) mean += x / static_cast<double>(cost.size());
      const double med = quantile(ms, 0.5), p99 = quantile(ms, 0.99), mx = *std::max_element(ms.begin(), ms.end());
      std::printf("%9zu %10zu %10.2f %10.2f %10.2f %12.2f %8.1f%%\n", particles, iterations, med, p99, mx, mean,
                  100.0 * static_cast<double>(feasible) / static_cast<double>(scenes.size()));
      char buf[256];
      std::snprintf(buf, sizeof buf, "%s{\"particles\":%zu,\"iterations\":%zu,\"median_ms\":%.3f,\"p99_ms\":%.3f,\"max_ms\":%.3f,\"mean_cost\":%.3f,\"feasible\":%zu}",
                    out.size() > 1 ? "," : "", particles, iterations, med, p99, mx, mean, feasible);
      out += buf;
    }
  out += "]\n";
  if (!json.empty()) std::ofstream(json) << out;
  return 0;
}
