#include "scene.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace onestack::pso {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Nearest point on segment a-b to p: parameter and squared distance.
inline double seg_param(double ax, double ay, double bx, double by, double px, double py) {
  const double dx = bx - ax, dy = by - ay, l2 = dx * dx + dy * dy;
  return l2 > 0 ? std::clamp(((px - ax) * dx + (py - ay) * dy) / l2, 0.0, 1.0) : 0.0;
}

std::array<msgs::Point2, 4> corners(msgs::Point2 c, double h, double l, double w) {
  const double ch = std::cos(h), sh = std::sin(h);
  auto at = [&](double lx, double ly) { return msgs::Point2{c.x + lx * ch - ly * sh, c.y + lx * sh + ly * ch}; };
  return {at(l, w), at(l, -w), at(-l, -w), at(-l, w)};
}

double point_segment(msgs::Point2 p, msgs::Point2 a, msgs::Point2 b) {
  const double t = seg_param(a.x, a.y, b.x, b.y, p.x, p.y);
  return std::hypot(a.x + t * (b.x - a.x) - p.x, a.y + t * (b.y - a.y) - p.y);
}

}  // namespace

void Reference::build(const std::vector<msgs::Point2>& line, const std::vector<double>& s, const std::vector<double>& limit,
                      double s0, double s1, double ds) {
  ds_ = ds;
  st_.clear();
  if (line.size() < 2 || s.size() != line.size()) return;
  s0 = std::max(0.0, s0), s1 = std::min(s.back(), s1);
  std::size_t i = 1;
  for (double q = s0; q <= s1 + 1e-9; q += ds) {
    while (i + 1 < line.size() && s[i] < q) ++i;
    const double seg = std::max(1e-9, s[i] - s[i - 1]);
    const double f = std::clamp((q - s[i - 1]) / seg, 0.0, 1.0);
    Station t;
    t.x = line[i - 1].x + f * (line[i].x - line[i - 1].x);
    t.y = line[i - 1].y + f * (line[i].y - line[i - 1].y);
    t.heading = std::atan2(line[i].y - line[i - 1].y, line[i].x - line[i - 1].x);
    t.s = q - s0;
    t.limit = limit.empty() ? 0 : limit[std::min(i, limit.size() - 1)];
    st_.push_back(t);
  }
  // Curvature over a 4 m baseline (chord headings 2 m behind and ahead): a point-to-point
  // difference sees every kink where lanelets join.
  const std::size_t n = st_.size(), half = std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(2.0 / ds)));
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t a = k >= half ? k - half : 0, b = std::min(n - 1, k + half);
    if (k <= a || b <= k) continue;
    const double h0 = std::atan2(st_[k].y - st_[a].y, st_[k].x - st_[a].x);
    const double h1 = std::atan2(st_[b].y - st_[k].y, st_[b].x - st_[k].x);
    st_[k].kappa = std::remainder(h1 - h0, 2 * M_PI) / (0.5 * static_cast<double>(b - a) * ds);
  }
  // Smooth headings from neighbours (the segment heading jumps at polyline vertices).
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t a = k > 0 ? k - 1 : 0, b = std::min(n - 1, k + 1);
    if (b > a) st_[k].heading = std::atan2(st_[b].y - st_[a].y, st_[b].x - st_[a].x);
  }
  for (auto& t : st_) t.nx = -std::sin(t.heading), t.ny = std::cos(t.heading);
}

Frenet Reference::project(double x, double y, std::size_t hint, std::size_t window) const {
  Frenet f;
  if (st_.size() < 2 || !std::isfinite(x) || !std::isfinite(y)) return f;
  hint = std::min(hint, st_.size() - 1);
  const std::size_t lo = hint > window ? hint - window : 0, hi = std::min(st_.size() - 1, hint + window);
  double best = kInf;
  std::size_t bi = std::max<std::size_t>(lo, 1);
  double bt = 0;
  for (std::size_t k = std::max<std::size_t>(lo, 1); k <= hi; ++k) {
    const auto& a = st_[k - 1];
    const auto& b = st_[k];
    const double t = seg_param(a.x, a.y, b.x, b.y, x, y);
    const double px = a.x + t * (b.x - a.x) - x, py = a.y + t * (b.y - a.y) - y;
    const double d2 = px * px + py * py;
    if (d2 < best) best = d2, bi = k, bt = t;
  }
  const auto& a = st_[bi - 1];
  const auto& b = st_[bi];
  const double hx = b.x - a.x, hy = b.y - a.y, len = std::max(1e-9, std::hypot(hx, hy));
  f.station = bt < 0.5 ? bi - 1 : bi;
  f.s = a.s + bt * (b.s - a.s);
  // Signed lateral offset against the segment, extended past the ends.
  f.d = (hx * (y - a.y) - hy * (x - a.x)) / len;
  f.heading_error = 0;
  return f;
}

