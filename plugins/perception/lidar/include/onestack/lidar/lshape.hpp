#pragma once
// Oriented boxes of clusters: Zhang et al. 2017's search-based rectangle fitting with the
// closeness criterion, and a class guess from the box's size.
#include <span>

#include "onestack/msgs/environment.hpp"

namespace onestack::lidar {

struct Vec2 {
  double x = 0, y = 0;
};

struct BoxParams {
  double angle_step_deg = 1.0;  // search step over [0, 90) deg
  double coarse_step_deg = 5.0; // first pass every this many degrees, then angle_step around the best
  double d0 = 0.01;             // m, closeness floor (Zhang 2017)
  double min_extent = 0.1;      // m, an I-shape's width is clamped to this
  int max_points = 200;         // larger clusters are subsampled evenly for the search
};

struct Box {
  double cx = 0, cy = 0, yaw = 0;  // yaw in [0, pi/2): the box's first axis
  double length = 0, width = 0;    // along the first and second axis
  double z_min = 0, z_max = 0;
  std::size_t points = 0;
};

// The best rectangle of the points (x, y). Fewer than 3 points: the axis-aligned bounds.
Box fit_box(std::span<const Vec2> xy, const BoxParams& p = {});

// Class from the box (long side, short side, height): pedestrian, bicycle, car, truck or
// bus, else unknown; confidence in [0, 1].
msgs::ObjectClass classify_box(const Box& b, double* confidence = nullptr);

}  // namespace onestack::lidar
