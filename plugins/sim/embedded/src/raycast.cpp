#include "raycast.hpp"

#include <algorithm>

namespace onestack::sim {

Obstacle actor_obstacle(const msgs::Object& o) {
  Obstacle ob{o.position.x, o.position.y, std::cos(o.heading), std::sin(o.heading), o.extent.x / 2, o.extent.y / 2, o.extent.z,
              o.classification == msgs::ObjectClass::kPedestrian, 0, o.id};
  ob.reach = std::hypot(ob.hl, ob.hw);
  return ob;
}

namespace {
// A wall segment a-b of the given thickness and height as a thin box.
void wall(std::vector<Obstacle>& out, msgs::Point2 a, msgs::Point2 b, double thickness, double height) {
  const double len = std::hypot(b.x - a.x, b.y - a.y);
  if (len < 1e-3) return;
  const double c = (b.x - a.x) / len, s = (b.y - a.y) / len;
  Obstacle ob{(a.x + b.x) / 2, (a.y + b.y) / 2, c, s, len / 2, thickness / 2, height, false, 0, 0};
  ob.reach = std::hypot(ob.hl, ob.hw);
  out.push_back(ob);
}
}  // namespace

std::vector<Obstacle> static_obstacles(const map::LaneletMap& map) {
  std::vector<Obstacle> out;
  for (const auto& a : map.areas) {
    if (a.subtype != "building" || a.outer_polygon.size() < 3) continue;
    const double h = a.attributes.get_double("height").value_or(8.0);
    const auto& ring = a.outer_polygon;
    for (std::size_t i = 0; i < ring.size(); ++i) wall(out, ring[i], ring[(i + 1) % ring.size()], 0.3, h);
  }
  for (const auto& ls : map.linestrings) {
    double h = 0, thick = 0.2;
    if (ls.type == "wall") h = 2.0;
    else if (ls.type == "fence") h = 1.2, thick = 0.1;
    else if (ls.type == "curbstone") h = 0.15;
    else if (ls.type == "light_post") h = 6.0;
    else continue;
    h = ls.attributes.get_double("height").value_or(h);
    std::vector<msgs::Point2> pts;
    for (auto i : ls.points) pts.push_back({map.point(i).x, map.point(i).y});
    if (ls.type == "light_post") {
      for (const auto& p : pts) {
        Obstacle ob{p.x, p.y, 1, 0, 0.15, 0.15, h, true, 0.15, 0};
        out.push_back(ob);
      }
      continue;
    }
    for (std::size_t i = 0; i + 1 < pts.size(); ++i) wall(out, pts[i], pts[i + 1], thick, h);
  }
  return out;
}

double hit(const Obstacle& ob, double ox, double oy, double oz, double dx, double dy, double dz) {
  const double rx = ox - ob.cx, ry = oy - ob.cy;
  double t0 = 0, t1 = INFINITY;
  auto slab = [&](double o, double d, double lo, double hi) {
    if (std::abs(d) < 1e-12) return o >= lo && o <= hi;
    double a = (lo - o) / d, b = (hi - o) / d;
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
    return t0 <= t1;
  };
  if (ob.cylinder) {
    const double a = dx * dx + dy * dy, b = 2 * (rx * dx + ry * dy), c = rx * rx + ry * ry - ob.hw * ob.hw;
    const double disc = b * b - 4 * a * c;
    if (a < 1e-12 || disc < 0) return INFINITY;
    const double sq = std::sqrt(disc);
    t0 = std::max(0.0, (-b - sq) / (2 * a));
    t1 = (-b + sq) / (2 * a);
    if (t1 < t0) return INFINITY;
  } else {
    const double lx = rx * ob.c + ry * ob.s, ly = -rx * ob.s + ry * ob.c;
    const double ldx = dx * ob.c + dy * ob.s, ldy = -dx * ob.s + dy * ob.c;
    if (!slab(lx, ldx, -ob.hl, ob.hl) || !slab(ly, ldy, -ob.hw, ob.hw)) return INFINITY;
  }
  if (!slab(oz, dz, 0, ob.h)) return INFINITY;
  return t0 > 1e-6 ? t0 : INFINITY;
}

bool line_of_sight(const std::vector<const Obstacle*>& obstacles, double ox, double oy, double oz, double tx, double ty, double tz,
                   std::uint64_t skip_id) {
  const double dx = tx - ox, dy = ty - oy, dz = tz - oz, len = std::sqrt(dx * dx + dy * dy + dz * dz);
  if (len < 1e-6) return true;
  const double ux = dx / len, uy = dy / len, uz = dz / len, h = std::hypot(ux, uy);
  for (const Obstacle* ob : obstacles) {
    if (skip_id && ob->id == skip_id) continue;
    // Cheap rejection: the obstacle's bounding circle against the 2D segment.
    const double rx = ob->cx - ox, ry = ob->cy - oy;
    if (h > 1e-9) {
      const double along = (rx * ux + ry * uy) / h;
      if (along < -ob->reach || along > len * h + ob->reach) continue;
      if (std::abs(-rx * uy + ry * ux) / h > ob->reach) continue;
    }
    if (hit(*ob, ox, oy, oz, ux, uy, uz) < len - 1e-3) return false;
  }
  return true;
}

bool box_visible(const std::vector<const Obstacle*>& obstacles, double ox, double oy, double oz, const msgs::Object& o, double tz) {
  const double c = std::cos(o.heading), s = std::sin(o.heading), hl = 0.9 * o.extent.x / 2, hw = 0.9 * o.extent.y / 2;
  const double pts[5][2] = {{0, 0}, {hl, hw}, {hl, -hw}, {-hl, hw}, {-hl, -hw}};
  for (const auto& p : pts)
    if (line_of_sight(obstacles, ox, oy, oz, o.position.x + p[0] * c - p[1] * s, o.position.y + p[0] * s + p[1] * c, tz, o.id)) return true;
  return false;
}

}  // namespace onestack::sim