Frenet Reference::project_near(double x, double y, std::size_t hint) const {
  if (st_.size() < 2 || !std::isfinite(x) || !std::isfinite(y)) return {};
  const auto dist2 = [&](std::size_t k) {  // segment k-1..k
    const auto& a = st_[k - 1];
    const auto& b = st_[k];
    const double t = seg_param(a.x, a.y, b.x, b.y, x, y);
    const double px = a.x + t * (b.x - a.x) - x, py = a.y + t * (b.y - a.y) - y;
    return px * px + py * py;
  };
  std::size_t k = std::clamp<std::size_t>(hint, 1, st_.size() - 1);
  double best = dist2(k);
  while (k + 1 < st_.size()) {
    const double d = dist2(k + 1);
    if (d > best) break;
    best = d, ++k;
  }
  while (k > 1) {
    const double d = dist2(k - 1);
    if (d >= best) break;
    best = d, --k;
  }
  // The window search over this one segment gives the coordinates.
  return project(x, y, k, 1);
}

Frenet Reference::project_global(double x, double y) const { return project(x, y, st_.size() / 2, st_.size()); }

bool Reference::set_area(const std::vector<msgs::Point2>& left, const std::vector<msgs::Point2>& right, double fallback) {
  const std::size_t n = st_.size();
  lbuf_.assign(n, kInf), rbuf_.assign(n, kInf);
  const auto scan = [&](const std::vector<msgs::Point2>& b, std::vector<double>& width, double sign) {
    if (b.size() < 2 || n < 2) return;
    std::size_t hint = project_global(b.front().x, b.front().y).station;
    for (std::size_t i = 1; i < b.size(); ++i) {
      const double len = std::hypot(b[i].x - b[i - 1].x, b[i].y - b[i - 1].y);
      const int pieces = std::max(1, static_cast<int>(std::ceil(len / (0.5 * ds_))));
      for (int j = 0; j <= pieces; ++j) {
        const double f = static_cast<double>(j) / pieces;
        const double x = b[i - 1].x + f * (b[i].x - b[i - 1].x), y = b[i - 1].y + f * (b[i].y - b[i - 1].y);
        const Frenet fr = project(x, y, hint, 24);
        hint = fr.station;
        // Only where the boundary point lies beside a station (not past the reference's ends).
        if (fr.s < -0.5 * ds_ || fr.s > st_.back().s + 0.5 * ds_) continue;
        width[fr.station] = std::min(width[fr.station], sign * fr.d);
      }
    }
  };
  scan(left, lbuf_, 1.0);
  scan(right, rbuf_, -1.0);
  bool any = false;
  for (std::size_t k = 0; k < n; ++k) any = any || (std::isfinite(lbuf_[k]) && std::isfinite(rbuf_[k]));
  // Fill stations without a boundary sample from the nearest one that has it (each side).
  const auto fill = [](double& w, double& last) { std::isfinite(w) ? void(last = w) : void(w = last); };
  for (auto* w : {&lbuf_, &rbuf_}) {
    double last = kInf;
    for (std::size_t k = 0; k < n; ++k) fill((*w)[k], last);
    last = kInf;
    for (std::size_t k = n; k-- > 0;) fill((*w)[k], last);
  }
  for (std::size_t k = 0; k < n; ++k) {
    st_[k].left = std::isfinite(lbuf_[k]) ? lbuf_[k] : fallback;
    st_[k].right = std::isfinite(rbuf_[k]) ? rbuf_[k] : fallback;
  }
  return any;
}

void Reference::set_speed(double cap, double a_lat, double decel, double stop_s) {
  for (auto& t : st_) {
    t.limit = std::min(t.limit, cap);
    double v = t.limit;
    if (std::abs(t.kappa) > 1e-4) v = std::min(v, std::sqrt(a_lat / std::abs(t.kappa)));
    if (std::isfinite(stop_s)) v = std::min(v, std::sqrt(2 * decel * std::max(0.0, stop_s - t.s)));
    t.v_ref = v;
  }
  // A curve's bound is reached at the comfort deceleration (backward pass).
  for (std::size_t k = st_.size(); k-- > 1;)
    st_[k - 1].v_ref = std::min(st_[k - 1].v_ref, std::sqrt(st_[k].v_ref * st_[k].v_ref + 2 * decel * ds_));
}

