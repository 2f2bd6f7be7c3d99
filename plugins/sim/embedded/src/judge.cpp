// The judge component: records one frame per tick (ego state, every actor) and, when the
// run stops, scores it with judge::evaluate (nuPlan's closed-loop score, docs/judge.md) and
// writes result.json and a self-contained report.html.
#include "judge.hpp"

#include <cstring>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <sstream>

#include "onestack/map/map_queries.hpp"

namespace onestack::sim {

namespace {
using msgs::Point2;

std::string num(double v, int prec = 3) {
  std::ostringstream os;
  if (!std::isfinite(v)) return "null";
  os << std::fixed << std::setprecision(prec) << v;
  return os.str();
}

std::string json_string(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\', o += c;
    else if (static_cast<unsigned char>(c) < 0x20) o += ' ';
    else o += c;
  }
  return o + "\"";
}

std::string html(const std::string& s) {
  std::string o;
  for (char c : s) o += c == '<' ? "&lt;" : c == '>' ? "&gt;" : c == '&' ? "&amp;" : c == '\'' ? "&#39;" : std::string(1, c);
  return o;
}

judge::TrackClass track_class(msgs::ObjectClass c) {
  switch (c) {
    case msgs::ObjectClass::kPedestrian:
    case msgs::ObjectClass::kBicycle: return judge::TrackClass::kVru;
    case msgs::ObjectClass::kUnknown: return judge::TrackClass::kObject;
    default: return judge::TrackClass::kVehicle;
  }
}
}  // namespace

rt::ParamSchema Judge::schema() {
  rt::ParamSchema s;
  add_scenario_params(s, true);
  s.add_string("report_dir", "", "where result.json and report.html go (empty: no files)")
      .add_double("rate_hz", 10, "Hz", "evaluation rate (nuPlan: 10)", 1, 100)
      .add_double("pass_min_progress", 0.95, "", "ego progress / reference progress a passing run reaches", 0, 1)
      .add_double("pass_min_speed_compliance", 0.95, "", "speed-limit compliance a passing run reaches", 0, 1)
      .add_double("perception_range", 40, "m", "perception check: actors farther from the ego are not judged", 1, 500)
      .add_double("perception_gate", 3.0, "m", "perception check: a reported object this near an actor matches it", 0.1, 20)
      .add_double("tracking_speed_cap", 13.89, "m/s", "tracking errors: the capped figures take frames up to this speed (50 km/h)", 0, 100)
      .add_int("perception_lost_frames", 3, "", "perception check: frames unmatched in a row while visible that make a lost track", 1, 100);
  return s;
}

void Judge::configure(rt::Context& ctx) {
  ctx_ = &ctx;
  scenario_ = load_scenario(ctx);
  vehicle_ = load_vehicle(ctx);
  report_dir_ = ctx.params().get_string("report_dir");
  if (!report_dir_.empty()) report_dir_ = ctx.resolve_path(report_dir_);
  rate_ = ctx.params().get_double("rate_hz");
  bounds_.min_progress = ctx.params().get_double("pass_min_progress");
  bounds_.min_speed_compliance = ctx.params().get_double("pass_min_speed_compliance");
  truth_in_ = ctx.reader<msgs::Pose>(kGroundTruth);
  state_in_ = ctx.reader<msgs::VehicleState>(topics::kVehicleState);
  objects_in_ = ctx.reader<msgs::ObjectList>(kSimObjects, rt::ReaderOptions::latest().as_optional());
  map_in_ = ctx.reader<map::LaneletMap>(topics::kMap);
  traj_in_ = ctx.reader<msgs::Curvepoints>(topics::kGuardedTrajectory, rt::ReaderOptions::latest().as_optional());
  estimate_in_ = ctx.reader<msgs::Pose>(topics::kPose, rt::ReaderOptions::latest().as_optional());
  tracking_speed_cap_ = ctx.params().get_double("tracking_speed_cap");
  perceived_in_ = ctx.reader<msgs::ObjectList>(topics::kObjects, rt::ReaderOptions::latest().as_optional());
  costmap_in_ = ctx.reader<msgs::OccupancyGrid>(topics::kCostmap, rt::ReaderOptions::latest().as_optional());
  diagnostics_in_ = ctx.reader<rt::DiagnosticSummary>(topics::kDiagnostics, rt::ReaderOptions::latest().as_optional());
  mission_in_ = ctx.reader<msgs::MissionStatus>(topics::kMissionStatus, rt::ReaderOptions::queue(64).as_optional());
  trip_in_ = ctx.reader<msgs::TripEvent>(topics::kTrip, rt::ReaderOptions::queue(16).as_optional());
  predicted_in_ = ctx.reader<msgs::ObjectList>(topics::kPredictedObjects, rt::ReaderOptions::latest().as_optional());
  votes_in_ = ctx.reader<msgs::ManeuverVotes>(topics::kManeuverVotes, rt::ReaderOptions::latest().as_optional());
  perception_params_.range = ctx.params().get_double("perception_range");
  perception_params_.gate = ctx.params().get_double("perception_gate");
  perception_params_.lost_frames = static_cast<int>(ctx.params().get_int("perception_lost_frames"));
  // Sampled on the ego's own state messages, at the first one at or after each 1/rate
  // instant: a periodic trigger could run before the simulator's step of the same instant
  // and see the state one integration step old.
  ctx.set_default_trigger(rt::Trigger::on_message(kGroundTruth));
}

void Judge::start() {
  frames_.clear();
  lat_error_.clear();
  ctrl_error_.clear();
  perception_.clear();
  last_costmap_.reset();
  next_sample_ = rt::Time{0};
  goal_ = {};
  last_diagnostics_ = rt::Time{-1};
  last_status_.clear();
  stack_events_.clear();
  stack_events_dropped_ = 0;
  mission_answers_.clear();
  trips_.clear();
  last_votes_ = rt::Time{-1};
  trait_episodes_.clear();
  open_episodes_.clear();
  trait_episodes_dropped_ = 0;
  max_extension_[0] = max_extension_[1] = 0;
  first_extension_[0] = first_extension_[1] = -1;
  truth_tracks_.clear();
  prediction_samples_.clear();
  next_prediction_sample_ = 0;
}

