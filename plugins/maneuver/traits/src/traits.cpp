#include "traits.hpp"

#include "onestack/maneuver/signals.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace onestack::maneuver {
using msgs::Point2;
using Q = Quantity;

Ballot::Ballot() {
  for (auto& v : votes_) v.reserve(msgs::ManeuverVotes::kMax);
}
void Ballot::vote(Quantity q, double min, double max, double weight) { votes_[index(q)].push_back({min, max, weight, trait_}); }
void Ballot::section(double s0, double s1) {
  if (!has_section()) s0_ = s0, s1_ = s1;
  else s0_ = std::min(s0_, s0), s1_ = std::max(s1_, s1);
}
void Ballot::clear() {
  for (auto& v : votes_) v.clear();
  s0_ = s1_ = 0;
}

namespace {

constexpr double kNoExtension = 20;  // m: beyond any road's width

bool walker(msgs::ObjectClass c) { return c == msgs::ObjectClass::kPedestrian || c == msgs::ObjectClass::kAnimal; }
bool cyclist(msgs::ObjectClass c) { return c == msgs::ObjectClass::kBicycle; }

// Time to cover `dist` from speed v0, accelerating with `a` up to `v_top` (at least 0.5 m/s).
double time_to_cover(double dist, double v0, double v_top, double a) {
  v_top = std::max(0.5, v_top);
  v0 = std::clamp(v0, 0.0, v_top);
  if (dist <= 0) return 0;
  const double d_acc = (v_top * v_top - v0 * v0) / (2 * a);
  if (dist <= d_acc) return (std::sqrt(v0 * v0 + 2 * a * dist) - v0) / a;
  return (v_top - v0) / a + (dist - d_acc) / v_top;
}

double distance_to_polygon(const std::vector<Point2>& ring, Point2 p) {
  if (map::point_in_polygon(ring, p)) return 0;
  double best = INFINITY;
  for (std::size_t i = 0; i < ring.size(); ++i) {
    const Point2 a = ring[i], b = ring[(i + 1) % ring.size()];
    const double dx = b.x - a.x, dy = b.y - a.y, l2 = dx * dx + dy * dy;
    const double t = l2 > 0 ? std::clamp(((p.x - a.x) * dx + (p.y - a.y) * dy) / l2, 0.0, 1.0) : 0.0;
    best = std::min(best, std::hypot(p.x - a.x - t * dx, p.y - a.y - t * dy));
  }
  return best;
}

// A stop `d` m ahead (from the reference point): the vehicle may not pass it. Not voted when
// stopping there needs more than max_decel (the vehicle is committed).
void vote_stop(const Situation& s, const TraitParams& p, double d, Ballot& b) {
  const double to_front = d - s.ego.front;
  if (to_front > 0.5 && s.ego.v * s.ego.v / (2 * to_front) > p.max_stop_decel) return;
  if (d >= s.lookahead) return;
  b.vote(Q::kStop, std::max(0.0, d), s.lookahead + 1, -p.w_rule);
}

// ---------------------------------------------------------------------------------------
class Progress final : public Trait {
 public:
  explicit Progress(const TraitParams& p) : p_(p) {}
  const char* name() const override { return "progress"; }
  void vote(const Situation& s, const Blocker&, Ballot& b) override {
    b.vote(Q::kStop, 0, s.lookahead, p_.w_progress);
    b.vote(Q::kSpeed, 0, s.max_speed, p_.w_progress);
    // The lane is where the vehicle belongs: a weak vote against any extension, so that the
    // extensions are 0 unless a trait asks for one (and a limit alone does not set them).
    b.vote(Q::kExtendLeft, 0, kNoExtension, -0.5 * p_.w_progress);
    b.vote(Q::kExtendRight, 0, kNoExtension, -0.5 * p_.w_progress);
  }
  TraitParams p_;
};

class SpeedLimit final : public Trait {
 public:
  explicit SpeedLimit(const TraitParams& p) : p_(p) {}
  const char* name() const override { return "speed_limit"; }
  void vote(const Situation& s, const Blocker&, Ballot& b) override {
    const double limit = s.route->at(s.ego.s).limit;
    if (limit > 0 && std::isfinite(limit)) b.vote(Q::kSpeed, limit, std::max(limit, s.max_speed) + 10, -p_.w_rule);
  }
  TraitParams p_;
};

class StopLineTrait final : public Trait {
 public:
  explicit StopLineTrait(const TraitParams& p) : p_(p) {}
  const char* name() const override { return "stop_line"; }
  void vote(const Situation& s, const Blocker&, Ballot& b) override {
    if (!s.spat) return;
    for (const auto& line : s.route->stop_lines()) {
      const double d = line.s - s.ego.s;
      if (d < -0.5 || d > s.lookahead) continue;
      if (stop_for_signal(s.spat, static_cast<std::uint32_t>(line.regulatory), s.ego.v, d, p_.amber_decel))
        b.vote(Q::kStop, std::max(0.0, d), s.lookahead + 1, -p_.w_rule);
    }
  }
  TraitParams p_;
};

// Right of way at junctions without lights, by the simulator's rule set (docs/scenarios.md).
class RightOfWay final : public Trait {
 public:
  explicit RightOfWay(const TraitParams& p) : p_(p) {}
  const char* name() const override { return "right_of_way"; }
  void vote(const Situation& s, const Blocker&, Ballot& b) override {
    if (!s.objects) return;
    bool voted = false;
    const double front = s.ego.s + s.ego.front;
    for (const auto& j : s.route->junctions()) {
      const double to_entry = j.s - front;
      if (to_entry > p_.yield_reach) break;
      if (to_entry < 0.5) continue;  // committed
      const double t_ego = to_entry / std::max(s.ego.v, 1.0);
      const double yaw = s.route->at(j.s).heading;
      bool wait = false;
      for (const auto& o : s.objects->objects) {
        if (walker(o.classification) || !std::isfinite(o.position.x) || !std::isfinite(o.position.y)) continue;
        const Point2 p{o.position.x, o.position.y};
        for (const auto& other : j.others) {
          const bool inside = map::point_in_polygon(other.polygon, p);
          const bool coming = !inside && !other.approach.empty() && map::point_in_polygon(other.approach, p);
          if (!inside && !coming) continue;
          const auto c = map::project(other.line, p);
          if (std::abs(std::remainder(o.heading - c.heading, 2 * M_PI)) > M_PI / 3) continue;  // not driving along it
          if (inside && c.s - o.extent.x / 2 > other.start + other.length) continue;           // through
          const double v = std::max(0.0, std::isfinite(o.velocity) ? o.velocity : 0.0);
          if (coming && (other.start - c.s > p_.yield_reach || v < p_.standing_speed)) continue;
          const double t_other = inside ? 0 : (other.start - c.s - o.extent.x / 2) / std::max(v, 0.5);
          bool priority = other.role > j.our_role;
          if (other.role == j.our_role) {
            const double cross = std::cos(yaw) * (p.y - j.at.y) - std::sin(yaw) * (p.x - j.at.x);
            priority = s.handedness == map::Handedness::kRight ? cross < 0 : cross > 0;
          }
          if (inside || (t_other < t_ego + p_.yield_time_gap && priority)) wait = true;
          if (wait) break;
        }
        if (wait) break;
      }
      if (!wait) continue;
      // Courtesy against deadlocks (as the simulator's actors): after yield_patience s of
      // standing, the vote pauses for half that.
      if (s.ego.v < 0.1) {
        if (waiting_since_ < 0) waiting_since_ = runtime::to_seconds(s.now);
        if (runtime::to_seconds(s.now) - waiting_since_ > p_.yield_patience) {
          pause_until_ = runtime::to_seconds(s.now) + p_.yield_patience / 2;
          waiting_since_ = -1;  // the next wait counts afresh
        }
      }
      if (runtime::to_seconds(s.now) < pause_until_) {
        waiting_since_ = -1;
        return;
      }
      vote_stop(s, p_, j.s - s.ego.s, b);
      voted = true;
      break;
    }
    if (!voted || s.ego.v >= 0.1) waiting_since_ = -1;
  }
  TraitParams p_;
  double waiting_since_ = -1, pause_until_ = -1;
};

class CrosswalkTrait final : public Trait {
 public:
  explicit CrosswalkTrait(const TraitParams& p) : p_(p) {}
  const char* name() const override { return "crosswalk"; }
  void vote(const Situation& s, const Blocker&, Ballot& b) override {
    if (!s.objects) return;
    for (const auto& cw : s.route->crosswalks()) {
      if (cw.s1 < s.ego.s || cw.s0 - s.ego.s > s.lookahead) continue;
      if (cw.s0 < s.ego.s + s.ego.front - 0.5) continue;  // on it already: clear it
      for (const auto& o : s.objects->objects) {
        if (o.classification != msgs::ObjectClass::kPedestrian || !std::isfinite(o.position.x) || !std::isfinite(o.position.y)) continue;
        const Point2 p{o.position.x, o.position.y};
        const double dist = distance_to_polygon(cw.polygon, p);
        if (dist > p_.crosswalk_reach) continue;
        // Beside our lane and walking away from it: it is not crossing our path.
        const auto c = s.route->project(p);
        const Sample& smp = s.route->at(c.s);
        const double edge = c.d > 0 ? smp.left.edge : smp.right.edge;
        const double v = std::isfinite(o.velocity) ? o.velocity : 0.0;
        const double lateral_v = v * std::sin(o.heading - smp.heading);
        if (std::abs(c.d) > edge + 0.5 && c.d * lateral_v > 0) continue;
        if (dist > 0 && std::abs(v) > p_.standing_speed && c.d * lateral_v > 0) continue;
        vote_stop(s, p_, cw.s0 - s.ego.s, b);
        return;
      }
    }
  }
  TraitParams p_;
};

// A standing obstacle in our lane: extend the area past it on the side with room.
class ExtendPast : public Trait {
 public:
  ExtendPast(const TraitParams& p, bool standing) : p_(p), standing_(standing) {}
  const char* name() const override { return standing_ ? "parked_vehicle" : "slow_road_user"; }
  void vote(const Situation& s, const Blocker& bl, Ballot& b) override {
    side_ = 0;
    if (!bl.found || bl.obstacle.standing != standing_) return;
    const bool left_first = s.handedness == map::Handedness::kRight;
    for (int k = 0; k < 2; ++k) {
      const bool left = (k == 0) == left_first;
      const double need = left ? bl.need_left : bl.need_right, room = left ? bl.room_left : bl.room_right;
      if (need <= 0) return;  // it fits in the lane
      if (k == 0) side_ = left ? 1 : -1, need_ = need;  // waited for on the preferred side if no side has room
      if (need > room || !bl.parked) continue;
      const bool committed = left ? s.ego.d > p_.commit_offset : s.ego.d < -p_.commit_offset;
      b.vote(left ? Q::kExtendLeft : Q::kExtendRight, 0, need, committed ? p_.w_commit : p_.w_extend);
      b.section(bl.s0, bl.s1);
      side_ = left ? 1 : -1;
      need_ = need;
      return;
    }
  }
  // Denied (oncoming traffic): wait wait_gap behind a standing obstacle, where the pass can
  // still begin with a ramp the vehicle can steer.
  void after_extension(const Situation& s, const Blocker& bl, double left, double right, Ballot& b) override {
    const int side = side_;
    side_ = 0;
    const bool same = waiting_ && std::abs(bl.obstacle.s0 - waiting_s0_) < 3;
    waiting_ = false;
    if (!standing_ || !bl.found || !bl.obstacle.standing || bl.queue || side == 0) return;
    if ((side > 0 ? left : right) >= need_ - 1e-6) return;
    // A wait begins only while approaching (a vehicle standing already does not begin one for
    // what may be a queue or a perception artefact in front of it), and holds once begun.
    if (!same && s.ego.v < p_.standing_speed) return;
    const double d = bl.obstacle.s0 - p_.wait_gap - s.ego.s;
    if (d <= 0 && !same) return;  // nearer already: the planner's own gap to the obstacle applies
    vote_stop(s, p_, std::max(0.0, d), b);
    waiting_ = true, waiting_s0_ = bl.obstacle.s0;
  }
  bool waiting_ = false;
  double waiting_s0_ = 0;
  int side_ = 0;
  double need_ = 0;
  TraitParams p_;
  bool standing_;
};

// A lane blocked ahead with a permitted neighbour: the whole neighbouring lane (a lane change).
class LaneChangeTrait final : public Trait {
 public:
  explicit LaneChangeTrait(const TraitParams& p) : p_(p) {}
  const char* name() const override { return "lane_change"; }
  void vote(const Situation&, const Blocker& bl, Ballot& b) override {
    if (!bl.found || !bl.parked || !bl.obstacle.standing) return;
    for (int left = 1; left >= 0; --left) {
      const bool permitted = left ? bl.permitted_left : bl.permitted_right;
      const double need = left ? bl.need_left : bl.need_right, room = left ? bl.room_left : bl.room_right;
      if (!permitted || need <= 0 || room < need || room <= 0) continue;
      b.vote(left ? Q::kExtendLeft : Q::kExtendRight, 0, room, p_.w_extend);
      b.section(bl.s0, bl.s1);
    }
  }
  TraitParams p_;
};

// How long a pass takes: to where the vehicle is back in its lane, past the obstacle (which
// moves on meanwhile) with its rear clear, at least at pass_speed (reached with pass_accel).
struct PassTiming {
  double v_pass = 0;   // m/s
  double t_pass = 0;   // s
  double clear_s = 0;  // route arc length where the vehicle is back in lane then
};
PassTiming pass_timing(const Situation& s, const Blocker& bl, const TraitParams& p) {
  const double limit = s.route->at(s.ego.s).limit;
  const double v_pass = std::max(std::min(limit > 0 ? limit : s.max_speed, std::max(s.ego.v, p.pass_speed)), 0.5);
  const double back_in = bl.obstacle.s1 + s.ego.rear + p.section_after / 2;
  PassTiming t;
  t.v_pass = v_pass;
  if (bl.obstacle.standing) {
    t.t_pass = time_to_cover(back_in - s.ego.s, s.ego.v, v_pass, p.pass_accel);
    t.clear_s = back_in;
  } else {
    const double rel = std::max(0.5, v_pass - std::max(0.0, bl.obstacle.speed));
    t.t_pass = (back_in - s.ego.s) / rel;
    t.clear_s = back_in + bl.obstacle.speed * t.t_pass;
  }
  return t;
}

// The obstacle lies in the lane beside ours on that side (`room` wide), within `tol` (m;
// positive widens the band, negative narrows it).
bool beside_lane(const Situation& s, const Obstacle& o, bool left, double room, double tol) {
  const Sample& smp = s.route->at(0.5 * (o.s0 + o.s1));
  const double lo = left ? smp.left.edge : -smp.right.edge - room, hi = left ? smp.left.edge + room : -smp.right.edge;
  return o.d_hi >= lo - tol && o.d_lo <= hi + tol;
}

// Oncoming traffic in the lane an extension would use: narrow (no extension) unless the
// vehicle is back in its lane, with a margin, before the oncoming one gets there.
class OncomingTraffic final : public Trait {
 public:
  explicit OncomingTraffic(const TraitParams& p) : p_(p) {}
  const char* name() const override { return "oncoming_traffic"; }
  void vote(const Situation& s, const Blocker& bl, Ballot& b) override {
    if (!bl.found) return;
    const PassTiming pt = pass_timing(s, bl, p_);
    for (int left = 1; left >= 0; --left) {
      const bool oncoming = left ? bl.oncoming_left : bl.oncoming_right;
      const double room = left ? bl.room_left : bl.room_right;
      if (!oncoming || room <= 0) continue;
      bool conflict = false;
      for (const auto& o : s.obstacles) {
        if (o.from_costmap || o.standing || o.speed > -p_.standing_speed) continue;  // towards us only
        if (!beside_lane(s, o, left, room, 0.5)) continue;                           // not in that lane
        if (o.s1 < s.ego.s - s.ego.rear) continue;                                  // behind us already
        const double arrives = o.s0 + o.speed * (pt.t_pass + p_.oncoming_time_margin);
        if (arrives < pt.clear_s + p_.oncoming_gap) conflict = true;
      }
      if (conflict) b.vote(left ? Q::kExtendLeft : Q::kExtendRight, 0, room + 1, -p_.w_narrow);
    }
  }
  TraitParams p_;
};

// Traffic our way in the neighbouring lane an extension would use: narrow while a vehicle
// there is beside us, or comes up from behind faster than us and would reach us before the
// pass is done.
class LaneTraffic final : public Trait {
 public:
  explicit LaneTraffic(const TraitParams& p) : p_(p) {}
  const char* name() const override { return "lane_traffic"; }
  void vote(const Situation& s, const Blocker& bl, Ballot& b) override {
    if (!bl.found) return;
    const PassTiming pt = pass_timing(s, bl, p_);
    for (int left = 1; left >= 0; --left) {
      const bool same_way = left ? !bl.oncoming_left : !bl.oncoming_right;
      const double room = left ? bl.room_left : bl.room_right;
      if (!same_way || room <= 0) continue;
      bool conflict = false;
      for (const auto& o : s.obstacles) {
        if (o.from_costmap || o.speed < p_.standing_speed || walker(o.cls)) continue;
        if (!beside_lane(s, o, left, room, -0.3)) continue;  // not (well) in that lane
        const double ego_rear = s.ego.s - s.ego.rear, ego_front = s.ego.s + s.ego.front;
        if (o.s0 > ego_front + p_.oncoming_gap) continue;  // ahead of us: the planner follows it
        if (o.s1 > ego_rear - p_.oncoming_gap) {
          conflict = true;  // beside us
          break;
        }
        // Behind: it reaches our rear before we are back in, with the margin.
        const double closing = o.speed - std::min(pt.v_pass, std::max(s.ego.v, 0.0));
        if (closing > 0 && (ego_rear - o.s1 - p_.oncoming_gap) / closing < pt.t_pass + p_.oncoming_time_margin) conflict = true;
      }
      if (conflict) b.vote(left ? Q::kExtendLeft : Q::kExtendRight, 0, room + 1, -p_.w_narrow);
    }
  }
  TraitParams p_;
};

// The road beside the lane bounds every extension: kerbs, and obstacles standing there.
class RoadEdge final : public Trait {
 public:
  explicit RoadEdge(const TraitParams& p) : p_(p) {}
  const char* name() const override { return "road_edge"; }
  void vote(const Situation&, const Blocker& bl, Ballot& b) override {
    if (!bl.found) return;
    b.vote(Q::kExtendLeft, std::max(0.0, bl.room_left), std::max(0.0, bl.room_left) + kNoExtension, -p_.w_rule);
    b.vote(Q::kExtendRight, std::max(0.0, bl.room_right), std::max(0.0, bl.room_right) + kNoExtension, -p_.w_rule);
  }
  TraitParams p_;
};

}  // namespace