void Scene::set_objects(const msgs::ObjectList* list, double age, std::size_t steps, double dt, double min_probability) {
  obstacle_count = 0;
  if (!list) return;
  const auto take = [&]() -> ObstacleTrack& {
    if (obstacle_count == obstacles.size()) obstacles.emplace_back();
    auto& o = obstacles[obstacle_count++];
    o.centre.resize(steps + 1), o.heading.resize(steps + 1);
    return o;
  };
  const auto finite_point = [](const msgs::PredictedPoint& q) {
    return std::isfinite(q.t) && std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.heading);
  };
  for (const auto& ob : list->objects) {
    // An object that cannot be placed is skipped (the guards see the same list).
    if (!std::isfinite(ob.position.x) || !std::isfinite(ob.position.y) || !std::isfinite(ob.heading) ||
        !std::isfinite(ob.extent.x) || !std::isfinite(ob.extent.y) || ob.extent.x > 100 || ob.extent.y > 100)
      continue;
    const auto fill_shape = [&](ObstacleTrack& o, double p) {
      o.half_length = std::max(0.1, 0.5 * ob.extent.x), o.half_width = std::max(0.1, 0.5 * ob.extent.y);
      o.radius = std::hypot(o.half_length, o.half_width);
      o.probability = p;
      o.vulnerable = ob.classification == msgs::ObjectClass::kPedestrian || ob.classification == msgs::ObjectClass::kBicycle;
      o.id = ob.id;
    };
    bool any = false;
    for (const auto& pr : ob.predictions) {
      if (!(pr.probability >= min_probability) || pr.probability > 1 + 1e-9 || pr.points.empty() ||
          !std::all_of(pr.points.begin(), pr.points.end(), finite_point))
        continue;
      any = true;
      auto& o = take();
      fill_shape(o, pr.probability);
      std::size_t j = 0;
      for (std::size_t i = 0; i <= steps; ++i) {
        const double t = age + static_cast<double>(i) * dt;
        while (j + 1 < pr.points.size() && pr.points[j + 1].t <= t) ++j;
        const auto& a = pr.points[j];
        if (j + 1 < pr.points.size() && t > a.t) {
          const auto& b = pr.points[j + 1];
          const double f = std::clamp((t - a.t) / std::max(1e-6, b.t - a.t), 0.0, 1.0);
          o.centre[i] = {a.x + f * (b.x - a.x), a.y + f * (b.y - a.y)};
          o.heading[i] = a.heading + f * std::remainder(b.heading - a.heading, 2 * M_PI);
        } else if (t < a.t) {  // before the first predicted point: the object's position
          o.centre[i] = {ob.position.x, ob.position.y}, o.heading[i] = ob.heading;
        } else {  // past the last point: stay there
          o.centre[i] = {a.x, a.y}, o.heading[i] = a.heading;
        }
      }
    }
    if (any) continue;
    auto& o = take();
    fill_shape(o, 1.0);
    const double v = std::isfinite(ob.velocity) ? ob.velocity : 0.0;
    for (std::size_t i = 0; i <= steps; ++i) {
      const double t = age + static_cast<double>(i) * dt;
      o.centre[i] = {ob.position.x + v * t * std::cos(ob.heading), ob.position.y + v * t * std::sin(ob.heading)};
      o.heading[i] = ob.heading;
    }
  }
}

void Scene::set_costmap(const msgs::OccupancyGrid* grid, double inset) {
  costmap = grid;
  const auto& st = reference.stations();
  lethal_begin.assign(st.size() + 1, 0);
  lethal_d.clear();
  if (!grid) return;
  for (std::size_t k = 0; k < st.size(); ++k) {
    lethal_begin[k] = static_cast<std::uint32_t>(lethal_d.size());
    const auto& t = st[k];
    for (double d = -t.right + inset; d <= t.left - inset + 1e-9; d += grid->resolution) {
      const std::uint8_t* c = grid->cell_at(t.x + t.nx * d, t.y + t.ny * d);
      if (c && *c == msgs::OccupancyGrid::kLethal) lethal_d.push_back(static_cast<float>(d));
    }
  }
  lethal_begin[st.size()] = static_cast<std::uint32_t>(lethal_d.size());
}