void Judge::sample_votes() {
  const auto v = votes_in_->latest();
  if (!v || v->stamp == last_votes_) return;
  last_votes_ = v->stamp;
  const double t = rt::to_seconds(v->stamp);
  for (int k = 0; k < 2; ++k)
    if (v->decided[k] && std::isfinite(v->result[k])) {
      max_extension_[k] = std::max(max_extension_[k], v->result[k]);
      if (v->result[k] > 0 && first_extension_[k] < 0) first_extension_[k] = t;
    }
  const std::size_t n = std::min<std::size_t>(v->count, msgs::ManeuverVotes::kMax);
  for (std::size_t i = 0; i < n; ++i) {
    const auto& e = v->votes[i];
    const std::string name(e.trait.data(), strnlen(e.trait.data(), e.trait.size()));
    const int q = static_cast<int>(e.quantity);
    TraitEpisode* ep = nullptr;
    for (std::size_t k : open_episodes_) {
      auto& o = trait_episodes_[k];
      if (o.trait == name && o.quantity == q && (o.weight > 0) == (e.weight > 0)) {
        ep = &o;
        break;
      }
    }
    if (!ep) {
      if (trait_episodes_.size() >= kMaxTraitEpisodes) {
        ++trait_episodes_dropped_;
        continue;
      }
      open_episodes_.push_back(trait_episodes_.size());
      trait_episodes_.push_back({name, q, t, t, e.min, e.max, e.weight});
      ep = &trait_episodes_.back();
    }
    ep->to = t, ep->min = e.min, ep->max = e.max, ep->weight = e.weight;
  }
  // Episodes that did not vote in this decision close.
  std::erase_if(open_episodes_, [&](std::size_t k) { return trait_episodes_[k].to != t; });
}

void Judge::sample_diagnostics() {
  const auto d = diagnostics_in_->latest();
  if (!d || d->stamp == last_diagnostics_) return;
  last_diagnostics_ = d->stamp;
  const double t = rt::to_seconds(d->stamp);
  for (const auto& c : d->components) {
    if (c.name == ctx_->name()) continue;
    auto it = std::find_if(last_status_.begin(), last_status_.end(), [&](const auto& e) { return e.first == c.name; });
    const bool known = it != last_status_.end();
    if (!known) {
      last_status_.push_back({c.name, {rt::Level::kOk, ""}});
      it = last_status_.end() - 1;
    }
    auto& [level, message] = it->second;
    const bool changed = c.level != level || (c.level != rt::Level::kOk && c.message != message);
    if (changed && (known || c.level != rt::Level::kOk)) {
      if (stack_events_.size() < kMaxStackEvents) stack_events_.push_back({t, c.name, rt::to_string(c.level), c.message});
      else ++stack_events_dropped_;
    }
    level = c.level;
    message = c.message;
  }
}

// The stack's answer to a request of ego.missions, from its statuses for the request's
// mission id within kAnswerWindow: a `rejected` one is a refusal. An acceptance shows as
// what the request changes: a new mission's `planning`, an append's larger goals_total
// (than the id's last status before the request), a cancel's `idle`. Neither: no answer.
std::vector<std::string> Judge::mission_failures() const {
  constexpr double kAnswerWindow = 2.0;  // s: ten steps of the mission stage's 5 Hz
  std::vector<std::string> out;
  for (const auto& e : scenario_.missions) {
    if (e.expect.empty()) continue;
    const MissionAnswer* rejected = nullptr;
    bool accepted = false;
    std::uint32_t goals_before = 0;
    for (const auto& m : mission_answers_) {
      if (m.id != e.id) continue;
      if (m.t + 1e-9 < e.at_s) {
        if (m.state != "rejected") goals_before = m.goals_total;
        continue;
      }
      if (m.t > e.at_s + kAnswerWindow) break;
      if (m.state == "rejected") {
        if (!rejected) rejected = &m;
      } else if (e.kind == "new" ? m.state == "planning" : e.kind == "append" ? m.goals_total > goals_before : m.state == "idle") {
        accepted = true;
      }
    }
    const std::string what = e.kind + " '" + e.id + "' at " + num(e.at_s, 1) + " s";
    if (e.expect == "accepted" && rejected)
      out.push_back("mission " + what + ": rejected (" + rejected->reason + "), expected accepted");
    else if (e.expect == "accepted" && !accepted)
      out.push_back("mission " + what + ": no sign of acceptance within " + num(kAnswerWindow, 0) + " s");
    else if (e.expect == "rejected" && !rejected)
      out.push_back("mission " + what + ": not rejected within " + num(kAnswerWindow, 0) + " s, expected rejected");
  }
  return out;
}

