// Maneuver with traits and the resolver (paper Sec. II-E, Fig. 3; docs/maneuver.md): the
// traits vote on the lateral extension of the driving area per side, the speed and the stop
// position; the resolver settles each; the result is the driving area and the maneuver
// limits the planner consumes, and the votes for the report (maneuver/votes).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <optional>

#include "onestack/stages/maneuver_stage.hpp"
#include "onestack/vehicles/vehicle.hpp"
#include "traits.hpp"

namespace onestack::plugins {
namespace rt = onestack::runtime;
namespace mv = onestack::maneuver;
using msgs::Point2;

class TraitManeuver final : public stages::ManeuverStage {
 public:
  static rt::ParamSchema schema() {
    const mv::TraitParams d;
    rt::ParamSchema s;
    s.add_string("vehicle", "", "vehicle file (front, rear and width of the footprint)")
        .add_string("rules", "de", "traffic rules location", {"de", "gb", "jp"})
        .add_string_list("traits", mv::trait_names(), "the traits that vote, by name")
        .add_bool("widen_to_neighbours", true, "the base area includes neighbouring lanes the rules allow changing to")
        .add_double("max_speed", 16.7, "m/s", "upper bound on top of the lane limits", 0.1, 70)
        .add_double("lookahead", 120, "m", "stops and obstacles farther than this are ignored", 10, 1000)
        .add_double("costmap_inset", 0.3, "m", "lethal cells nearer than this to a band's edge (kerbs) are ignored", 0, 2)
        .add_double("w_progress", d.w_progress, "", "weight of the route's wish to go on", 0, 100)
        .add_double("w_extend", d.w_extend, "", "weight of a vote to extend the area", 0, 100)
        .add_double("w_commit", d.w_commit, "", "weight of an extension the vehicle is already using", 0, 100)
        .add_double("w_narrow", d.w_narrow, "", "weight of oncoming traffic's vote against an extension", 0, 100)
        .add_double("w_rule", d.w_rule, "", "weight of rules: limits, stops, the road's edge", 0, 100)
        .add_double("standing_speed", d.standing_speed, "m/s", "slower objects stand", 0, 5)
        .add_double("parked_after", d.parked_after, "s", "an object standing this long counts as parked", 0, 60)
        .add_double("queue_gap", d.queue_gap, "m", "a road user, stop line or junction this close ahead of a standing one: a queue, not parked", 0, 100)
        .add_double("overtake_max_speed", d.overtake_max_speed, "m/s", "road users slower than this may be overtaken", 0, 30)
        .add_double("overtake_speed_gain", d.overtake_speed_gain, "m/s", "the limit must exceed the road user's speed by this", 0, 30)
        .add_double("parked_clearance", d.parked_clearance, "m", "lateral clearance to a standing obstacle", 0, 5)
        .add_double("vehicle_clearance", d.vehicle_clearance, "m", "lateral clearance to a moving vehicle", 0, 5)
        .add_double("cyclist_clearance", d.cyclist_clearance, "m", "lateral clearance to a cyclist", 0, 5)
        .add_double("pass_lookahead", d.pass_lookahead, "m", "obstacles farther than this are not planned around yet", 5, 500)
        .add_double("section_before", d.section_before, "m", "extension before the obstacle (covers the planner's approach ramp)", 0, 200)
        .add_double("section_after", d.section_after, "m", "extension after the obstacle (the ramp back)", 0, 200)
        .add_double("commit_offset", d.commit_offset, "m", "off the lane centre by this towards the side: committed to the pass", 0, 5)
        .add_double("area_margin", d.area_margin, "m", "extension beyond what the footprint needs", 0, 2)
        .add_double("wait_gap", d.wait_gap, "m", "wait this far behind an obstacle while passing it is denied", 0, 50)
        .add_double("blocker_hold", d.blocker_hold, "s", "a blocker not seen for up to this long is kept (perception flicker)", 0, 5)
        .add_double("pass_speed", d.pass_speed, "m/s", "the vehicle passes at least this fast", 0.5, 30)
        .add_double("pass_accel", d.pass_accel, "m/s^2", "acceleration assumed to reach the pass speed", 0.1, 10)
        .add_double("oncoming_time_margin", d.oncoming_time_margin, "s", "the oncoming vehicle must be away this much longer", 0, 30)
        .add_double("oncoming_gap", d.oncoming_gap, "m", "distance kept to the oncoming vehicle then", 0, 200)
        .add_double("amber_decel", d.amber_decel, "m/s^2", "stop at amber only if this deceleration suffices", 0.5, 10)
        .add_double("yield_time_gap", d.yield_time_gap, "s", "a participant with right of way arriving sooner than we are through plus this", 0, 30)
        .add_double("yield_reach", d.yield_reach, "m", "participants farther before the junction are not considered", 0, 200)
        .add_double("max_stop_decel", d.max_stop_decel, "m/s^2", "a stop needing more deceleration is not voted (committed)", 0.5, 12)
        .add_double("yield_patience", d.yield_patience, "s", "standing for a yield this long pauses the vote (deadlocks)", 1, 120)
        .add_double("crosswalk_reach", d.crosswalk_reach, "m", "a pedestrian this close to a crosswalk counts as crossing", 0, 20);
    return s;
  }