double BlockerFinder::standing_for(const Obstacle& o, const RouteModel& r, runtime::Time now) {
  const Point2 at = r.point(o.s0, 0.5 * (o.d_lo + o.d_hi));
  for (auto& e : seen_) {
    if (e.by_place != o.from_costmap) continue;
    if (e.by_place ? std::hypot(e.at.x - at.x, e.at.y - at.y) > 1.5 : e.id != o.id) continue;
    if (now - e.last > std::chrono::milliseconds(1500)) e.since = now;  // seen again after a long gap
    e.last = now, e.at = at;
    return runtime::to_seconds(now - e.since);
  }
  // Forget entries not seen for 5 s, then remember this one (bounded: the oldest goes).
  std::erase_if(seen_, [&](const Seen& e) { return now - e.last > std::chrono::seconds(5); });
  if (seen_.size() >= kMaxSeen)  // full: the one unseen longest goes
    seen_.erase(std::min_element(seen_.begin(), seen_.end(), [](const Seen& a, const Seen& b) { return a.last < b.last; }));
  seen_.push_back({o.id, at, o.from_costmap, now, now});
  return 0;
}

// A standing obstacle with a road user, a stop line or a junction entry within queue_gap
// in front of it is waiting in a queue, not parked.
bool BlockerFinder::queueing(const Situation& s, const Obstacle& o) const {
  const double end = o.s1 + p_.queue_gap;
  for (const auto& q : s.obstacles) {
    if (&q == &o || walker(q.cls) || q.s0 <= o.s1 - 0.5 || q.s0 > end) continue;
    const Sample& smp = s.route->at(0.5 * (q.s0 + q.s1));
    if (q.d_hi > -smp.right.edge && q.d_lo < smp.left.edge) return true;
  }
  for (const auto& l : s.route->stop_lines())
    if (l.s > o.s1 - 0.5 && l.s <= end) return true;
  for (const auto& j : s.route->junctions())
    if (j.s > o.s1 - 0.5 && j.s <= end) return true;
  return false;
}

