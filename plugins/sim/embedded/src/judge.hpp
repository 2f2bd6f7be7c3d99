#pragma once
// The judge: records the run and scores it the way nuPlan scores closed-loop driving
// (judge_metrics.hpp; docs/judge.md), then writes result.json and report.html.
#include <memory>
#include <string>
#include <vector>

#include "judge_metrics.hpp"
#include "perception_eval.hpp"
#include "prediction_eval.hpp"
#include "raycast.hpp"
#include "sim_common.hpp"
#include "onestack/msgs/curvepoints.hpp"
#include "onestack/msgs/sensors.hpp"

namespace onestack::sim {

class Judge final : public rt::Component {
 public:
  static rt::ParamSchema schema();
  void configure(rt::Context& ctx) override;
  void start() override;
  void step() override;
  void stop() override;

 private:
  void write_reports(const judge::Result& r) const;
  void sample_perception(const msgs::Pose& ego, const msgs::ObjectList* truth);

  rt::Context* ctx_ = nullptr;
  scenario::Scenario scenario_;
  vehicles::VehicleDescription vehicle_;
  judge::PassBounds bounds_;
  std::string report_dir_;
  double rate_ = 10;
  rt::Time next_sample_{0};
  judge::GoalCheck goal_;
  rt::Reader<msgs::Pose>* truth_in_ = nullptr;
  rt::Reader<msgs::VehicleState>* state_in_ = nullptr;
  rt::Reader<msgs::ObjectList>* objects_in_ = nullptr;
  rt::Reader<map::LaneletMap>* map_in_ = nullptr;
  rt::Reader<msgs::Curvepoints>* traj_in_ = nullptr;
  std::shared_ptr<const map::LaneletMap> map_;
  std::unique_ptr<judge::JudgeMap> judge_map_;
  std::vector<judge::Frame> frames_;
  std::vector<double> lat_error_;   // true pose to the guarded trajectory, per frame (NaN: none)
  std::vector<double> ctrl_error_;  // the stack's own pose estimate to it: the controller's error
  rt::Reader<msgs::Pose>* estimate_in_ = nullptr;
  double tracking_speed_cap_ = 13.89;
  // perception against the ground truth (when a perception stage publishes)
  rt::Reader<msgs::ObjectList>* perceived_in_ = nullptr;
  rt::Reader<msgs::OccupancyGrid>* costmap_in_ = nullptr;
  judge::PerceptionParams perception_params_;
  std::vector<judge::PerceptionSample> perception_;
  std::shared_ptr<const msgs::OccupancyGrid> last_costmap_;
  std::vector<Obstacle> static_obstacles_;
  bool static_built_ = false;
  // The stack's own account: each change of a component's status level (and of its message
  // while not OK) from diagnostics/summary, e.g. a guard triggered or a planner in ERROR.
  struct StackEvent {
    double t;
    std::string component, level, message;
  };
  static constexpr std::size_t kMaxStackEvents = 400;
  void sample_diagnostics();
  rt::Reader<rt::DiagnosticSummary>* diagnostics_in_ = nullptr;
  rt::Time last_diagnostics_{-1};
  std::vector<std::pair<std::string, std::pair<rt::Level, std::string>>> last_status_;
  std::vector<StackEvent> stack_events_;
  std::size_t stack_events_dropped_ = 0;
  // Every mission status the stack published, and the scenario's ego.missions checked
  // against them (mission_failures: the statuses for the request's id within 2 s of it).
  struct MissionAnswer {
    double t;
    std::string id, state, reason;
    std::uint32_t goals_total = 0;
  };
  static constexpr std::size_t kMaxMissionAnswers = 4000;
  rt::Reader<msgs::MissionStatus>* mission_in_ = nullptr;
  std::vector<MissionAnswer> mission_answers_;
  rt::Reader<msgs::TripEvent>* trip_in_ = nullptr;
  std::vector<MissionAnswer> trips_;  // mission/trip: state "start" or "stop", reason
  std::vector<std::string> mission_failures() const;
  // The maneuver traits' votes (maneuver/votes) as episodes: one per trait and quantity
  // while it votes in consecutive decisions, with its last interval and weight.
  struct TraitEpisode {
    std::string trait;
    int quantity = 0;
    double from = 0, to = 0, min = 0, max = 0, weight = 0;
  };
  static constexpr std::size_t kMaxTraitEpisodes = 2000;
  void sample_votes();
  rt::Reader<msgs::ManeuverVotes>* votes_in_ = nullptr;
  rt::Time last_votes_{-1};
  std::vector<TraitEpisode> trait_episodes_;
  std::vector<std::size_t> open_episodes_;  // those that voted in the last decision
  std::size_t trait_episodes_dropped_ = 0;
  double max_extension_[2] = {0, 0};          // the largest resolved extension per side (left, right)
  double first_extension_[2] = {-1, -1};      // when each side's resolved extension was first above 0
  // Prediction against the truth (prediction_eval.hpp): the actors' tracks at the judge's
  // rate, and every 0.5 s the predicted objects matched to them.
  void sample_prediction(double t, const msgs::ObjectList* truth);
  rt::Reader<msgs::ObjectList>* predicted_in_ = nullptr;
  std::map<std::uint64_t, std::vector<judge::TruthPoint>> truth_tracks_;
  std::vector<judge::PredictionSample> prediction_samples_;
  static constexpr std::size_t kMaxPredictionSamples = 20000;
  double next_prediction_sample_ = 0;
  judge::PredictionParams prediction_params_;
};

}  // namespace onestack::sim
