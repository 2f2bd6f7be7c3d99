#pragma once
// Map-based prediction (paper Sec. II-C4; docs/prediction.md): each vehicle matched to
// lanelets, one hypothesis per route it can take within the horizon (successors: straight,
// turns), each followed with IDM along the route and a Stanley-style lateral law, its
// probability from how well the object's offset, heading and yaw rate fit the route. The
// object's state is filtered per id by an EKF (position, heading, speed, yaw rate,
// acceleration). Objects off the map fall back to constant velocity / acceleration;
// pedestrians near a crosswalk get a crossing hypothesis beside constant velocity.
// Kept apart from the runtime so it is tested on a map without a pipeline.
#include <array>
#include <map>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "onestack/map/map_queries.hpp"
#include "onestack/map/routing_graph.hpp"
#include "onestack/msgs/environment.hpp"

namespace onestack::plugins::lane_prediction {

struct Params {
  double horizon = 5.0, step = 0.25, dt = 0.1;  // s: output span, output spacing, integration step
  std::size_t max_hypotheses = 4;
  double match_distance = 2.5;    // m: object centre to a lanelet's centre line
  double match_heading = 0.8;     // rad: largest heading difference to a lanelet
  double min_probability = 0.05;  // hypotheses below are dropped (the rest renormalised)
  double sigma_offset = 0.8, sigma_heading = 0.3, sigma_yaw_rate = 0.12;  // likelihood widths: m, rad, rad/s
  double preview = 1.5;           // s: the route's heading change over this gives its expected yaw rate
  double turn_prior = 0.8;        // rad: a route's prior is exp(-|its net heading change| / turn_prior)
  double standing_speed = 0.5;    // m/s: slower vehicles are predicted standing
  double braking_memory = 2.0;    // s: a vehicle filtered braking (below -0.5 m/s^2) keeps braking this long
  // IDM (Treiber et al. 2000): time gap, max acceleration, comfortable deceleration, jam gap
  double idm_time_gap = 1.5, idm_accel = 1.5, idm_decel = 2.0, idm_jam = 2.0, idm_delta = 4.0, max_decel = 8.0;
  double lat_accel = 3.0;         // m/s^2: the curve speed limit sqrt(lat_accel / |curvature|) (the upper end of comfortable city driving)
  double leader_lateral = 1.5;    // m: an object this close to a route's centre line ahead is a leader on it
  // Stanley: delta = heading error + atan(k e / (soft + v)), clipped
  double stanley_k = 1.0, stanley_soft = 1.0, max_steer = 0.6;
  // pedestrians
  double crosswalk_distance = 3.0;  // m: a pedestrian this close to a crosswalk may cross it
  double walk_speed = 1.2;          // m/s: crossing speed when standing or slower
  // EKF
  double track_timeout = 1.0;       // s: a state not updated for this long is forgotten
  double sigma_jerk = 2.0, sigma_yaw_accel = 0.5;  // process noise
  double meas_position = 0.3, meas_heading = 0.1, meas_speed = 0.5;  // when the object carries no covariance
};

// Per-object filter over [x, y, heading, speed, yaw rate, acceleration] with a constant
// turn-rate and acceleration model; measurements are position, heading and speed.
class ObjectFilter {
 public:
  using Vec = Eigen::Matrix<double, 6, 1>;
  using Mat = Eigen::Matrix<double, 6, 6>;
  void init(const msgs::Object& o, double t, const Params& p);
  void update(const msgs::Object& o, double t, const Params& p);
  const Vec& state() const { return x_; }
  const Mat& covariance() const { return P_; }
  double last_update() const { return t_; }

 private:
  void predict_to(double t, const Params& p);
  Vec x_ = Vec::Zero();
  Mat P_ = Mat::Identity();
  double t_ = 0;
};

struct Hypothesis {
  double probability = 0;
  std::vector<msgs::PredictedPoint> points;
  std::vector<std::size_t> vertices;  // the route's routing-graph vertices (empty: no map model)
  const char* model = "";             // lane, standing, cv, ca, crosswalk
};

class LanePredictor {
 public:
  explicit LanePredictor(Params p = {}) : p_(p) {}
  // A map for vehicles (and one for pedestrians' crosswalks); without one, every object falls back.
  void set_map(const map::LaneletMap* map, const std::string& rules);
  // Filters and predicts every object of a list stamped `t` (s).
  void predict(const msgs::ObjectList& objects, double t, std::vector<std::vector<Hypothesis>>& out);
  const Params& params() const { return p_; }
  const ObjectFilter* filter(std::uint64_t id) const {
    auto it = filters_.find(id);
    return it == filters_.end() ? nullptr : &it->second;
  }

 private:
  struct Route {
    std::vector<std::size_t> vertices;
    std::vector<msgs::Point2> line;
    std::vector<double> s, limit;  // arc length and speed limit per point
    std::vector<double> allowed;   // speed allowed per point: limit, curve speed, braking for what follows
    double likelihood = 0;
  };
  void vehicle(const msgs::Object& o, const ObjectFilter::Vec& x, const msgs::ObjectList& all, std::vector<Hypothesis>& out);
  void pedestrian(const msgs::Object& o, const ObjectFilter::Vec& x, std::vector<Hypothesis>& out);
  void fallback(const ObjectFilter::Vec& x, std::vector<Hypothesis>& out, double probability = 1.0);
  struct Steps {
    int n, every;
    double dt;
  };
  Steps steps() const;
  // Routes along successors from `vertex` (the object `along` m down it) until `need` m ahead.
  void routes_from(std::size_t vertex, double along, double need, std::vector<Route>& routes) const;
  void follow(const msgs::Object& o, const ObjectFilter::Vec& x, const Route& r, const msgs::ObjectList& all, Hypothesis& h) const;

  Params p_;
  const map::LaneletMap* map_ = nullptr;
  std::optional<map::RoutingGraph> graph_;
  std::vector<std::size_t> crosswalks_;  // lanelet indices
  std::map<std::uint64_t, ObjectFilter> filters_;
};

// IDM acceleration for speed v, desired speed v0, gap s (m, bumper to bumper; infinite: no
// leader) closing at dv = v - v_lead. Bounded below by -max_decel.
double idm_accel(const Params& p, double v, double v0, double gap, double dv);

}  // namespace onestack::plugins::lane_prediction
