#pragma once
// Ray casting against the simulated world (private to the simulator): actors and the map's
// static geometry as boxes and cylinders standing on the ground. Used by the LiDAR and by
// the perception stand-in's line-of-sight test.
#include <cmath>
#include <vector>

#include "onestack/map/lanelet_map.hpp"
#include "onestack/msgs/environment.hpp"

namespace onestack::sim {

struct Obstacle {
  double cx, cy, c, s, hl, hw, h;  // box: centre, heading (cos, sin), half extents, height
  bool cylinder;                   // radius hw
  double reach;                    // bounding radius
  std::uint64_t id = 0;            // actor id (0: static)
};

Obstacle actor_obstacle(const msgs::Object& o);

// Buildings (areas of subtype building, height attribute or 8 m) as their walls, walls and
// fences (linestrings; 2 m / 1.2 m, or their height attribute), kerbs (curbstone, 0.15 m)
// and street lights (light_post: a 6 m pole at each point).
std::vector<Obstacle> static_obstacles(const map::LaneletMap& map);

// Ray from o along the unit direction d: distance to the first hit, or INFINITY.
double hit(const Obstacle& ob, double ox, double oy, double oz, double dx, double dy, double dz);

// Is the segment from (ox, oy, oz) to (tx, ty, tz) free of every obstacle but `skip_id`?
bool line_of_sight(const std::vector<const Obstacle*>& obstacles, double ox, double oy, double oz, double tx, double ty, double tz,
                   std::uint64_t skip_id);

// Does a sensor at (ox, oy, oz) see the object: its box centre or one of its corners
// (pulled 10 % inwards) at height tz, past every obstacle but the object itself?
bool box_visible(const std::vector<const Obstacle*>& obstacles, double ox, double oy, double oz, const msgs::Object& o, double tz);

}  // namespace onestack::sim
