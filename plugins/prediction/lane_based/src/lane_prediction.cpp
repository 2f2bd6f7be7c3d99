// The lane-based prediction stage (docs/prediction.md): LanePredictor behind the
// prediction stage's interface; the map is read from the latched map topic.
#include "lane_predictor.hpp"
#include "onestack/stages/prediction_stage.hpp"

namespace onestack::plugins::lane_prediction {
namespace rt = onestack::runtime;

class LanePrediction final : public stages::PredictionStage {
 public:
  static constexpr bool kReportsOwnStatus = true;
  static rt::ParamSchema schema() {
    rt::ParamSchema s;
    const Params d;
    s.add_string("rules", "de", "traffic rules of the map (speed limits, driving direction)", {"de", "gb", "jp"})
        .add_double("horizon", d.horizon, "s", "prediction horizon", 0.5, 15)
        .add_double("step", d.step, "s", "time between predicted points", 0.05, 5)
        .add_int("max_hypotheses", static_cast<std::int64_t>(d.max_hypotheses), "", "routes kept per vehicle", 1, 16)
        .add_double("match_distance", d.match_distance, "m", "object to a lanelet's centre line, at most", 0.1, 10)
        .add_double("match_heading", d.match_heading, "rad", "object to a lanelet's heading, at most", 0.05, 3.14)
        .add_double("min_probability", d.min_probability, "", "hypotheses below are dropped", 0, 0.5)
        .add_double("sigma_offset", d.sigma_offset, "m", "likelihood width of the lateral offset to a route", 0.05, 10)
        .add_double("sigma_heading", d.sigma_heading, "rad", "likelihood width of the heading error", 0.01, 3)
        .add_double("sigma_yaw_rate", d.sigma_yaw_rate, "rad/s", "likelihood width of the yaw rate against the route's", 0.01, 3)
        .add_double("preview", d.preview, "s", "the route's heading change over this gives its yaw rate", 0.2, 5)
        .add_double("turn_prior", d.turn_prior, "rad", "a route's prior: exp(-|net heading change| / turn_prior)", 0.05, 100)
        .add_double("standing_speed", d.standing_speed, "m/s", "slower vehicles are predicted standing", 0, 5)
        .add_double("braking_memory", d.braking_memory, "s", "a vehicle seen braking keeps braking this long", 0, 10)
        .add_double("idm_time_gap", d.idm_time_gap, "s", "IDM time gap T", 0.1, 5)
        .add_double("idm_accel", d.idm_accel, "m/s^2", "IDM maximum acceleration a", 0.1, 5)
        .add_double("idm_decel", d.idm_decel, "m/s^2", "IDM comfortable deceleration b", 0.1, 10)
        .add_double("idm_jam", d.idm_jam, "m", "IDM jam distance s0", 0, 20)
        .add_double("max_decel", d.max_decel, "m/s^2", "IDM deceleration bound", 1, 15)
        .add_double("lat_accel", d.lat_accel, "m/s^2", "curve speed: sqrt(lat_accel / |curvature|)", 0.5, 10)
        .add_double("leader_lateral", d.leader_lateral, "m", "an object this close to a route ahead leads on it", 0.1, 5)
        .add_double("stanley_k", d.stanley_k, "", "Stanley gain k", 0.05, 10)
        .add_double("stanley_soft", d.stanley_soft, "m/s", "Stanley softening speed", 0.1, 10)
        .add_double("crosswalk_distance", d.crosswalk_distance, "m", "a pedestrian this close to a crosswalk may cross it", 0, 20)
        .add_double("walk_speed", d.walk_speed, "m/s", "crossing speed of a standing or slow pedestrian", 0.1, 5)
        .add_double("track_timeout", d.track_timeout, "s", "an object unseen this long starts a new filter", 0.1, 10)
        .add_int("reserve_objects", 128, "", "objects kept ready with room for their predictions", 0, 100000);
    return s;
  }

