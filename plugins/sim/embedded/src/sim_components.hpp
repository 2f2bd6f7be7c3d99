#pragma once
// The embedded simulator's components.
#include <memory>
#include <optional>
#include <vector>

#include "onestack/map/projector.hpp"
#include "onestack/map/routing_graph.hpp"
#include "onestack/msgs/planning.hpp"
#include "onestack/msgs/sensors.hpp"
#include "onestack/msgs/v2x.hpp"
#include "raycast.hpp"
#include "sim_common.hpp"

namespace onestack::sim {

class SimVehicle final : public rt::Component {
 public:
  static rt::ParamSchema schema();
  void configure(rt::Context& ctx) override;
  void start() override;
  void step() override;

 private:
  rt::Context* ctx_ = nullptr;
  scenario::Scenario scenario_;
  std::unique_ptr<vehicles::VehicleModel> model_;
  double dt_ = 0.01;
  bool first_ = true;
  // Drive-by-wire watchdog: a controller silent this long after its last command (0: off)
  // makes the vehicle brake at its maximum deceleration, keeping the last steering.
  rt::Duration command_timeout_{0};
  bool commanded_ = false, timed_out_ = false;
  rt::Time last_command_{0};
  msgs::ControlCommand last_{};
  rt::Reader<msgs::ControlCommand>* command_ = nullptr;
  rt::Writer<msgs::VehicleState> state_out_;
  rt::Writer<msgs::Pose> truth_out_;
};

void publish_ego(rt::Time now, const vehicles::VehicleState& s, bool autonomous, const scenario::SensorFaults& faults,
                 rt::Writer<msgs::VehicleState>& state_out, rt::Writer<msgs::Pose>& truth_out);

// A scripted ego for testing the judge: drives the scenario's ego.script (acceleration,
// jerk and yaw-rate segments) from the ego's start, no stack; publishes what sim_vehicle does.
class SimScriptedEgo final : public rt::Component {
 public:
  static rt::ParamSchema schema();
  void configure(rt::Context& ctx) override;
  void start() override;
  void step() override;

 private:
  rt::Context* ctx_ = nullptr;
  scenario::Scenario scenario_;
  double dt_ = 0.01;
  double x_ = 0, y_ = 0, yaw_ = 0, v_ = 0, a_ = 0, yaw_rate_ = 0, odometer_ = 0;
  std::size_t segment_ = 0;
  double segment_t_ = 0;
  bool first_ = true;
  rt::Writer<msgs::VehicleState> state_out_;
  rt::Writer<msgs::Pose> truth_out_;
};

// Actors (parked cars, static objects, IDM vehicles and cyclists on lanelet routes that
// follow the ego and each other, change lanes by MOBIL or on cue, brake on cue and yield by
// right of way at junctions without lights; pedestrians on paths) and traffic lights.
class SimWorld final : public rt::Component {
 public:
  static rt::ParamSchema schema();
  void configure(rt::Context& ctx) override;
  void start() override;
  void step() override;

  struct ActorState {
    scenario::Actor spec;
    std::vector<msgs::Point2> path;  // world polyline the actor moves along
    std::vector<double> s_at;        // arc length at each path point
    std::vector<std::size_t> route;  // routing-graph vertices along the path (vehicles, cyclists)
    std::vector<double> entry_s;     // arc length where each route vertex begins
    std::size_t goal_vertex = 0;
    double s = 0, v = 0, a = 0;
    double x = 0, y = 0, yaw = 0;
    bool started = false, done = false, present = true;  // present: a replayed obstacle inside its recording
    double last_lane_change = -1e9, waiting_since = -1, ignore_yield_until = -1;
  };
  struct Lead {
    double gap = INFINITY, v = 0;
  };

 private:
  void build_actors();
  void place(ActorState& a) const;
  bool set_route(ActorState& a, std::size_t from, const std::vector<std::size_t>& stops) const;
  void set_path(ActorState& a, std::vector<msgs::Point2> path) const;
  void follow_lane(ActorState& a, std::size_t from, double length) const;
  std::size_t current_vertex(const ActorState& a) const;
  Lead leader(const ActorState& self, const std::vector<msgs::Point2>& path, double s, double t) const;
  double idm(const scenario::Actor& sp, double v, const Lead& l) const;
  double yield_gap(ActorState& a, double t) const;
  void lane_change(ActorState& a, double t, int forced) const;
  bool moving(const ActorState& a) const;

