#pragma once
// The judge's check of the prediction stage against the simulator's ground truth (not a
// nuPlan metric; in result.json and the report): every 0.5 s each predicted object is
// matched to the nearest moving actor (within `gate`), and its hypotheses are compared with
// where that actor really went. ADE (mean displacement over the points after 0 up to H)
// and FDE (displacement at H, interpolated between the points around it) of the most
// probable hypothesis, minFDE over all of them, and the miss rate of the most probable
// one (FDE above `miss_m`), at H = 3 s and 5 s; each also for the samples where the actor
// turned (heading changed by more than `turn_rad` within H: junctions and curves). A
// sample counts only where the hypothesis reaches H and the truth lasts to t + H.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <vector>

namespace onestack::sim::judge {

struct TruthPoint {
  double t = 0, x = 0, y = 0, heading = 0, speed = 0;
};
struct PredictedPath {
  double probability = 0;
  std::vector<TruthPoint> points;  // t relative to the sample's time
};
struct PredictionSample {
  double t = 0;
  std::uint64_t actor = 0;
  std::vector<PredictedPath> hypotheses;  // most probable first
};
struct PredictionParams {
  double gate = 2.0, miss_m = 2.0, turn_rad = 0.35, moving_speed = 1.0;
};
struct HorizonStats {
  std::size_t n = 0;
  double ade = 0, fde = 0, min_fde = 0, miss = 0;  // means (miss: fraction)
};
struct PredictionResult {
  bool evaluated = false;
  HorizonStats all3, all5, turning3, turning5;
};

// Linear interpolation of a time-sorted track at t; false outside it.
inline bool truth_at(const std::vector<TruthPoint>& tr, double t, TruthPoint& out) {
  if (tr.empty() || t < tr.front().t - 1e-9 || t > tr.back().t + 1e-9) return false;
  const auto it = std::lower_bound(tr.begin(), tr.end(), t, [](const TruthPoint& p, double v) { return p.t < v; });
  if (it == tr.end()) {
    out = tr.back();
    return true;
  }
  if (it == tr.begin()) {
    out = tr.front();
    return true;
  }
  const auto& a = *(it - 1);
  const auto& b = *it;
  const double f = b.t > a.t ? (t - a.t) / (b.t - a.t) : 0;
  out = {t, a.x + f * (b.x - a.x), a.y + f * (b.y - a.y), b.heading, a.speed + f * (b.speed - a.speed)};
  return true;
}

inline PredictionResult evaluate_prediction(const std::vector<PredictionSample>& samples,
                                            const std::map<std::uint64_t, std::vector<TruthPoint>>& truth,
                                            const PredictionParams& p) {
  PredictionResult r;
  struct Acc {
    std::size_t n = 0;
    double ade = 0, fde = 0, min_fde = 0, miss = 0;
    void add(double a, double f, double mf, bool m) { ++n, ade += a, fde += f, min_fde += mf, miss += m ? 1 : 0; }
    HorizonStats done() const {
      return n ? HorizonStats{n, ade / n, fde / n, min_fde / n, miss / n} : HorizonStats{};
    }
  } a3, a5, t3, t5;
  for (const auto& s : samples) {
    auto it = truth.find(s.actor);
    if (it == truth.end() || s.hypotheses.empty()) continue;
    TruthPoint now;
    if (!truth_at(it->second, s.t, now)) continue;
    for (double H : {3.0, 5.0}) {
      TruthPoint end;
      if (!truth_at(it->second, s.t + H, end)) continue;
      const bool turning = std::abs(std::remainder(end.heading - now.heading, 2 * M_PI)) > p.turn_rad;
      double fde_min = INFINITY, ade = 0, fde = NAN;
      for (std::size_t k = 0; k < s.hypotheses.size(); ++k) {
        const auto& pts = s.hypotheses[k].points;
        double sum = 0, last = NAN;
        std::size_t n = 0;
        for (std::size_t i = 0; i < pts.size(); ++i) {
          const auto& q = pts[i];
          TruthPoint g;
          if (q.t > H + 1e-9) {
            // FDE at H between this point and the one before it.
            if (i > 0 && pts[i - 1].t < H && truth_at(it->second, s.t + H, g)) {
              const double f = (H - pts[i - 1].t) / (q.t - pts[i - 1].t);
              last = std::hypot(pts[i - 1].x + f * (q.x - pts[i - 1].x) - g.x, pts[i - 1].y + f * (q.y - pts[i - 1].y) - g.y);
            }
            break;
          }
          if (!truth_at(it->second, s.t + q.t, g)) break;
          const double e = std::hypot(q.x - g.x, q.y - g.y);
          if (q.t > 1e-9) sum += e, ++n;
          last = std::abs(q.t - H) < 1e-6 ? e : NAN;
        }
        if (!n || !std::isfinite(last)) continue;
        fde_min = std::min(fde_min, last);
        if (k == 0) ade = sum / n, fde = last;
      }
      if (std::isnan(fde)) continue;
      auto& acc = H < 4 ? a3 : a5;
      acc.add(ade, fde, fde_min, fde > p.miss_m);
      if (turning) (H < 4 ? t3 : t5).add(ade, fde, fde_min, fde > p.miss_m);
    }
  }
  r.all3 = a3.done(), r.all5 = a5.done(), r.turning3 = t3.done(), r.turning5 = t5.done();
  r.evaluated = r.all3.n > 0 || r.all5.n > 0;
  return r;
}

}  // namespace onestack::sim::judge