  void configure(rt::Context& ctx) override {
    ctx_ = &ctx;
    const auto& q = ctx.params();
    Params p;
    p.horizon = q.get_double("horizon");
    p.step = q.get_double("step");
    p.max_hypotheses = static_cast<std::size_t>(q.get_int("max_hypotheses"));
    p.match_distance = q.get_double("match_distance");
    p.match_heading = q.get_double("match_heading");
    p.min_probability = q.get_double("min_probability");
    p.sigma_offset = q.get_double("sigma_offset");
    p.sigma_heading = q.get_double("sigma_heading");
    p.sigma_yaw_rate = q.get_double("sigma_yaw_rate");
    p.preview = q.get_double("preview");
    p.turn_prior = q.get_double("turn_prior");
    p.standing_speed = q.get_double("standing_speed");
    p.braking_memory = q.get_double("braking_memory");
    p.idm_time_gap = q.get_double("idm_time_gap");
    p.idm_accel = q.get_double("idm_accel");
    p.idm_decel = q.get_double("idm_decel");
    p.idm_jam = q.get_double("idm_jam");
    p.max_decel = q.get_double("max_decel");
    p.lat_accel = q.get_double("lat_accel");
    p.leader_lateral = q.get_double("leader_lateral");
    p.stanley_k = q.get_double("stanley_k");
    p.stanley_soft = q.get_double("stanley_soft");
    p.crosswalk_distance = q.get_double("crosswalk_distance");
    p.walk_speed = q.get_double("walk_speed");
    p.track_timeout = q.get_double("track_timeout");
    if (p.step > p.horizon) throw std::invalid_argument("step: longer than the horizon");
    p.dt = std::min(0.1, p.step);
    rules_ = q.get_string("rules");
    predictor_.emplace(p);
    map_in_ = ctx.reader<map::LaneletMap>(topics::kMap);
    reserve(static_cast<std::size_t>(q.get_int("reserve_objects")), static_cast<std::size_t>(p.horizon / p.step + 1e-9) + 2);
  }

  void predict(const stages::PredictionInputs& in, msgs::ObjectList& out) override {
    if (!map_) {
      map_ = map_in_->latest();
      if (map_) predictor_->set_map(map_.get(), rules_);
    }
    predictor_->predict(*in.objects, rt::to_seconds(in.objects->stamp), hypotheses_);
    std::size_t skipped = 0, on_lanes = 0;
    for (std::size_t i = 0; i < in.objects->objects.size(); ++i) {
      const auto& hs = hypotheses_[i];
      if (hs.empty()) {
        ++skipped;
        continue;
      }
      msgs::Object& p = append(out);
      msgs::assign_state(p, in.objects->objects[i]);
      p.predictions.resize(hs.size());
      for (std::size_t k = 0; k < hs.size(); ++k) {
        p.predictions[k].probability = hs[k].probability;
        p.predictions[k].points.assign(hs[k].points.begin(), hs[k].points.end());
      }
      if (std::string_view(hs.front().model) == "lane") ++on_lanes;
    }
    if (!map_) ctx_->status().warn("no map yet: every object predicted at constant velocity");
    else if (skipped) ctx_->status().warn(std::to_string(skipped) + " object(s) with a non-finite position left out");
    else ctx_->status().ok(std::to_string(on_lanes) + " of " + std::to_string(in.objects->objects.size()) + " objects on lane routes");
  }

 private:
  rt::Context* ctx_ = nullptr;
  std::string rules_;
  std::optional<LanePredictor> predictor_;
  rt::Reader<map::LaneletMap>* map_in_ = nullptr;
  std::shared_ptr<const map::LaneletMap> map_;
  std::vector<std::vector<Hypothesis>> hypotheses_;
};

}  // namespace onestack::plugins::lane_prediction

ONESTACK_PLUGIN("lane_prediction", ONESTACK_STAGE(onestack::plugins::lane_prediction::LanePrediction, "lane_prediction",
                                                   "lane-based prediction: route hypotheses with IDM and Stanley, EKF state"))
