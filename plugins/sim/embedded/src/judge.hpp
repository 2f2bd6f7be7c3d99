#pragma once
// The judge: scores a closed-loop run the way nuPlan scores closed-loop driving.
#include <array>
#include <string>
#include <vector>

#include "sim_common.hpp"
#include "onestack/map/routing_graph.hpp"
#include "onestack/msgs/curvepoints.hpp"
#include "onestack/msgs/planning.hpp"
#include "onestack/msgs/sensors.hpp"
#include "onestack/msgs/v2x.hpp"

namespace onestack::sim {

class Judge final : public rt::Component {
 public:
  static rt::ParamSchema schema();
  void configure(rt::Context& ctx) override;
  void start() override;
  void step() override;
  void stop() override;

  struct Sample {
    double t, x, y, yaw, v, a, yaw_rate, lat_error;
  };
  struct Infraction {
    double t, x, y;
    std::string kind, detail;
  };

 private:
  void evaluate(const Sample& s, const msgs::Pose& pose);
  void write_reports() const;

  rt::Context* ctx_ = nullptr;
  scenario::Scenario scenario_;
  vehicles::VehicleDescription vehicle_;
  std::string report_dir_;
  double rate_ = 10;
  rt::Reader<msgs::Pose>* truth_in_ = nullptr;
  rt::Reader<msgs::VehicleState>* state_in_ = nullptr;
  rt::Reader<msgs::ObjectList>* objects_in_ = nullptr;
  rt::Reader<map::LaneletMap>* map_in_ = nullptr;
  rt::Reader<msgs::Route>* route_in_ = nullptr;
  rt::Reader<msgs::V2xSpat>* spat_in_ = nullptr;
  rt::Reader<msgs::Curvepoints>* traj_in_ = nullptr;
  std::shared_ptr<const map::LaneletMap> map_;
  std::unique_ptr<map::RoutingGraph> graph_;
  std::vector<std::vector<msgs::Point2>> drivable_;  // lanelet and area polygons
  std::vector<msgs::Point2> route_line_;
  double route_length_ = 0;
  std::vector<Sample> samples_;
  std::vector<Infraction> infractions_;
  std::vector<std::vector<msgs::Point2>> actor_paths_;
  std::vector<std::array<msgs::Point2, 4>> first_boxes_;
  static std::array<msgs::Point2, 4> box(double x, double y, double yaw, double l, double w);
  struct StopLine {
    std::int64_t id;
    msgs::Point2 a, b;
  };
  std::vector<StopLine> stop_lines_;
  double max_outside_ = 0, wrong_way_ = 0, max_wrong_way_window_ = 0, overspeed_integral_ = 0, progress_s_ = 0;
  double min_ttc_ = INFINITY;
  bool collided_ = false, at_fault_ = false, ttc_violated_ = false;
  int red_lights_ = 0;
  std::vector<std::uint64_t> collided_with_;
  std::vector<std::pair<double, double>> wrong_way_log_;  // (t, distance)
  msgs::Point2 prev_front_{NAN, NAN};
};

}  // namespace onestack::sim
