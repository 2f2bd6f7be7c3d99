#pragma once
// Planning inputs captured from a run (the plugin's `capture` parameter) for the benchmark:
// the start state, the scene the planner built (reference, object tracks, costmap, stop,
// previous plan) and the warm-start particle, as native binary records. A file is read on
// the machine that wrote it; the reader checks the magic and every count.
#include <cstdint>
#include <istream>
#include <ostream>
#include <string>
#include <vector>

#include "onestack/msgs/environment.hpp"
#include "scene.hpp"

namespace onestack::pso {

struct Capture {
  Limits limits;  // the vehicle's, as the planner used them
  StartState start;
  Scene scene;
  msgs::OccupancyGrid costmap;  // scene.costmap points here when the record has one
  std::vector<double> previous;  // the warm start; empty if none
};

void write_capture(std::ostream& out, const Limits& limits, const StartState& start, const Scene& scene, const std::vector<double>* previous);
// Reads the next record; false at the end of the stream. Throws std::runtime_error on a
// malformed record (names the record's index).
bool read_capture(std::istream& in, Capture& c, std::size_t index);

}  // namespace onestack::pso
