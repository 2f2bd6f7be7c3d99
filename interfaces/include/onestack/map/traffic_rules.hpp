#pragma once
// Traffic rules per location and participant, as Lanelet2's generic rules: which lanelets
// a participant may use (subtype, participant:* overrides, one_way), where it may change
// lanes (line type and subtype of the shared bound, seen in driving direction), and the
// speed limit (regulatory element, speed_limit tag, or the country's default). Locations:
// "de" (Germany, right-hand), "gb" (United Kingdom, left-hand), "jp" (Japan, left-hand).
#include <string>

#include "onestack/map/lanelet_map.hpp"

namespace onestack::map {

enum class Participant { kVehicle, kBicycle, kPedestrian };
enum class LaneChange { kNone, kToLeft, kToRight, kBoth };
enum class Handedness { kRight, kLeft };

Participant participant_from_string(const std::string& s);  // throws std::invalid_argument

// Right of way from the map's right_of_way regulatory elements: -1 the lanelet yields, +1 it
// has right of way, 0 neither.
int right_of_way_role(const LaneletMap& map, Index lanelet);
// The role of an approach (the lanelet before a junction, the junction lanelet): it yields
// when either yields, else it has right of way when either has it.
int approach_role(int before, int at);
// The lanelet has a traffic light (a traffic_light regulatory element).
bool has_traffic_light(const LaneletMap& map, Index lanelet);
const char* to_string(Participant p);

class TrafficRules {
 public:
  TrafficRules(std::string location, Participant participant);
  const std::string& location() const { return location_; }
  Participant participant() const { return participant_; }
  Handedness handedness() const { return handedness_; }

  // May the participant drive / walk this lanelet in the given direction?
  bool can_pass(const LaneletMap& map, const Lanelet& l, bool inverted = false) const;
  bool can_pass(const Area& a) const;
  // Lane change permitted across `boundary` (as used by a lanelet in driving direction).
  LaneChange lane_change(const LaneletMap& map, const LineRef& boundary) const;
  // Speed limit in m/s for the participant on this lanelet.
  double speed_limit(const LaneletMap& map, const Lanelet& l) const;

 private:
  std::string location_;
  Participant participant_;
  Handedness handedness_;
  double urban_, nonurban_, highway_;  // vehicle defaults, m/s
};

}  // namespace onestack::map
