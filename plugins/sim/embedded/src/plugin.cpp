#include "onestack/runtime/plugin.hpp"
#include "judge.hpp"
#include "sim_components.hpp"

using namespace onestack::sim;
ONESTACK_PLUGIN("sim_embedded",
                ONESTACK_COMPONENT(SimVehicle, "sim_vehicle", "generic", "vehicle dynamics: control command -> state, ground truth"),
                ONESTACK_COMPONENT(SimScriptedEgo, "sim_scripted_ego", "generic",
                                   "drives the scenario's ego.script (no stack): judge tests"),
                ONESTACK_COMPONENT(SimWorld, "sim_world", "generic", "actors (parked, IDM vehicles, pedestrians) and traffic lights"),
                ONESTACK_COMPONENT(SimGnssImu, "sim_gnss_imu", "generic", "GNSS-RTK fix (noise, outages) and IMU from the ground truth"),
                ONESTACK_COMPONENT(SimLidar, "sim_lidar", "generic", "one point cloud per LiDAR mount by ray casting"),
                ONESTACK_COMPONENT(GroundTruthPerception, "ground_truth_perception", "perception",
                                   "PERCEPTION STAND-IN: republishes the simulator's ground-truth objects"),
                ONESTACK_COMPONENT(SimMissionRequest, "sim_mission_request", "generic", "sends the scenario's goals as a mission request"),
                ONESTACK_COMPONENT(Judge, "sim_judge", "generic", "scores the run like nuPlan; writes result.json and report.html"))