void Scene::project_objects() {
  for (std::size_t k = 0; k < obstacle_count; ++k) {
    auto& o = obstacles[k];
    const std::size_t n = o.centre.size();
    o.s.resize(n), o.d.resize(n), o.along.resize(n), o.across.resize(n);
    if (reference.empty()) continue;
    std::size_t hint = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const Frenet f = i == 0 ? reference.project_global(o.centre[i].x, o.centre[i].y) : reference.project_near(o.centre[i].x, o.centre[i].y, hint);
      hint = f.station;
      o.s[i] = f.s, o.d[i] = f.d;
      const double rel = o.heading[i] - reference.stations()[f.station].heading, c = std::abs(std::cos(rel)), sn = std::abs(std::sin(rel));
      o.along[i] = o.half_length * c + o.half_width * sn;
      o.across[i] = o.half_length * sn + o.half_width * c;
    }
  }
}

void rollout(const ControlSpace& cs, const Limits& lim, const Reference& ref, std::size_t start_station, const StartState& s0,
             double* particle, std::vector<PoseSample>& poses, std::vector<Frenet>& frenet, bool write_back) {
  const std::size_t n = cs.knots, steps = cs.steps();
  const double* dk = particle;
  const double* vk = particle + n;
  const auto& st = ref.stations();
  poses.resize(steps + 1), frenet.resize(steps + 1);
  PoseSample p = start_pose(s0, lim);
  Frenet f = ref.project(p.x, p.y, start_station, 40);
  const double d0 = f.d;
  poses[0] = p, frenet[0] = f;
  const double seg = cs.horizon / static_cast<double>(n);
  for (std::size_t i = 1; i <= steps; ++i) {
    const double t1 = static_cast<double>(i) * cs.dt;
    const auto k = std::min(n - 1, static_cast<std::size_t>((t1 - 1e-9) / seg));
    const double va = k == 0 ? s0.v : vk[k - 1];
    // Steering: pure pursuit to the offset line, the offset taken where the look-ahead point
    // will be reached.
    const double look = std::max(cs.min_lookahead, p.v * cs.lookahead_time);
    const std::size_t j = std::min(st.size() - 1, f.station + static_cast<std::size_t>(std::lround(look / ref.ds())));
    const double d = knot_value(dk, n, d0, t1 + look / std::max(1.0, p.v), cs.horizon);
    const auto& a = st[j];
    const double tx = a.x + a.nx * d - p.x, ty = a.y + a.ny * d - p.y;
    const double ly = -tx * p.sh + ty * p.ch;
    const double kappa = 2 * ly / std::max(1.0, tx * tx + ty * ty);
    step_pose(p, lim, cs.dt, kappa, knot_value(vk, n, s0.v, t1, cs.horizon), (vk[k] - va) / seg, cs.tau_v);
    f = ref.project_near(p.x, p.y, f.station);
    poses[i] = p, frenet[i] = f;
  }
  if (!write_back) return;
  for (std::size_t k = 0; k < n; ++k) {
    const auto i = std::min(steps, static_cast<std::size_t>(std::lround(cs.knot_time(k) / cs.dt)));
    particle[k] = frenet[i].d;
    particle[n + k] = poses[i].v;
  }
}

double box_distance(msgs::Point2 ca, double ha, double la, double wa, msgs::Point2 cb, double hb, double lb, double wb) {
  const auto A = corners(ca, ha, la, wa), B = corners(cb, hb, lb, wb);
  // Separating axis test for overlap (the four edge normals).
  const auto separated = [&]() {
    for (double h : {ha, ha + M_PI / 2, hb, hb + M_PI / 2}) {
      const double ax = std::cos(h), ay = std::sin(h);
      double amin = kInf, amax = -kInf, bmin = kInf, bmax = -kInf;
      for (const auto& p : A) amin = std::min(amin, p.x * ax + p.y * ay), amax = std::max(amax, p.x * ax + p.y * ay);
      for (const auto& p : B) bmin = std::min(bmin, p.x * ax + p.y * ay), bmax = std::max(bmax, p.x * ax + p.y * ay);
      if (amax < bmin || bmax < amin) return true;
    }
    return false;
  };
  if (!separated()) return 0.0;
  double d = kInf;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      d = std::min(d, point_segment(A[i], B[j], B[(j + 1) % 4]));
      d = std::min(d, point_segment(B[i], A[j], A[(j + 1) % 4]));
    }
  return d;
}

}  // namespace onestack::pso