  rt::Context* ctx_ = nullptr;
  scenario::Scenario scenario_;
  double dt_ = 0.05;
  rt::Reader<map::LaneletMap>* map_in_ = nullptr;
  rt::Reader<msgs::Pose>* ego_in_ = nullptr;
  rt::Writer<msgs::ObjectList> objects_out_;
  rt::Writer<msgs::V2xSpat> spat_out_;
  std::shared_ptr<const map::LaneletMap> map_;
  std::unique_ptr<map::RoutingGraph> graph_;
  std::vector<std::vector<msgs::Point2>> polygons_;  // per routing-graph vertex
  std::vector<bool> lit_;                            // per lanelet: has a traffic light
  std::vector<ActorState> actors_;
  struct Light {
    std::int64_t id;
    msgs::Point2 a, b;  // stop line
  };
  std::vector<Light> lights_;
  double ego_length_ = 4.5, ego_ahead_ = 0;  // ego length and its reference point to body centre
  double ego_x() const { return ego_->pose.position.x + ego_ahead_ * std::cos(ego_->pose.orientation.yaw()); }
  double ego_y() const { return ego_->pose.position.y + ego_ahead_ * std::sin(ego_->pose.orientation.yaw()); }
  double politeness_ = 0.3, change_threshold_ = 0.1, safe_decel_ = 4.0, keep_lane_bias_ = 0.3;
  bool right_hand_ = true;
  bool built_ = false;
  std::shared_ptr<const msgs::Pose> ego_;
};

// GNSS fix (noise, rate, outages) and IMU from the ground truth.
class SimGnssImu final : public rt::Component {
 public:
  static rt::ParamSchema schema();
  void configure(rt::Context& ctx) override;
  void start() override;
  void step() override;

 private:
  rt::Context* ctx_ = nullptr;
  scenario::Scenario scenario_;
  vehicles::VehicleDescription vehicle_;
  const vehicles::SensorMount* gnss_ = nullptr;
  std::unique_ptr<Noise> noise_;
  std::vector<double> outages_;
  double imu_noise_ = 0.01;
  rt::Time next_gnss_{0};
  rt::Reader<msgs::Pose>* truth_in_ = nullptr;
  rt::Reader<msgs::VehicleState>* state_in_ = nullptr;
  rt::Reader<map::LaneletMap>* map_in_ = nullptr;
  std::optional<map::Projector> projector_;
  rt::Writer<msgs::GnssFix> gnss_out_;
  rt::Writer<msgs::Imu> imu_out_;
};

// One point cloud per LiDAR mount: rays cast against the ground and every actor.
class SimLidar final : public rt::Component {
 public:
  static rt::ParamSchema schema();
  void configure(rt::Context& ctx) override;
  void start() override;
  void step() override;

 private:
  rt::Context* ctx_ = nullptr;
  scenario::Scenario scenario_;
  vehicles::VehicleDescription vehicle_;
  std::vector<const vehicles::SensorMount*> mounts_;
  std::vector<rt::Writer<msgs::PointCloud>> outs_;
  std::vector<std::vector<double>> sin_el_, cos_el_;  // per mount, per layer
  std::unique_ptr<Noise> noise_;
  rt::Reader<msgs::Pose>* truth_in_ = nullptr;
  rt::Reader<msgs::ObjectList>* objects_in_ = nullptr;
  rt::Reader<map::LaneletMap>* map_in_ = nullptr;
  std::vector<Obstacle> static_;
  bool static_built_ = false;
};

// Perception stand-in: the simulator's ground-truth objects that a roof sensor sees
// (within range, line of sight past the map's buildings and walls and the other actors).
class GroundTruthPerception final : public rt::Component {
 public:
  static rt::ParamSchema schema();
  void configure(rt::Context& ctx) override;
  void step() override;

 private:
  rt::Context* ctx_ = nullptr;
  double range_ = 80, sensor_height_ = 2.0, sensor_ahead_ = 0;
  bool occlusion_ = true, static_built_ = false;
  std::vector<Obstacle> static_;
  rt::Reader<msgs::ObjectList>* truth_in_ = nullptr;
  rt::Reader<msgs::Pose>* ego_in_ = nullptr;
  rt::Reader<map::LaneletMap>* map_in_ = nullptr;
  rt::Writer<msgs::ObjectList> out_;
};

// Sends the scenario's goals as a mission request once at the start.
class SimMissionRequest final : public rt::Component {
 public:
  static rt::ParamSchema schema();
  void configure(rt::Context& ctx) override;
  void start() override {
    sent_ = false;
    next_event_ = 0;
  }
  void step() override;

 private:
  rt::Context* ctx_ = nullptr;
  scenario::Scenario scenario_;
  bool sent_ = false;
  std::size_t next_event_ = 0;
  rt::Writer<msgs::MissionRequest> out_;
};

}  // namespace onestack::sim
