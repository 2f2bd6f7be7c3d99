#pragma once
// Scenario files (docs/scenarios.md): map, traffic rules, vehicles, ego start and goals,
// actors (parked cars, IDM vehicles on lanelet routes, pedestrians on paths), traffic-light
// phases, duration, seed and the pass criterion. Parsed strictly: every error names
// file:line:column.
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "onestack/msgs/geometry.hpp"

namespace onestack::scenario {

struct Pose2 {
  double x = 0, y = 0, yaw = 0;  // yaw in rad
};

struct Actor {
  enum class Type { kParkedCar, kVehicle, kPedestrian, kStaticObject, kCyclist, kReplay };
  std::string id;
  Type type = Type::kParkedCar;
  Pose2 start;                       // parked car pose, or where a vehicle starts
  std::vector<msgs::Point2> path;    // pedestrian: waypoints; vehicle: goal(s) routed on the map
  double speed = 0;                  // desired speed, m/s
  double initial_speed = 0;          // vehicles: speed at the start, m/s
  double trigger_s = 0;              // starts moving at this time
  double trigger_ego_within_m = 0;   // > 0: and only once the ego is this close
  // Scripted events (vehicles, cyclists)
  double brake_at_s = -1, brake_decel = 0;  // emergency braking to a standstill from this time
  double lane_change_at_s = -1;             // forced lane change (a cut-in) at this time
  int lane_change_to = 0;                   // +1 left, -1 right
  bool mobil = true;                        // free lane changes (MOBIL, Kesting et al. 2007)
  bool yields = true;                       // yields by right of way at junctions without lights
  // Replayed obstacles (CommonRoad's dynamic obstacles): a recorded trajectory, present only
  // from its first to its last state; the class as the perception sees it.
  struct State {
    double t = 0, x = 0, y = 0, yaw = 0, v = 0;
  };
  std::vector<State> trajectory;
  std::string replay_class = "car";  // car | truck | bus | motorcycle | bicycle | pedestrian | unknown
  double length = 4.5, width = 1.8, height = 1.5;
  // Intelligent driver model (vehicles)
  double idm_time_gap = 1.5, idm_min_gap = 2.0, idm_accel = 1.0, idm_decel = 2.0;
};

// One piece of a scripted ego's drive (docs/judge.md): held for duration_s.
struct ScriptSegment {
  double duration_s = 0;
  bool has_accel = false;  // else the acceleration continues from the previous segment
  double accel = 0;        // m/s^2 at the segment's start
  double jerk = 0;         // m/s^3
  bool has_yaw_rate = false;  // else the yaw rate continues from the previous segment
  double yaw_rate = 0;     // rad/s at the segment's start
  double yaw_accel = 0;    // rad/s^2
};

struct LightPhase {
  std::string state;  // red | amber | green | red_amber
  double duration_s = 0;
};

struct LightProgram {
  std::int64_t regulatory_id = 0;  // traffic-light regulatory element of the map
  double offset_s = 0;
  std::vector<LightPhase> phases;  // cycled
  std::string state_at(double t) const;
};

// Sensor realism of the simulated GNSS and odometry.
struct SensorFaults {
  std::vector<double> gnss_outages_s;   // start, end, ...: no fix
  std::vector<double> gnss_float_s;     // start, end, ...: RTK float (noise gnss_float_noise_m)
  double gnss_float_noise_m = 0.3;
  double odometry_speed_scale = 1.0;    // wheel-odometry speed = true speed x this
  double odometry_yaw_rate_bias = 0.0;  // rad/s added to the yaw rate
};

// A goal region with CommonRoad's semantics: reached when, at one sample, every given part
// holds (time inside the closed interval, the body centre inside or on one polygon, speed and
// heading inside their intervals; heading compared modulo 2 pi).
struct GoalRegion {
  std::vector<std::vector<msgs::Point2>> polygons;
  bool has_time = false, has_velocity = false, has_orientation = false;
  double time_lo = 0, time_hi = 0;          // s
  double velocity_lo = 0, velocity_hi = 0;  // m/s
  double orientation_lo = 0, orientation_hi = 0;  // rad
};

// A request the simulated fleet sends while the scenario runs (sim_mission_request, after
// the goals at the start); `expect` is what the judge checks the stack answered.
struct MissionEvent {
  double at_s = 0;
  std::string id;                 // default: the scenario's name (an append joins the first mission)
  std::string kind = "new";       // new, append, cancel
  std::vector<msgs::Point2> goals;  // none for cancel
  std::string expect;             // "", accepted, rejected
};

struct Scenario {
  std::string name, description, file;
  std::filesystem::path map;       // resolved
  std::string rules = "de";
  std::vector<std::string> vehicles;  // names or paths as written
  double duration_s = 30;
  std::uint64_t seed = 1;
  Pose2 ego_start;
  double ego_speed = 0;
  std::vector<msgs::Point2> goals;
  std::vector<MissionEvent> missions;  // ego.missions: later requests, by time
  std::vector<ScriptSegment> ego_script;
  bool ego_start_at_center = false;       // ego.start is the body centre (CommonRoad), not the reference point
  std::vector<GoalRegion> goal_regions;   // any one reached (CommonRoad's planning problem)  // for the scripted ego (sim_scripted_ego); empty: the stack drives
  std::vector<Actor> actors;
  std::string default_light = "green";
  std::vector<LightProgram> lights;
  SensorFaults sensors;
  double min_score = 0.5;
  bool must_complete = true;
  double reference_progress_m = 0;      // > 0: the progress a reference makes (else the judge's kinematic bound)
  std::string waive_metric, waive_reason;  // one metric the pass rule skips, and why

  static Scenario load(const std::filesystem::path& file);
  static Scenario parse(const std::string& text, const std::string& file_name);
  // Resolves a vehicle name (vehicles/<name>.yaml above the scenario file, then in each of
  // `extra_dirs`) or a path (relative to the scenario file).
  std::filesystem::path vehicle_file(const std::string& vehicle, const std::vector<std::filesystem::path>& extra_dirs = {}) const;
  std::string light_state(std::int64_t regulatory_id, double t) const;
};

}  // namespace onestack::scenario