void Judge::step() {
  sample_diagnostics();
  sample_votes();
  while (auto m = mission_in_->take()) {
    static const char* const kStates[] = {"idle", "planning", "driving", "arrived", "rejected", "failed"};
    const auto k = static_cast<std::size_t>(m->state);
    if (mission_answers_.size() < kMaxMissionAnswers)
      mission_answers_.push_back({rt::to_seconds(m->stamp), m->mission_id, k < 6 ? kStates[k] : "unknown", m->reason, m->goals_total});
  }
  while (auto t = trip_in_->take())
    if (trips_.size() < kMaxMissionAnswers)
      trips_.push_back({rt::to_seconds(t->stamp), t->mission_id, t->kind == msgs::TripEvent::Kind::kStart ? "start" : "stop", t->reason});
  if (!map_) {
    map_ = map_in_->latest();
    if (!map_) return;
    judge_map_ = std::make_unique<judge::JudgeMap>(*map_, scenario_.rules);
  }
  const auto pose = truth_in_->latest();
  const auto state = state_in_->latest();
  if (!pose || !state) return;
  // CommonRoad's goal test at every state (a narrow time interval may fall between frames).
  if (!scenario_.goal_regions.empty() && !std::isfinite(goal_.reached_at)) {
    goal_.checked = true;
    const double yaw = pose->pose.orientation.yaw(), off = vehicle_.reference_to_center();
    const Point2 centre{pose->pose.position.x + off * std::cos(yaw), pose->pose.position.y + off * std::sin(yaw)};
    for (const auto& g : scenario_.goal_regions)
      if (judge::in_goal(g, rt::to_seconds(pose->stamp), centre, std::abs(pose->linear_velocity.x), yaw)) {
        goal_.reached_at = rt::to_seconds(pose->stamp);
        break;
      }
  }
  if (pose->stamp < next_sample_) return;
  const rt::Time period = rt::from_seconds(1.0 / rate_);
  while (next_sample_ <= pose->stamp) next_sample_ = next_sample_ + period;
  judge::Frame f;
  f.t = rt::to_seconds(pose->stamp);
  f.x = pose->pose.position.x;
  f.y = pose->pose.position.y;
  f.yaw = pose->pose.orientation.yaw();
  f.v = std::abs(pose->linear_velocity.x);  // the exact values, not the (biased) odometry
  f.a = state->acceleration;
  f.yaw_rate = pose->angular_velocity.z;
  const auto truth_objects = objects_in_->latest();
  sample_perception(*pose, truth_objects.get());
  sample_prediction(f.t, truth_objects.get());
  if (const auto& objs = truth_objects)
    for (const auto& o : objs->objects) {
      judge::Track t;
      t.id = o.id;
      t.cls = track_class(o.classification);
      t.agent = t.cls != judge::TrackClass::kObject;
      t.x = o.position.x, t.y = o.position.y, t.yaw = o.heading, t.v = o.velocity;
      t.length = o.extent.x, t.width = o.extent.y;
      f.tracks.push_back(t);
    }
  double lat = NAN, ctrl = NAN;
  if (auto t = traj_in_->latest(); t && t->num_valid >= 2) {
    std::vector<Point2> line;
    for (const auto& p : *t) line.push_back({p.x, p.y});
    lat = std::abs(map::project(line, {f.x, f.y}).d);
    // the controller sees the estimate, not the truth: its own error excludes localization's
    if (auto e = estimate_in_->latest()) ctrl = std::abs(map::project(line, {e->pose.position.x, e->pose.position.y}).d);
  }
  frames_.push_back(std::move(f));
  lat_error_.push_back(lat);
  ctrl_error_.push_back(ctrl);
}

// One perception sample per frame while a perception stage publishes: which actors a LiDAR
// of the vehicle could see (in range, a line of sight from a mount to the box's centre or a
// corner at the mount's height), whether the costmap holds a standing one, and the objects.
void Judge::sample_perception(const msgs::Pose& ego, const msgs::ObjectList* truth) {
  const auto seen = perceived_in_->latest();
  if (!seen) return;
  if (auto c = costmap_in_->latest()) last_costmap_ = c;
  if (!static_built_ && map_) static_obstacles_ = static_obstacles(*map_), static_built_ = true;
  judge::PerceptionSample s;
  s.t = rt::to_seconds(ego.stamp);
  s.ego_x = ego.pose.position.x, s.ego_y = ego.pose.position.y;
  for (const auto& o : seen->objects) s.seen.push_back({o.id, o.position.x, o.position.y});
  if (truth) {
    const double yaw = ego.pose.orientation.yaw(), c = std::cos(yaw), sn = std::sin(yaw);
    std::vector<Obstacle> actors;
    for (const auto& o : truth->objects) actors.push_back(actor_obstacle(o));
    std::vector<const Obstacle*> blockers;
    for (const auto& ob : actors) blockers.push_back(&ob);
    for (const auto& ob : static_obstacles_)
      if (std::hypot(ob.cx - s.ego_x, ob.cy - s.ego_y) - ob.reach <= perception_params_.range) blockers.push_back(&ob);
    const auto* grid = last_costmap_.get();
    for (const auto& o : truth->objects) {
      judge::TruthSample t;
      t.id = o.id, t.x = o.position.x, t.y = o.position.y, t.speed = std::abs(o.velocity);
      const double oc = std::cos(o.heading), os = std::sin(o.heading);
      if (std::hypot(t.x - s.ego_x, t.y - s.ego_y) <= perception_params_.range)
        for (const auto& m : vehicle_.sensors) {
          if (m.type != "lidar" || t.visible) continue;
          const double mx = s.ego_x + m.x * c - m.y * sn, my = s.ego_y + m.x * sn + m.y * c;
          t.visible = box_visible(blockers, mx, my, m.z, o, std::clamp(m.z, 0.1, 0.9 * o.extent.z));
        }
      if (grid && grid->valid()) {
        for (double u = -o.extent.x / 2; u <= o.extent.x / 2 + 1e-9 && !t.in_costmap; u += grid->resolution)
          for (double v = -o.extent.y / 2; v <= o.extent.y / 2 + 1e-9; v += grid->resolution) {
            const std::uint8_t* c = grid->cell_at(o.position.x + u * oc - v * os, o.position.y + u * os + v * oc);
            if (c && *c == msgs::OccupancyGrid::kLethal) {
              t.in_costmap = true;
              break;
            }
          }
      }
      s.truth.push_back(t);
    }
  }
  perception_.push_back(std::move(s));
}