  void configure(rt::Context& ctx) override {
    ctx_ = &ctx;
    const auto& q = ctx.params();
    if (const std::string v = q.get_string("vehicle"); !v.empty()) {
      const auto vd = vehicles::VehicleDescription::load(ctx.resolve_path(v));
      const double c = vd.reference_to_center();
      ego_.front = c + vd.length / 2, ego_.rear = vd.length / 2 - c, ego_.half_width = vd.width / 2;
      vehicle_max_speed_ = vd.max_speed;
    }
    rules_ = q.get_string("rules");
    options_.widen_to_neighbours = q.get_bool("widen_to_neighbours");
    max_speed_ = q.get_double("max_speed");
    if (vehicle_max_speed_ > 0) max_speed_ = std::min(max_speed_, vehicle_max_speed_);  // no faster than the vehicle can
    lookahead_ = q.get_double("lookahead");
    inset_ = q.get_double("costmap_inset");
    auto& p = params_;
    p.w_progress = q.get_double("w_progress"), p.w_extend = q.get_double("w_extend"), p.w_commit = q.get_double("w_commit");
    p.w_narrow = q.get_double("w_narrow"), p.w_rule = q.get_double("w_rule");
    p.standing_speed = q.get_double("standing_speed"), p.parked_after = q.get_double("parked_after");
    p.queue_gap = q.get_double("queue_gap");
    p.overtake_max_speed = q.get_double("overtake_max_speed"), p.overtake_speed_gain = q.get_double("overtake_speed_gain");
    p.parked_clearance = q.get_double("parked_clearance"), p.vehicle_clearance = q.get_double("vehicle_clearance");
    p.cyclist_clearance = q.get_double("cyclist_clearance"), p.pass_lookahead = q.get_double("pass_lookahead");
    p.section_before = q.get_double("section_before"), p.section_after = q.get_double("section_after");
    p.area_margin = q.get_double("area_margin"), p.wait_gap = q.get_double("wait_gap"), p.blocker_hold = q.get_double("blocker_hold");
    p.commit_offset = q.get_double("commit_offset"), p.pass_speed = q.get_double("pass_speed"), p.pass_accel = q.get_double("pass_accel");
    p.oncoming_time_margin = q.get_double("oncoming_time_margin"), p.oncoming_gap = q.get_double("oncoming_gap");
    p.amber_decel = q.get_double("amber_decel"), p.yield_time_gap = q.get_double("yield_time_gap");
    p.yield_reach = q.get_double("yield_reach"), p.max_stop_decel = q.get_double("max_stop_decel");
    p.yield_patience = q.get_double("yield_patience"), p.crosswalk_reach = q.get_double("crosswalk_reach");
    const auto names = q.get<std::vector<std::string>>("traits");
    if (names.empty()) throw std::runtime_error("parameter 'traits': empty (at least progress and speed_limit are needed)");
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (std::find(names.begin(), names.begin() + i, names[i]) != names.begin() + i)
        throw std::runtime_error("parameter 'traits': '" + names[i] + "' is listed twice");
      try {
        traits_.push_back(mv::make_trait(names[i], p));
      } catch (const std::invalid_argument& e) {
        throw std::runtime_error(std::string("parameter 'traits': ") + e.what());
      }
    }
    finder_.emplace(p);
    map_in_ = ctx.reader<map::LaneletMap>(topics::kMap);
    costmap_in_ = ctx.reader<msgs::OccupancyGrid>(topics::kCostmap, rt::ReaderOptions::latest().as_optional());
    votes_out_ = ctx.writer<msgs::ManeuverVotes>(topics::kManeuverVotes);
    sit_.obstacles.reserve(512);
    ends_.reserve(2 * msgs::ManeuverVotes::kMax);
    for (auto& r : res_) r.segments.reserve(2 * msgs::ManeuverVotes::kMax);
  }