Blocker BlockerFinder::find(const Situation& s) {
  Blocker best;
  const RouteModel& r = *s.route;
  const double limit = r.at(s.ego.s).limit;
  for (const auto& o : s.obstacles) {
    if (walker(o.cls)) continue;
    if (o.s1 < s.ego.s - s.ego.rear || o.s0 > s.ego.s + p_.pass_lookahead) continue;
    const Sample& smp = r.at(0.5 * (o.s0 + o.s1));
    if (o.d_hi <= -smp.right.edge || o.d_lo >= smp.left.edge) continue;  // not in our lane
    const bool standing = o.standing;
    bool parked = true, queue = false;
    if (standing) {
      queue = queueing(s, o);
      parked = standing_for(o, r, s.now) >= p_.parked_after && !queue;
    }
    else if (o.speed < p_.standing_speed || o.speed > p_.overtake_max_speed || std::min(limit, s.max_speed) - o.speed < p_.overtake_speed_gain)
      continue;
    if (best.found && o.s0 >= best.obstacle.s0) continue;
    best.found = true;
    best.parked = parked;
    best.queue = queue;
    best.obstacle = o;
  }
  if (!best.found) {
    // Perception flickers: a blocker seen moments ago that is still ahead stays.
    if (last_.found && s.now - last_seen_ <= runtime::from_seconds(p_.blocker_hold) && last_.obstacle.s1 > s.ego.s - s.ego.rear)
      return last_;
    last_.found = false;
    return best;
  }
  auto& o = best.obstacle;
  best.clearance = o.standing ? p_.parked_clearance : cyclist(o.cls) ? p_.cyclist_clearance : p_.vehicle_clearance;
  const Sample& at = r.at(0.5 * (o.s0 + o.s1));
  const double width = 2 * s.ego.half_width;
  best.need_left = o.d_hi + best.clearance + width + p_.area_margin - at.left.edge;
  best.need_right = -(o.d_lo - best.clearance - width - p_.area_margin) - at.right.edge;
  // The same obstacle as before (perception sees varying parts of it): its need does not
  // shrink, or a pass under way would lose its room.
  if (last_.found && std::abs(o.s0 - last_.obstacle.s0) < 3 && std::abs(0.5 * (o.d_lo + o.d_hi) - 0.5 * (last_.obstacle.d_lo + last_.obstacle.d_hi)) < 1.5) {
    best.need_left = std::max(best.need_left, last_.need_left);
    best.need_right = std::max(best.need_right, last_.need_right);
    // Parked stays parked (while it stands and nothing queues in front of it).
    best.parked = best.parked || (last_.parked && last_.obstacle.standing && o.standing && !best.queue);
  }
  best.s0 = std::max(0.0, o.s0 - s.ego.front - p_.section_before);
  best.s1 = o.s1 + s.ego.rear + p_.section_after;
  // Room beside the lane where the vehicle is beside the obstacle: the narrowest, less
  // obstacles standing in it.
  best.room_left = best.room_right = INFINITY;
  for (double si = std::max(o.s0 - s.ego.front, s.ego.s); si <= o.s1 + s.ego.rear + 2 && si <= r.length(); si += RouteModel::kStep) {
    const Sample& smp = r.at(si);
    best.room_left = std::min(best.room_left, smp.left.room);
    best.room_right = std::min(best.room_right, smp.right.room);
  }
  if (!std::isfinite(best.room_left)) best.room_left = at.left.room;
  if (!std::isfinite(best.room_right)) best.room_right = at.right.room;
  for (const auto& q : s.obstacles) {
    if (&q == &o || !q.standing || q.s1 < best.s0 || q.s0 > o.s1 + s.ego.rear) continue;
    const Sample& smp = r.at(0.5 * (q.s0 + q.s1));
    if (q.d_lo >= smp.left.edge) best.room_left = std::min(best.room_left, q.d_lo - smp.left.edge - best.clearance);
    if (q.d_hi <= -smp.right.edge) best.room_right = std::min(best.room_right, -q.d_hi - smp.right.edge - best.clearance);
  }
  best.room_left = std::max(0.0, best.room_left), best.room_right = std::max(0.0, best.room_right);
  best.oncoming_left = at.left.oncoming, best.oncoming_right = at.right.oncoming;
  best.permitted_left = at.left.permitted, best.permitted_right = at.right.permitted;
  last_ = best;
  last_seen_ = s.now;
  return best;
}

