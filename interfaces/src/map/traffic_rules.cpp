#include "onestack/map/traffic_rules.hpp"

#include <algorithm>

#include <stdexcept>

namespace onestack::map {

Participant participant_from_string(const std::string& s) {
  if (s == "vehicle") return Participant::kVehicle;
  if (s == "bicycle") return Participant::kBicycle;
  if (s == "pedestrian") return Participant::kPedestrian;
  throw std::invalid_argument("unknown participant '" + s + "' (vehicle, bicycle, pedestrian)");
}

const char* to_string(Participant p) {
  switch (p) {
    case Participant::kVehicle: return "vehicle";
    case Participant::kBicycle: return "bicycle";
    case Participant::kPedestrian: return "pedestrian";
  }
  return "?";
}

namespace {
constexpr double kKmh = 1.0 / 3.6;
constexpr double kMph = 0.44704;

bool starts_with(std::string_view s, std::string_view p) { return s.substr(0, p.size()) == p; }

// Which participants a subtype admits by default (Lanelet2's table).
bool subtype_admits(std::string_view subtype, Participant p) {
  using P = Participant;
  if (subtype.empty() || subtype == "highway") return p == P::kVehicle;
  if (subtype == "road") return p == P::kVehicle || p == P::kBicycle;
  if (subtype == "bicycle_lane") return p == P::kBicycle;
  if (subtype == "play_street" || subtype == "exit") return true;
  if (subtype == "walkway" || subtype == "crosswalk" || subtype == "stairs") return p == P::kPedestrian;
  if (subtype == "shared_walkway") return p == P::kPedestrian || p == P::kBicycle;
  return false;  // emergency_lane, bus_lane, rail, unknown
}

// participant:* tags: the most specific tag that is a prefix of participant:<p> decides.
std::optional<bool> participant_override(const Attributes& a, Participant p) {
  if (!a.has_prefix("participant")) return std::nullopt;
  const std::string want = std::string("participant:") + to_string(p);
  for (const auto& [k, v] : a.items)
    if (k.size() >= std::string_view("participant").size() && starts_with(want, k)) {
      auto b = a.get_bool(k);
      return b.value_or(false);
    }
  return false;  // overrides exist, none for this participant
}

LaneChange from_marking(const std::string& type, const std::string& subtype, Participant p) {
  const bool painted = type == "line_thin" || type == "line_thick";
  LaneChange vehicle = LaneChange::kNone;
  if (painted) {
    if (subtype == "dashed") vehicle = LaneChange::kBoth;
    else if (subtype == "dashed_solid") vehicle = LaneChange::kToRight;
    else if (subtype == "solid_dashed") vehicle = LaneChange::kToLeft;
  }
  const LaneChange walker = (type == "curbstone" && subtype == "low") || type == "virtual" ? LaneChange::kBoth : LaneChange::kNone;
  switch (p) {
    case Participant::kVehicle: return vehicle;
    case Participant::kPedestrian: return walker;
    case Participant::kBicycle: return vehicle != LaneChange::kNone ? vehicle : walker;
  }
  return LaneChange::kNone;
}
}  // namespace

TrafficRules::TrafficRules(std::string location, Participant participant)
    : location_(std::move(location)), participant_(participant) {
  if (location_ == "de") {
    handedness_ = Handedness::kRight;
    urban_ = 50 * kKmh, nonurban_ = 100 * kKmh, highway_ = 130 * kKmh;
  } else if (location_ == "gb") {
    handedness_ = Handedness::kLeft;
    urban_ = 30 * kMph, nonurban_ = 60 * kMph, highway_ = 70 * kMph;
  } else if (location_ == "jp") {
    handedness_ = Handedness::kLeft;
    urban_ = 60 * kKmh, nonurban_ = 60 * kKmh, highway_ = 100 * kKmh;
  } else {
    throw std::invalid_argument("unknown traffic-rule location '" + location_ + "' (de, gb, jp)");
  }
}

bool TrafficRules::can_pass(const LaneletMap&, const Lanelet& l, bool inverted) const {
  if (inverted) {
    // Against its direction only if one_way=no (pedestrians: unless one_way=yes).
    const auto ow = l.attributes.get_bool("one_way");
    if (ow) {
      if (*ow) return false;
    } else if (participant_ != Participant::kPedestrian) {
      return false;
    }
  }
  if (auto o = participant_override(l.attributes, participant_)) return *o;
  return subtype_admits(l.subtype, participant_);
}

bool TrafficRules::can_pass(const Area& a) const {
  if (auto o = participant_override(a.attributes, participant_)) return *o;
  return subtype_admits(a.subtype, participant_);
}

LaneChange TrafficRules::lane_change(const LaneletMap& map, const LineRef& boundary) const {
  const LineString& ls = map.linestrings[boundary.index];
  LaneChange t;
  if (auto all = ls.attributes.get_bool("lane_change")) {
    t = *all ? LaneChange::kBoth : LaneChange::kNone;
  } else if (ls.attributes.get("lane_change:left") || ls.attributes.get("lane_change:right")) {
    const bool l = ls.attributes.get_bool("lane_change:left").value_or(false);
    const bool r = ls.attributes.get_bool("lane_change:right").value_or(false);
    t = l && r ? LaneChange::kBoth : l ? LaneChange::kToLeft : r ? LaneChange::kToRight : LaneChange::kNone;
  } else {
    t = from_marking(ls.type, ls.subtype, participant_);
  }
  if (boundary.inverted) {
    if (t == LaneChange::kToLeft) return LaneChange::kToRight;
    if (t == LaneChange::kToRight) return LaneChange::kToLeft;
  }
  return t;
}

double TrafficRules::speed_limit(const LaneletMap& map, const Lanelet& l) const {
  if (participant_ == Participant::kPedestrian) return 5 * kKmh;
  if (participant_ == Participant::kBicycle) return 25 * kKmh;
  for (Index r : l.regulatory) {
    const auto& e = map.regulatory[r];
    if (e.kind == RegulatoryKind::kSpeedLimit && e.speed_limit_mps) return *e.speed_limit_mps;
  }
  if (auto v = l.attributes.get_double("speed_limit")) return *v * kKmh;
  if (l.subtype == "highway") return highway_;
  if (l.subtype == "play_street") return 7 * kKmh;
  return l.location == "nonurban" ? nonurban_ : urban_;
}

int right_of_way_role(const LaneletMap& map, Index lanelet) {
  int r = 0;
  for (Index ri : map.lanelets[lanelet].regulatory) {
    const auto& e = map.regulatory[ri];
    if (e.kind != RegulatoryKind::kRightOfWay) continue;
    if (std::find(e.yield.begin(), e.yield.end(), lanelet) != e.yield.end()) r = -1;
    if (std::find(e.right_of_way.begin(), e.right_of_way.end(), lanelet) != e.right_of_way.end()) r = 1;
  }
  return r;
}

int approach_role(int before, int at) { return std::min(before, at) < 0 ? -1 : std::max(before, at); }

bool has_traffic_light(const LaneletMap& map, Index lanelet) {
  for (Index ri : map.lanelets[lanelet].regulatory)
    if (map.regulatory[ri].kind == RegulatoryKind::kTrafficLight) return true;
  return false;
}

}  // namespace onestack::map