void Judge::sample_prediction(double, const msgs::ObjectList* truth) {
  if (!truth) return;
  const double tt = rt::to_seconds(truth->stamp);  // the truth's own time, not the ego's
  for (const auto& o : truth->objects) {
    auto& tr = truth_tracks_[o.id];
    if (tr.empty() || tt > tr.back().t + 1e-9) tr.push_back({tt, o.position.x, o.position.y, o.heading, std::abs(o.velocity)});
  }
  const auto pred = predicted_in_->latest();
  if (!pred || prediction_samples_.size() >= kMaxPredictionSamples) return;
  const double t0 = rt::to_seconds(pred->stamp);
  if (t0 + 1e-9 < next_prediction_sample_) return;  // also: the same list is not sampled twice
  next_prediction_sample_ = t0 + 0.5;
  // Each predicted object to the nearest moving actor where the actors were at the list's
  // stamp (not now: the list is older than this frame); each actor matched once.
  std::vector<std::uint64_t> taken;
  for (const auto& p : pred->objects) {
    if (p.predictions.empty()) continue;
    std::uint64_t best = 0;
    bool found = false;
    double best_d = prediction_params_.gate;
    for (const auto& [id, tr] : truth_tracks_) {
      judge::TruthPoint at;
      if (!judge::truth_at(tr, t0, at) || at.speed < prediction_params_.moving_speed) continue;
      if (std::find(taken.begin(), taken.end(), id) != taken.end()) continue;
      const double d = std::hypot(at.x - p.position.x, at.y - p.position.y);
      if (d < best_d) best = id, best_d = d, found = true;
    }
    if (!found) continue;
    taken.push_back(best);
    judge::PredictionSample s;
    s.t = t0;
    s.actor = best;
    std::vector<const msgs::PredictedTrajectory*> order;
    for (const auto& h : p.predictions) order.push_back(&h);
    std::stable_sort(order.begin(), order.end(), [](auto* a, auto* b) { return a->probability > b->probability; });
    for (const auto* h : order) {
      judge::PredictedPath path;
      path.probability = h->probability;
      for (const auto& q : h->points) path.points.push_back({q.t, q.x, q.y, q.heading});
      s.hypotheses.push_back(std::move(path));
    }
    prediction_samples_.push_back(std::move(s));
  }
}

void Judge::stop() {
  if (report_dir_.empty()) return;
  judge::Result r;
  if (judge_map_) r = judge::evaluate(frames_, *judge_map_, scenario_, vehicle_, bounds_, goal_);
  else r.failed.push_back("the map never arrived");
  for (auto& f : mission_failures()) {  // the stack answered a request of ego.missions otherwise than expected
    r.failed.push_back(std::move(f));
    r.passed = false;
  }
  write_reports(r);
}