const std::vector<std::string>& trait_names() {
  static const std::vector<std::string> names = {"progress", "speed_limit", "stop_line", "right_of_way", "crosswalk",
                                                 "parked_vehicle", "slow_road_user", "lane_change", "oncoming_traffic", "lane_traffic",
                                                 "road_edge"};
  return names;
}

std::unique_ptr<Trait> make_trait(const std::string& name, const TraitParams& p) {
  if (name == "progress") return std::make_unique<Progress>(p);
  if (name == "speed_limit") return std::make_unique<SpeedLimit>(p);
  if (name == "stop_line") return std::make_unique<StopLineTrait>(p);
  if (name == "right_of_way") return std::make_unique<RightOfWay>(p);
  if (name == "crosswalk") return std::make_unique<CrosswalkTrait>(p);
  if (name == "parked_vehicle") return std::make_unique<ExtendPast>(p, true);
  if (name == "slow_road_user") return std::make_unique<ExtendPast>(p, false);
  if (name == "lane_change") return std::make_unique<LaneChangeTrait>(p);
  if (name == "oncoming_traffic") return std::make_unique<OncomingTraffic>(p);
  if (name == "lane_traffic") return std::make_unique<LaneTraffic>(p);
  if (name == "road_edge") return std::make_unique<RoadEdge>(p);
  std::string known;
  for (const auto& n : trait_names()) known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown trait '" + name + "' (known: " + known + ")");
}

}  // namespace onestack::maneuver
