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
  rt::Reader<msgs::ControlCommand>* command_ = nullptr;
  rt::Writer<msgs::VehicleState> state_out_;
  rt::Writer<msgs::Pose> truth_out_;
};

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

// Actors (parked cars, IDM vehicles on lanelet routes, pedestrians) and traffic lights.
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
    double s = 0, v = 0, a = 0;
    double x = 0, y = 0, yaw = 0;
    bool done = false;
  };

 private:
  void build_actors();
  void place(ActorState& a) const;
  double idm_accel(const ActorState& a, double t) const;

  rt::Context* ctx_ = nullptr;
  scenario::Scenario scenario_;
  double dt_ = 0.05;
  rt::Reader<map::LaneletMap>* map_in_ = nullptr;
  rt::Reader<msgs::Pose>* ego_in_ = nullptr;
  rt::Writer<msgs::ObjectList> objects_out_;
  rt::Writer<msgs::V2xSpat> spat_out_;
  std::shared_ptr<const map::LaneletMap> map_;
  std::vector<ActorState> actors_;
  struct Light {
    std::int64_t id;
    msgs::Point2 a, b;  // stop line
  };
  std::vector<Light> lights_;
  double ego_length_ = 4.5;
  bool built_ = false;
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
};

// Perception stand-in: the simulator's ground-truth object list within sensor range.
class GroundTruthPerception final : public rt::Component {
 public:
  static rt::ParamSchema schema();
  void configure(rt::Context& ctx) override;
  void step() override;

 private:
  rt::Context* ctx_ = nullptr;
  double range_ = 80;
  rt::Reader<msgs::ObjectList>* truth_in_ = nullptr;
  rt::Reader<msgs::Pose>* ego_in_ = nullptr;
  rt::Writer<msgs::ObjectList> out_;
};

// Sends the scenario's goals as a mission request once at the start.
class SimMissionRequest final : public rt::Component {
 public:
  static rt::ParamSchema schema();
  void configure(rt::Context& ctx) override;
  void start() override { sent_ = false; }
  void step() override;

 private:
  rt::Context* ctx_ = nullptr;
  scenario::Scenario scenario_;
  bool sent_ = false;
  rt::Writer<msgs::MissionRequest> out_;
};

}  // namespace onestack::sim