void Judge::write_reports(const judge::Result& r) const {
  namespace fs = std::filesystem;
  fs::create_directories(report_dir_);
  std::vector<double> speed;  // per frame, as the errors
  speed.reserve(frames_.size());
  for (const auto& f : frames_) speed.push_back(f.v);
  const judge::TrackingStats truth = judge::tracking_stats(lat_error_, speed, tracking_speed_cap_);
  const judge::TrackingStats ctrl = judge::tracking_stats(ctrl_error_, speed, tracking_speed_cap_);
  const judge::PerceptionResult pr = judge::evaluate_perception(perception_, perception_params_);
  std::string perception_json = "null";
  if (pr.evaluated) {
    perception_json = "{\"frames\": " + std::to_string(pr.frames) + ", \"moving_actors\": " + std::to_string(pr.moving_actors) +
                      ", \"ospa_mean_m\": " + num(pr.ospa_mean, 3) + ", \"ospa_max_m\": " + num(pr.ospa_max, 3) +
                      ", \"ospa_c_m\": " + num(perception_params_.ospa_c, 1) + ", \"id_switches\": " + std::to_string(pr.id_switches) +
                      ", \"lost_tracks\": " + std::to_string(pr.lost_tracks) + ", \"never_matched\": " + std::to_string(pr.never_matched) +
                      ", \"latency_mean_s\": " + num(pr.latency_mean_s, 2) + ", \"latency_max_s\": " + num(pr.latency_max_s, 2) +
                      ", \"standing_covered\": " + num(pr.standing_covered, 3) +
                      ", \"false_objects_per_frame\": " + num(pr.false_objects_per_frame, 2) + ", \"events\": [";
    for (std::size_t i = 0; i < pr.events.size(); ++i) {
      const auto& e = pr.events[i];
      perception_json += std::string(i ? ", " : "") + "{\"t\": " + num(e.t, 2) + ", \"kind\": " + json_string(e.kind) +
                         ", \"actor\": " + std::to_string(e.actor) + ", \"x\": " + num(e.x, 2) + ", \"y\": " + num(e.y, 2) +
                         ", \"nearest_m\": " + num(e.nearest_m, 2) + ", \"from_track\": " + std::to_string(e.from_track) +
                         ", \"to_track\": " + std::to_string(e.to_track) + "}";
    }
    perception_json += "]}";
  }
  const judge::PredictionResult pe = judge::evaluate_prediction(prediction_samples_, truth_tracks_, prediction_params_);
  const auto horizon = [](const judge::HorizonStats& h) -> std::string {
    if (h.n == 0) return "null";
    return "{\"n\": " + std::to_string(h.n) + ", \"ade_m\": " + num(h.ade, 3) + ", \"fde_m\": " + num(h.fde, 3) +
           ", \"min_fde_m\": " + num(h.min_fde, 3) + ", \"miss_rate\": " + num(h.miss, 3) + "}";
  };
  const std::string prediction_json =
      pe.evaluated ? "{\"h3\": " + horizon(pe.all3) + ", \"h5\": " + horizon(pe.all5) + ", \"turning_h3\": " + horizon(pe.turning3) +
                         ", \"turning_h5\": " + horizon(pe.turning5) + "}"
                   : std::string("null");
  std::ofstream j(fs::path(report_dir_) / "result.json");
  j << "{\n  \"scenario\": " << json_string(scenario_.name) << ",\n  \"vehicle\": " << json_string(vehicle_.name)
    << ",\n  \"passed\": " << (r.passed ? "true" : "false") << ",\n  \"score\": " << num(r.score, 4)
    << ",\n  \"failed_checks\": [";
  for (std::size_t i = 0; i < r.failed.size(); ++i) j << (i ? ", " : "") << json_string(r.failed[i]);
  j << "],\n  \"waived\": " << (r.waived.empty() ? "null" : "{\"metric\": " + json_string(r.waived) + ", \"reason\": " + json_string(r.waive_reason) + "}")
    << ",\n  \"duration_s\": " << num(r.duration_s, 2) << ",\n  \"route_completion\": " << num(r.route_completion, 4)
    << ",\n  \"multipliers\": {\"no_ego_at_fault_collisions\": " << num(r.no_at_fault_collisions, 2)
    << ", \"drivable_area_compliance\": " << num(r.drivable_area_compliance, 0) << ", \"driving_direction_compliance\": "
    << num(r.driving_direction_compliance, 1) << ", \"ego_is_making_progress\": " << num(r.making_progress, 0)
    << ", \"no_red_light_violation\": " << num(r.no_red_light_violation, 0) << "},\n  \"weighted\": {\"ego_progress\": "
    << num(r.progress, 4) << ", \"time_to_collision_within_bound\": " << num(r.ttc, 0) << ", \"speed_limit_compliance\": "
    << num(r.speed_limit_compliance, 4) << ", \"ego_is_comfortable\": " << num(r.comfort, 0)
    << "},\n  \"measures\": {\"ego_progress_m\": " << num(r.ego_progress_m, 3) << ", \"reference_progress_m\": "
    << num(r.reference_progress_m, 3) << ", \"route_length_m\": " << num(r.route_length_m, 3)
    << ", \"max_outside_drivable_m\": " << num(r.max_outside_m, 3) << ", \"max_wrong_way_m\": " << num(r.max_wrong_way_m, 3)
    << ", \"min_ttc_s\": " << num(r.min_ttc_s, 2) << ", \"overspeed_integral\": " << num(r.overspeed_integral, 4)
    << ", \"lon_accel_max\": " << num(r.lon_accel_max, 4) << ", \"lon_accel_min\": " << num(r.lon_accel_min, 4)
    << ", \"lat_accel_max\": " << num(r.lat_accel_max, 4) << ", \"lon_jerk_max\": " << num(r.lon_jerk_max, 4)
    << ", \"jerk_max\": " << num(r.jerk_max, 4) << ", \"yaw_rate_max\": " << num(r.yaw_rate_max, 4)
    << ", \"yaw_accel_max\": " << num(r.yaw_accel_max, 4) << ", \"red_light_violations\": " << r.red_light_violations
    << ", \"collisions\": " << r.collisions << ", \"at_fault_collisions\": " << r.at_fault_collisions
    << ", \"tracking_error_mean_m\": " << num(truth.mean, 3) << ", \"tracking_error_max_m\": " << num(truth.max, 3)
    << ", \"tracking_error_rms_m\": " << num(truth.rms, 3) << ", \"control_error_rms_m\": " << num(ctrl.capped_rms, 3)
    << ", \"control_error_max_m\": " << num(ctrl.capped_max, 3) << ", \"control_error_speed_cap_mps\": " << num(tracking_speed_cap_, 2)
    << "},\n  \"commonroad\": " << (r.goal_region_given ? std::string("{\"goal_reached\": ") + (r.goal_reached ? "true" : "false") +
                                                            ", \"reached_at_s\": " + num(r.goal_reached_t, 2) + "}"
                                                      : std::string("null"))
    << ",\n  \"perception\": " << perception_json << ",\n  \"prediction\": " << prediction_json << ",\n  \"stack_events\": [";
  for (std::size_t i = 0; i < stack_events_.size(); ++i) {
    const auto& e = stack_events_[i];
    j << (i ? ", " : "") << "{\"t\": " << num(e.t, 2) << ", \"component\": " << json_string(e.component)
      << ", \"level\": " << json_string(e.level) << ", \"message\": " << json_string(e.message) << "}";
  }
  j << "],\n  \"missions\": [";  // every mission status, in order
  for (std::size_t i = 0; i < mission_answers_.size(); ++i) {
    const auto& m = mission_answers_[i];
    j << (i ? ", " : "") << "{\"t\": " << num(m.t, 2) << ", \"mission_id\": " << json_string(m.id)
      << ", \"state\": " << json_string(m.state) << ", \"reason\": " << json_string(m.reason)
      << ", \"goals_total\": " << m.goals_total << "}";
  }
  j << "],\n  \"trips\": [";  // mission/trip: the trip recorder's hook
  for (std::size_t i = 0; i < trips_.size(); ++i) {
    const auto& m = trips_[i];
    j << (i ? ", " : "") << "{\"t\": " << num(m.t, 2) << ", \"mission_id\": " << json_string(m.id)
      << ", \"kind\": " << json_string(m.state) << ", \"reason\": " << json_string(m.reason) << "}";
  }
  j << "],\n  \"maneuver\": {\"max_extension_left\": " << num(max_extension_[0], 2) << ", \"max_extension_right\": "
    << num(max_extension_[1], 2) << ", \"first_extension_left\": " << num(first_extension_[0], 2)
    << ", \"first_extension_right\": " << num(first_extension_[1], 2) << ", \"episodes_dropped\": " << trait_episodes_dropped_ << ", \"episodes\": [";
  static const char* const kQuantity[] = {"extend_left", "extend_right", "speed", "stop"};
  for (std::size_t i = 0; i < trait_episodes_.size(); ++i) {
    const auto& e = trait_episodes_[i];
    j << (i ? ", " : "") << "{\"trait\": " << json_string(e.trait) << ", \"quantity\": \"" << kQuantity[e.quantity & 3]
      << "\", \"from\": " << num(e.from, 2) << ", \"to\": " << num(e.to, 2) << ", \"min\": " << num(e.min, 2)
      << ", \"max\": " << num(e.max, 2) << ", \"weight\": " << num(e.weight, 2) << "}";
  }
  j << "]}";
  j << ",\n  \"speed_samples\": [";  // [t, v] every 0.2 s: the run's speed over time, for tests and plots
  double next_t = -1;
  bool first = true;
  for (const auto& f : frames_) {
    if (f.t + 1e-9 < next_t) continue;
    next_t = f.t + 0.2;
    j << (first ? "" : ", ") << "[" << num(f.t, 2) << ", " << num(f.v, 3) << "]";
    first = false;
  }
  j << "]"
    << ",\n  \"infractions\": [";
  for (std::size_t i = 0; i < r.infractions.size(); ++i) {
    const auto& f = r.infractions[i];
    j << (i ? "," : "") << "\n    {\"t\": " << num(f.t, 2) << ", \"kind\": " << json_string(f.kind) << ", \"detail\": "
      << json_string(f.detail) << ", \"x\": " << num(f.x, 2) << ", \"y\": " << num(f.y, 2) << "}";
  }
  j << "\n  ]\n}\n";
  // The report: a top-down map with the driven path, actors and infractions, and plots.
  // Actor paths from the frames (id -> points).
  std::map<std::uint64_t, std::vector<Point2>> actor_paths;
  std::map<std::uint64_t, judge::Box> first_boxes;
  for (const auto& f : frames_)
    for (const auto& t : f.tracks) {
      auto& path = actor_paths[t.id];
      if (path.empty()) first_boxes[t.id] = judge::box(t.x, t.y, t.yaw, t.length, t.width);
      path.push_back({t.x, t.y});
    }
  double minx = INFINITY, miny = INFINITY, maxx = -INFINITY, maxy = -INFINITY;
  auto grow = [&](double x, double y) { minx = std::min(minx, x), maxx = std::max(maxx, x), miny = std::min(miny, y), maxy = std::max(maxy, y); };
  for (const auto& f : frames_) grow(f.x, f.y);
  for (const auto& [id, p] : actor_paths)
    for (const auto& q : p) grow(q.x, q.y);
  for (const auto& p : r.route_line) grow(p.x, p.y);
  if (!std::isfinite(minx)) minx = miny = 0, maxx = maxy = 1;
  minx -= 25, miny -= 25, maxx += 25, maxy += 25;
  const double W = 900, scale = W / std::max(1.0, std::max(maxx - minx, maxy - miny)), H = (maxy - miny) * scale;
  auto px = [&](double x) { return num((x - minx) * scale, 1); };
  auto py = [&](double y) { return num((maxy - y) * scale, 1); };
  std::ofstream h(fs::path(report_dir_) / "report.html");
  h << "<!DOCTYPE html><html><head><meta charset='utf-8'><title>" << html(scenario_.name) << " / " << html(vehicle_.name)
    << "</title><style>body{font-family:sans-serif;margin:20px;background:#fafafa}table{border-collapse:collapse}td,th{padding:3px 10px;"
       "border-bottom:1px solid #ddd;text-align:left}.pass{color:#1a7f37}.fail{color:#c62828}</style></head><body>\n<h1>"
    << html(scenario_.name) << " &mdash; " << html(vehicle_.name) << " <span class='" << (r.passed ? "pass'>PASSED" : "fail'>FAILED")
    << "</span></h1>\n<p>" << html(scenario_.description) << "</p>\n<p>score <b>" << num(r.score, 3) << "</b> (minimum "
    << num(scenario_.min_score, 2) << "), route completion " << num(100 * r.route_completion, 1) << " %, " << num(r.duration_s, 1)
    << " s simulated</p>\n";
  if (!r.failed.empty()) {
    h << "<p class='fail'>failed: ";
    for (std::size_t i = 0; i < r.failed.size(); ++i) h << (i ? "; " : "") << html(r.failed[i]);
    h << "</p>\n";
  }
  if (!r.waived.empty()) h << "<p>waived: <b>" << html(r.waived) << "</b> &mdash; " << html(r.waive_reason) << "</p>\n";
  h << "<table><tr><th>metric</th><th>value</th></tr>";
  auto row = [&](const std::string& k, const std::string& v) { h << "<tr><td>" << k << "</td><td>" << v << "</td></tr>"; };
  row("no at-fault collisions (multiplier)", num(r.no_at_fault_collisions, 2) + " (" + std::to_string(r.at_fault_collisions) + " at fault of " +
                                                  std::to_string(r.collisions) + ")");
  row("drivable area (max corner outside, 0.3 m bound)", num(r.max_outside_m, 2) + " m");
  row("driving direction (worst backing within 1 s)", num(r.max_wrong_way_m, 2) + " m &rarr; " + num(r.driving_direction_compliance, 1));
  row("making progress (ratio &ge; 0.2)", r.making_progress ? "yes" : "NO");
  row("red-light violations", std::to_string(r.red_light_violations));
  row("ego progress / reference", num(r.ego_progress_m, 1) + " m / " + num(r.reference_progress_m, 1) + " m = " + num(r.progress, 3));
  row("time to collision (min, bound &gt; 0.95 s)", std::isfinite(r.min_ttc_s) ? num(r.min_ttc_s, 2) + " s" : "none");
  row("speed-limit compliance", num(r.speed_limit_compliance, 3));
  row("comfort", r.comfort ? "within nuPlan bounds" : "OUTSIDE nuPlan bounds");
  row("longitudinal acceleration", num(r.lon_accel_min, 2) + " .. " + num(r.lon_accel_max, 2) + " m/s&sup2;");
  row("lateral acceleration / longitudinal jerk / jerk", num(r.lat_accel_max, 2) + " m/s&sup2; / " + num(r.lon_jerk_max, 2) +
                                                           " / " + num(r.jerk_max, 2) + " m/s&sup3;");
  row("yaw rate / yaw acceleration", num(r.yaw_rate_max, 3) + " rad/s / " + num(r.yaw_accel_max, 3) + " rad/s&sup2;");
  if (r.goal_region_given)
    row("CommonRoad goal region", r.goal_reached ? "reached at " + num(r.goal_reached_t, 1) + " s" : "NOT reached");
  row("tracking error mean / RMS / max (true pose)", num(truth.mean, 3) + " / " + num(truth.rms, 3) + " / " + num(truth.max, 3) + " m");
  row("controller's error RMS / max (own pose, up to " + num(tracking_speed_cap_ * 3.6, 0) + " km/h)",
      num(ctrl.capped_rms, 3) + " / " + num(ctrl.capped_max, 3) + " m");
  if (pr.evaluated) {
    row("perception: OSPA mean / max (c = " + num(perception_params_.ospa_c, 0) + " m, moving actors)", num(pr.ospa_mean, 2) + " / " + num(pr.ospa_max, 2) + " m");
    row("perception: id switches / lost tracks / never matched", std::to_string(pr.id_switches) + " / " + std::to_string(pr.lost_tracks) +
                                                                  " / " + std::to_string(pr.never_matched) + " of " + std::to_string(pr.moving_actors));
    row("perception: latency mean / max", num(pr.latency_mean_s, 2) + " / " + num(pr.latency_max_s, 2) + " s");
    row("perception: standing actors in the costmap", num(100 * pr.standing_covered, 1) + " %");
  }
  h << "</table>\n<h2>Top-down</h2>\n<svg xmlns='http://www.w3.org/2000/svg' width='" << num(W, 0) << "' height='" << num(H, 0)
    << "' style='background:#eef0e6'>\n";
  if (map_) {
    for (const auto& l : map_->lanelets) {
      const auto ring = map_->polygon(l.left, l.right);
      h << "<polygon points='";
      for (const auto& p : ring) h << px(p.x) << "," << py(p.y) << " ";
      h << "' style='fill:" << (l.subtype == "crosswalk" ? "#ddd" : "#9aa0a6") << ";stroke:#777;stroke-width:0.5'/>\n";
    }
    for (const auto& a : map_->areas) {
      if (a.outer_polygon.size() < 3) continue;
      h << "<polygon points='";
      for (const auto& p : a.outer_polygon) h << px(p.x) << "," << py(p.y) << " ";
      h << "' style='fill:" << (a.subtype == "parking" ? "#b8bcc0" : "#8d6e63") << ";stroke:#555;stroke-width:0.5'/>\n";
    }
  }
  auto polyline = [&](const std::vector<Point2>& pts, const std::string& style) {
    h << "<polyline points='";
    for (const auto& p : pts) h << px(p.x) << "," << py(p.y) << " ";
    h << "' style='fill:none;" << style << "'/>\n";
  };
  polyline(r.route_line, "stroke:#2e8b57;stroke-width:6;stroke-opacity:0.35");
  for (const auto& [id, p] : actor_paths) polyline(p, "stroke:#e07b00;stroke-width:2");
  for (const auto& [id, a] : first_boxes) {  // where each actor started
    h << "<polygon points='";
    for (const auto& c : a) h << px(c.x) << "," << py(c.y) << " ";
    h << "' style='fill:#e07b00;fill-opacity:0.6;stroke:#a05000'/>\n";
  }
  // What perception reported: each object as a dot per frame (purple).
  for (const auto& smp : perception_)
    for (const auto& o : smp.seen)
      h << "<circle cx='" << px(o.x) << "' cy='" << py(o.y) << "' r='1.5' style='fill:#8e24aa;fill-opacity:0.5'/>\n";
  std::vector<Point2> ego;
  for (const auto& f : frames_) ego.push_back({f.x, f.y});
  polyline(ego, "stroke:#1f5fd1;stroke-width:2.5");
  for (const auto& f : r.infractions)
    h << "<circle cx='" << px(f.x) << "' cy='" << py(f.y) << "' r='7' style='fill:none;stroke:#d00;stroke-width:2.5'><title>"
      << num(f.t, 1) << " s " << html(f.kind) << ": " << html(f.detail) << "</title></circle>\n";
  h << "</svg>\n<p>blue: ego, orange: actors, green: route, purple: reported objects, red circles: infractions</p>\n";
  if (last_costmap_ && last_costmap_->valid() && last_costmap_->width <= 4000 && last_costmap_->height <= 4000) {
    // The last costmap: free light, inflation shaded, lethal black, unknown grey (rows run-length coded).
    const auto& g = *last_costmap_;
    const double cs = std::max(1.0, 600.0 / g.width);
    h << "<h2>Costmap at the end (" << g.width << " x " << g.height << " cells of " << num(g.resolution, 2)
      << " m)</h2>\n<svg xmlns='http://www.w3.org/2000/svg' width='" << num(g.width * cs, 0) << "' height='" << num(g.height * cs, 0)
      << "' style='background:#9e9e9e'>\n";
    const auto colour = [](std::uint8_t c) -> const char* {
      if (c == msgs::OccupancyGrid::kUnknown) return nullptr;
      if (c == msgs::OccupancyGrid::kLethal) return "#000";
      if (c == msgs::OccupancyGrid::kInscribed) return "#c62828";
      if (c > 0) return "#ef9a9a";
      return "#fff";
    };
    for (std::uint32_t y = 0; y < g.height; ++y)
      for (std::uint32_t x = 0; x < g.width;) {
        const std::uint8_t c = g.cells[static_cast<std::size_t>(y) * g.width + x];
        std::uint32_t e = x + 1;
        while (e < g.width && colour(g.cells[static_cast<std::size_t>(y) * g.width + e]) == colour(c)) ++e;
        if (const char* col = colour(c))
          h << "<rect x='" << num(x * cs, 1) << "' y='" << num((g.height - 1 - y) * cs, 1) << "' width='" << num((e - x) * cs, 1)
            << "' height='" << num(cs, 1) << "' fill='" << col << "'/>";
        x = e;
      }
    h << "\n</svg>\n<p>white: seen free, pink/red: inflation, black: lethal, grey: unknown (never seen or behind an obstacle)</p>\n";
  }
  h << "<h2>Over time</h2>\n";
  auto plot = [&](const std::string& title, const std::string& unit, auto get) {
    const double pw = 900, ph = 140;
    double lo = INFINITY, hi = -INFINITY;
    for (std::size_t i = 0; i < frames_.size(); ++i) {
      const double v = get(i);
      if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
    }
    if (!std::isfinite(lo)) lo = 0, hi = 1;
    if (hi - lo < 1e-6) hi = lo + 1;
    const double t0 = frames_.empty() ? 0 : frames_.front().t, t1 = frames_.empty() ? 1 : std::max(t0 + 1e-6, frames_.back().t);
    h << "<h3>" << title << " [" << unit << "] (" << num(lo, 2) << " .. " << num(hi, 2) << ")</h3><svg xmlns='http://www.w3.org/2000/svg' width='"
      << pw << "' height='" << ph << "' style='background:#fff;border:1px solid #ccc'><polyline points='";
    for (std::size_t i = 0; i < frames_.size(); ++i) {
      const double v = get(i);
      if (!std::isfinite(v)) continue;
      h << num((frames_[i].t - t0) / (t1 - t0) * pw, 1) << "," << num(ph - 5 - (v - lo) / (hi - lo) * (ph - 10), 1) << " ";
    }
    h << "' style='fill:none;stroke:#1f5fd1;stroke-width:1.5'/></svg>\n";
  };
  auto at = [](const std::vector<double>& v, std::size_t i) { return i < v.size() ? v[i] : NAN; };
  plot("speed", "m/s", [&](std::size_t i) { return frames_[i].v; });
  plot("longitudinal acceleration (Savitzky-Golay 8, 2)", "m/s²", [&](std::size_t i) { return at(r.lon_accel, i); });
  plot("longitudinal jerk (Savitzky-Golay 15, 2)", "m/s³", [&](std::size_t i) { return at(r.lon_jerk, i); });
  plot("lateral error to the guarded trajectory", "m", [&](std::size_t i) { return at(lat_error_, i); });
  plot("controller's error (its own pose estimate to the guarded trajectory)", "m", [&](std::size_t i) { return at(ctrl_error_, i); });
  if (pe.evaluated) {
    h << "<h2>Prediction</h2><p>Every 0.5 s, each predicted object matched to the nearest moving actor (within "
      << num(prediction_params_.gate, 1) << " m) and its most probable hypothesis compared with where the actor went; "
         "minFDE over all hypotheses; a miss: FDE above " << num(prediction_params_.miss_m, 1) << " m; turning: the actor's "
         "heading changed by more than " << num(prediction_params_.turn_rad, 2) << " rad within the horizon.</p>"
         "<table><tr><th></th><th>samples</th><th>ADE [m]</th><th>FDE [m]</th><th>minFDE [m]</th><th>miss rate</th></tr>";
    const auto row = [&](const char* name, const judge::HorizonStats& s) {
      if (s.n == 0) {
        h << "<tr><td>" << name << "</td><td>0</td><td>-</td><td>-</td><td>-</td><td>-</td></tr>";
        return;
      }
      h << "<tr><td>" << name << "</td><td>" << s.n << "</td><td>" << num(s.ade, 2) << "</td><td>" << num(s.fde, 2) << "</td><td>"
        << num(s.min_fde, 2) << "</td><td>" << num(s.miss, 3) << "</td></tr>";
    };
    row("3 s", pe.all3);
    row("5 s", pe.all5);
    row("turning, 3 s", pe.turning3);
    row("turning, 5 s", pe.turning5);
    h << "</table>";
  }
  h << "<h2>Infractions</h2><table><tr><th>t [s]</th><th>kind</th><th>detail</th></tr>";
  for (const auto& f : r.infractions)
    h << "<tr><td>" << num(f.t, 1) << "</td><td>" << html(f.kind) << "</td><td>" << html(f.detail) << "</td></tr>";
  h << "</table>\n<h2>Stack events</h2><p>Each change of a component's status level (and of its message while not OK), "
       "from diagnostics/summary: guards triggering and releasing, faults.</p><table><tr><th>t [s]</th><th>component</th>"
       "<th>level</th><th>message</th></tr>";
  for (const auto& e : stack_events_)
    h << "<tr><td>" << num(e.t, 1) << "</td><td>" << html(e.component) << "</td><td>" << html(e.level) << "</td><td>"
      << html(e.message) << "</td></tr>";
  h << "</table>";
  if (stack_events_dropped_) h << "<p>" << stack_events_dropped_ << " more not shown.</p>";
  h << "<h2>Missions</h2><p>Every mission status the stack published (mission/status).</p><table><tr><th>t [s]</th>"
       "<th>mission</th><th>state</th><th>reason</th></tr>";
  for (const auto& m : mission_answers_)
    h << "<tr><td>" << num(m.t, 1) << "</td><td>" << html(m.id) << "</td><td>" << html(m.state) << "</td><td>" << html(m.reason)
      << "</td></tr>";
  h << "</table>";
  h << "<h2>Maneuver traits</h2><p>The traits' votes (maneuver/votes, docs/maneuver.md) over time: one row per trait, "
       "quantity and sign while it votes without a break, with its last interval [min, max] and weight. Largest extension: "
       "left " << num(max_extension_[0], 2) << " m, right " << num(max_extension_[1], 2) << " m.</p><table><tr><th>trait</th>"
       "<th>quantity</th><th>from [s]</th><th>to [s]</th><th>interval</th><th>weight</th></tr>";
  static const char* const kQuantityName[] = {"extend left [m]", "extend right [m]", "speed [m/s]", "stop [m ahead]"};
  for (const auto& e : trait_episodes_)
    h << "<tr><td>" << html(e.trait) << "</td><td>" << kQuantityName[e.quantity & 3] << "</td><td>" << num(e.from, 1) << "</td><td>"
      << num(e.to, 1) << "</td><td>[" << num(e.min, 2) << ", " << num(e.max, 2) << "]</td><td>" << num(e.weight, 1) << "</td></tr>";
  h << "</table>";
  if (trait_episodes_dropped_) h << "<p>" << trait_episodes_dropped_ << " more not shown.</p>";
  h << "</body></html>\n";
}

}  // namespace onestack::sim