  bool decide(const stages::ManeuverInputs& in, msgs::DrivingArea& area, msgs::ManeuverLimits& limits) override {
    if (!graph_) {
      map_ = map_in_->latest();
      if (!map_) return false;
      graph_.emplace(*map_, map::TrafficRules(rules_, map::Participant::kVehicle));
    }
    if (in.route->segments.empty()) return false;
    if (in.route->revision != revision_) {
      revision_ = in.route->revision;
      std::string error;
      if (!model_.build(*graph_, *in.route, options_, error)) {
        ctx_->status().error(error);
        model_ = {};
        return false;
      }
    }
    if (model_.empty()) return false;
    // The situation of this step.
    const Point2 here{in.pose->pose.position.x, in.pose->pose.position.y};
    const auto c = model_.project(here);
    sit_.now = in.now;
    sit_.ego = ego_;
    sit_.ego.s = c.s, sit_.ego.d = c.d, sit_.ego.v = std::max(0.0, in.pose->linear_velocity.x);
    sit_.route = &model_;
    sit_.objects = in.objects.get();
    sit_.spat = in.spat.get();
    sit_.handedness = graph_->rules().handedness();
    sit_.lookahead = lookahead_;
    sit_.max_speed = max_speed_;
    sit_.obstacles.clear();
    if (in.objects) mv::add_objects(sit_, *in.objects, kBehind, params_.standing_speed);
    const auto grid = costmap_in_->latest();
    if (grid) mv::add_costmap(sit_, *grid, 10, inset_);
    const mv::Blocker blocker = finder_->find(sit_);
    ballot_.clear();
    for (auto& t : traits_) {
      ballot_.begin(t->name());
      t->vote(sit_, blocker, ballot_);
    }
    // The resolver, per quantity: the extensions first, then the traits' second round, then
    // speed and stop.
    const double fallback[mv::kQuantities] = {0, 0, max_speed_, lookahead_};
    for (std::size_t k = 0; k < mv::kQuantities; ++k) {
      if (k == 2)
        for (auto& t : traits_) {
          ballot_.begin(t->name());
          t->after_extension(sit_, blocker, std::max(0.0, res_[0].value), std::max(0.0, res_[1].value), ballot_);
        }
      try {
        mv::resolve(ballot_.votes(static_cast<mv::Quantity>(k)), fallback[k], res_[k], ends_);
      } catch (const std::invalid_argument& e) {
        // A broken vote fails safe: no extension, speed 0, a stop here.
        ctx_->status().error(e.what());
        res_[k].value = 0, res_[k].decided = true;
      }
    }
    const double ext_left = std::max(0.0, res_[0].value), ext_right = std::max(0.0, res_[1].value);
    fill_area(area, ext_left, ext_right);
    limits.max_speed = std::clamp(res_[2].value, 0.0, max_speed_);
    limits.max_acceleration = 2.0;
    limits.max_deceleration = 3.0;
    limits.stop_distance = res_[3].decided && res_[3].value < lookahead_ - 1e-6 ? std::max(0.0, res_[3].value) : -1;
    limits.left_extension = ext_left;
    limits.right_extension = ext_right;
    limits.pass_clearance = blocker.found && (ext_left > 0 || ext_right > 0) ? blocker.clearance : 0;
    publish_votes(in.now);
    if (debug_)
      std::fprintf(stderr, "t %.1f s %.1f d %.2f v %.2f blocker %d%d [%.1f %.1f]x[%.2f %.2f] cm %d st %d need %.2f room %.2f ext %.2f stop %.1f obst %zu\n",
                   rt::to_seconds(in.now), sit_.ego.s, sit_.ego.d, sit_.ego.v, blocker.found, blocker.parked, blocker.obstacle.s0, blocker.obstacle.s1,
                   blocker.obstacle.d_lo, blocker.obstacle.d_hi, blocker.obstacle.from_costmap, blocker.obstacle.standing, blocker.need_left,
                   blocker.room_left, ext_left, limits.stop_distance, sit_.obstacles.size());
    if (debug_)
      for (std::size_t k = 0; k < mv::kQuantities; ++k)
        for (const auto& v : ballot_.votes(static_cast<mv::Quantity>(k)))
          if (std::strcmp(v.trait, "progress") && std::strcmp(v.trait, "speed_limit") && std::strcmp(v.trait, "road_edge"))
            std::fprintf(stderr, "   q%zu %s [%.2f %.2f] %.1f\n", k, v.trait, v.min, v.max, v.weight);
    return true;
  }

