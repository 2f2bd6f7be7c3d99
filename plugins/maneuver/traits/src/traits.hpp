#pragma once
// Maneuver traits (paper Sec. II-E, docs/maneuver.md): each looks at the situation and votes
// intervals with weights on the maneuver quantities; the resolver (onestack/maneuver/
// resolver.hpp) settles each quantity. Traits are an open set: a new one derives from
// Trait and is added to the list, the resolver and the other traits stay as they are.
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "onestack/maneuver/resolver.hpp"
#include "onestack/msgs/planning.hpp"
#include "situation.hpp"

namespace onestack::maneuver {

using Quantity = msgs::ManeuverVotes::Quantity;
inline constexpr std::size_t kQuantities = msgs::ManeuverVotes::kQuantities;
inline std::size_t index(Quantity q) { return static_cast<std::size_t>(q); }

// The votes of one decision, per quantity, and the stretch of the route an extension is for.
class Ballot {
 public:
  Ballot();
  void begin(const char* trait) { trait_ = trait; }
  void vote(Quantity q, double min, double max, double weight);
  // The route stretch [s0, s1] that a lateral extension applies to (joined over votes).
  void section(double s0, double s1);
  void clear();
  const std::vector<Vote>& votes(Quantity q) const { return votes_[index(q)]; }
  bool has_section() const { return s0_ < s1_; }
  double section_begin() const { return s0_; }
  double section_end() const { return s1_; }

 private:
  const char* trait_ = "";
  std::array<std::vector<Vote>, kQuantities> votes_;
  double s0_ = 0, s1_ = 0;
};

// The nearest obstacle ahead that blocks our lane and could be passed: standing (parked, a
// costmap obstacle) or a slow road user. Found once per decision, used by several traits.
struct Blocker {
  bool found = false;
  bool parked = false;   // standing for parked_after (or a slow road user): it may be passed
  bool queue = false;    // standing with a road user, stop line or junction just ahead: waiting, not parked
  Obstacle obstacle;
  double need_left = 0, need_right = 0;  // m beyond the lane's edge the vehicle needs to pass on that side
  double room_left = 0, room_right = 0;  // m of road beside the lane over the passing stretch (obstacles there removed)
  bool oncoming_left = false, oncoming_right = false, permitted_left = false, permitted_right = false;
  double s0 = 0, s1 = 0;                 // the passing stretch
  double clearance = 0;
};

struct TraitParams {
  // Weights: the route's wish, a preference, a commitment, and the rules that bound them.
  double w_progress = 1, w_extend = 1, w_commit = 3, w_narrow = 2, w_rule = 4;
  // Blocker
  double standing_speed = 0.5;        // m/s: slower is standing
  double parked_after = 2.0;          // s an object stands before it counts as parked (not queueing)
  double queue_gap = 10;              // m: a road user, stop line or junction this close ahead of it: a queue
  double overtake_max_speed = 6.0;    // m/s: a road user slower than this may be overtaken
  double overtake_speed_gain = 2.0;   // m/s the limit must exceed its speed by
  double parked_clearance = 0.5;      // m lateral clearance to a standing obstacle
  double vehicle_clearance = 1.0;     // m to a moving vehicle
  double cyclist_clearance = 1.5;     // m to a cyclist (StVO Sec. 5 (4): 1.5 m in town)
  double pass_lookahead = 60;         // m: farther obstacles are not planned around yet
  double section_before = 35;         // m of extension before the obstacle (the planner's approach ramp)
  double section_after = 30;          // m after it (the ramp back)
  double commit_offset = 0.5;         // m the vehicle is already off its lane centre towards the side: committed
  double area_margin = 0.3;           // m of extension beyond the footprint's need (the planner's tolerance)
  double wait_gap = 15;               // m from the obstacle the vehicle waits at while the extension is denied
  double blocker_hold = 0.6;          // s a blocker not seen (perception flicker) is kept
  // Oncoming traffic
  double pass_speed = 5.0;            // m/s the vehicle passes at (at least)
  double pass_accel = 1.0;            // m/s^2 it accelerates with from below that
  double oncoming_time_margin = 2.0;  // s the oncoming vehicle must still be away when we are back
  double oncoming_gap = 10;           // m kept to it then
  // Stops
  double amber_decel = 3.0;           // m/s^2: stop at amber only if this suffices
  double yield_time_gap = 2.5;        // s: a participant with right of way arriving sooner than we are through plus this
  double yield_reach = 30;            // m before the junction a participant is considered
  double max_stop_decel = 4.0;        // m/s^2: a stop needing more is not voted (committed)
  double yield_patience = 8.0;        // s of standing for a yield before the vote pauses (deadlocks)
  double crosswalk_reach = 2.0;       // m around a crosswalk a pedestrian counts as crossing
};

class Trait {
 public:
  virtual ~Trait() = default;
  virtual const char* name() const = 0;
  // Votes through `b`; `blocker` is this decision's blocking obstacle (found or not).
  virtual void vote(const Situation& s, const Blocker& blocker, Ballot& b) = 0;
  // Second round, once the extensions are resolved (before speed and stop): votes that
  // depend on them, e.g. waiting behind an obstacle the vehicle may not pass yet.
  virtual void after_extension(const Situation&, const Blocker&, double /*left*/, double /*right*/, Ballot&) {}
};

// Finds the blocker; keeps per object id how long it has stood (parked_after).
class BlockerFinder {
 public:
  explicit BlockerFinder(const TraitParams& p) : p_(p) { seen_.reserve(kMaxSeen); }
  static constexpr std::size_t kMaxSeen = 128;
  Blocker find(const Situation& s);

 private:
  struct Seen {
    std::uint64_t id = 0;      // objects by id
    msgs::Point2 at;           // costmap obstacles by place
    bool by_place = false;
    runtime::Time since{0}, last{0};
  };
  // How long this obstacle has stood here (objects by id, costmap obstacles within 1.5 m).
  double standing_for(const Obstacle& o, const RouteModel& r, runtime::Time now);
  bool queueing(const Situation& s, const Obstacle& o) const;
  TraitParams p_;
  std::vector<Seen> seen_;
  Blocker last_;
  runtime::Time last_seen_{0};
};

// The built-in traits by name: progress, speed_limit, stop_line, right_of_way, crosswalk,
// parked_vehicle, slow_road_user, lane_change, oncoming_traffic, lane_traffic, road_edge. Throws
// std::invalid_argument for an unknown name (listing the known ones).
std::unique_ptr<Trait> make_trait(const std::string& name, const TraitParams& p);
const std::vector<std::string>& trait_names();

}  // namespace onestack::maneuver