 private:
  // The base area; over the stretch a trait asked an extension for, each side's bound is the
  // lane's edge moved out by the resolved extension: wider where the traits agreed, and
  // narrower than the base area where they vetoed its neighbouring lane (traffic there).
  void fill_area(msgs::DrivingArea& area, double ext_left, double ext_right) {
    const auto& base = model_.base_area();
    const bool stretch = ballot_.has_section();
    const double s0 = ballot_.section_begin(), s1 = ballot_.section_end();
    for (int side = 0; side < 2; ++side) {
      const double ext = side == 0 ? ext_left : ext_right;
      const auto& pts = side == 0 ? base.left : base.right;
      const auto& ps = side == 0 ? model_.base_left_s() : model_.base_right_s();
      auto& out = side == 0 ? area.left : area.right;
      std::size_t i = 0;
      const auto copy = [&](std::size_t k) {
        out.push_back(pts[k]);
        if (side == 0) area.speed_limit.push_back(k < base.speed_limit.size() ? base.speed_limit[k] : 0.0);
      };
      for (; i < pts.size() && (!stretch || ps[i] < s0); ++i) copy(i);
      if (!stretch) continue;
      for (double s = s0; s <= std::min(s1, model_.length()); s += mv::RouteModel::kStep) {
        const mv::Sample& smp = model_.at(s);
        const mv::Side& sd = side == 0 ? smp.left : smp.right;
        const double d = sd.edge + ext;
        out.push_back(model_.point(s, side == 0 ? d : -d));
        if (side == 0) area.speed_limit.push_back(smp.limit);
      }
      for (; i < pts.size(); ++i)
        if (ps[i] > s1) copy(i);
    }
  }

  void publish_votes(rt::Time now) {
    auto& v = votes_;
    v.stamp = now;
    v.count = v.dropped = 0;
    for (std::size_t k = 0; k < mv::kQuantities; ++k) {
      v.result[k] = res_[k].value, v.decided[k] = res_[k].decided;
      for (const auto& vote : ballot_.votes(static_cast<mv::Quantity>(k))) {
        if (v.count >= msgs::ManeuverVotes::kMax) {
          ++v.dropped;
          continue;
        }
        auto& e = v.votes[v.count++];
        e.trait.fill(0);
        std::strncpy(e.trait.data(), vote.trait, e.trait.size() - 1);
        e.quantity = static_cast<mv::Quantity>(k), e.min = vote.min, e.max = vote.max, e.weight = vote.weight;
      }
    }
    votes_out_.publish(v);
  }

  rt::Context* ctx_ = nullptr;
  std::string rules_;
  mv::RouteModelOptions options_;
  double max_speed_ = 16.7, vehicle_max_speed_ = 0, lookahead_ = 120, inset_ = 0.3;
  mv::TraitParams params_;
  mv::Ego ego_;
  std::vector<std::unique_ptr<mv::Trait>> traits_;
  std::optional<mv::BlockerFinder> finder_;
  rt::Reader<map::LaneletMap>* map_in_ = nullptr;
  rt::Reader<msgs::OccupancyGrid>* costmap_in_ = nullptr;
  rt::Writer<msgs::ManeuverVotes> votes_out_;
  std::shared_ptr<const map::LaneletMap> map_;
  std::optional<map::RoutingGraph> graph_;
  std::uint64_t revision_ = ~0ull;
  mv::RouteModel model_;
  mv::Situation sit_;
  mv::Ballot ballot_;
  std::array<mv::Resolution, mv::kQuantities> res_;
  std::vector<double> ends_;
  msgs::ManeuverVotes votes_;
  bool debug_ = std::getenv("ONESTACK_TRAITS_DEBUG") != nullptr;
  static constexpr double kBehind = 80;  // m behind the ego objects are looked at (traffic coming up in the lane beside)
};

}  // namespace onestack::plugins

ONESTACK_PLUGIN("trait_maneuver", ONESTACK_STAGE(onestack::plugins::TraitManeuver, "trait_maneuver",
                                                  "maneuver traits vote, the resolver decides: driving area, speed, stops"))
