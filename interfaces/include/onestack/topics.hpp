#pragma once
// The topic table: every fixed topic of the driving contract with its message type,
// expected rate, reader kind and whether the DDS bridge may export it. The stage
// adapters, the pipeline validator, the diagnostics and the DDS bridge read this table.
#include <array>
#include <string_view>

#include "onestack/runtime/pipeline.hpp"
#include "onestack/runtime/topic.hpp"

namespace onestack::topics {

inline constexpr const char* kPose = "localization/pose";
inline constexpr const char* kGnss = "sensors/gnss";
inline constexpr const char* kImu = "sensors/imu";
inline constexpr const char* kVehicleState = "vehicle/state";
inline constexpr const char* kLidarPrefix = "sensors/lidar/";  // + sensor index
inline constexpr const char* kObjects = "perception/objects";
inline constexpr const char* kCostmap = "perception/costmap";
inline constexpr const char* kPredictedObjects = "prediction/objects";
inline constexpr const char* kMissionRequest = "mission/request";
inline constexpr const char* kMissionStatus = "mission/status";
inline constexpr const char* kRoute = "mission/route";
inline constexpr const char* kTrip = "mission/trip";
inline constexpr const char* kDrivingArea = "maneuver/driving_area";
inline constexpr const char* kManeuverLimits = "maneuver/limits";
inline constexpr const char* kManeuverVotes = "maneuver/votes";
inline constexpr const char* kPlannedTrajectory = "planning/trajectory";
inline constexpr const char* kGuardedTrajectory = "guards/trajectory";
inline constexpr const char* kControlCommand = "control/command";
inline constexpr const char* kV2xMap = "v2x/map";
inline constexpr const char* kV2xSpat = "v2x/spat";
inline constexpr const char* kV2xCpm = "v2x/cpm";
inline constexpr const char* kDiagnostics = runtime::kDiagnosticsTopic;
inline constexpr const char* kMap = "map";
inline constexpr const char* kOperatorCommand = "operator/command";

struct TopicSpec {
  std::string_view name;  // a trailing '*' matches any suffix (per-sensor topics)
  std::string_view type;  // message kTypeName
  double rate_hz;         // expected rate; 0 = event topic (no rate check)
  runtime::ReaderKind reader;
  std::size_t depth;      // queue depth for kQueue readers
  bool bridged;           // may be exported over DDS
  bool latched;
};

using RK = runtime::ReaderKind;
inline constexpr std::array<TopicSpec, 24> kTopicTable{{
    {kMap, "onestack.map.LaneletMap", 0, RK::kLatest, 1, true, true},
    {kPose, "onestack.msgs.Pose", 50, RK::kLatest, 1, true, false},
    {kGnss, "onestack.msgs.GnssFix", 10, RK::kQueue, 16, false, false},
    {kImu, "onestack.msgs.Imu", 100, RK::kQueue, 32, false, false},
    {kVehicleState, "onestack.msgs.VehicleState", 50, RK::kLatest, 1, true, false},
    {"sensors/lidar/*", "onestack.msgs.PointCloud", 10, RK::kLatest, 1, true, false},
    {kObjects, "onestack.msgs.ObjectList", 10, RK::kLatest, 1, true, false},
    {kCostmap, "onestack.msgs.OccupancyGrid", 10, RK::kLatest, 1, true, false},
    {kPredictedObjects, "onestack.msgs.ObjectList", 10, RK::kLatest, 1, true, false},
    {kMissionRequest, "onestack.msgs.MissionRequest", 0, RK::kQueue, 32, true, false},
    {kMissionStatus, "onestack.msgs.MissionStatus", 0, RK::kLatest, 1, true, true},
    {kRoute, "onestack.msgs.Route", 0, RK::kLatest, 1, true, true},
    {kTrip, "onestack.msgs.TripEvent", 0, RK::kQueue, 8, false, true},
    {kDrivingArea, "onestack.msgs.DrivingArea", 10, RK::kLatest, 1, true, false},
    {kManeuverLimits, "onestack.msgs.ManeuverLimits", 10, RK::kLatest, 1, false, false},
    {kManeuverVotes, "onestack.msgs.ManeuverVotes", 10, RK::kLatest, 1, false, false},
    {kPlannedTrajectory, "onestack.msgs.Curvepoints", 10, RK::kLatest, 1, true, false},
    {kGuardedTrajectory, "onestack.msgs.Curvepoints", 10, RK::kLatest, 1, true, false},
    {kControlCommand, "onestack.msgs.ControlCommand", 50, RK::kLatest, 1, true, false},
    {kV2xMap, "onestack.msgs.V2xMap", 0, RK::kLatest, 1, false, true},
    {kV2xSpat, "onestack.msgs.V2xSpat", 0, RK::kLatest, 1, false, false},
    {kV2xCpm, "onestack.msgs.V2xCpm", 0, RK::kQueue, 16, false, false},
    {kDiagnostics, "onestack.runtime.DiagnosticSummary", 1, RK::kLatest, 1, true, true},
    {kOperatorCommand, "onestack.msgs.OperatorCommand", 0, RK::kQueue, 8, true, false},
}};

// The table entry for a topic name, or null.
const TopicSpec* find_topic(std::string_view name);
// How long a topic of the table may stay silent before it is stale: 3 periods + 100 ms
// (0 for event topics and topics not in the table).
runtime::Duration silence_timeout(std::string_view name);
// Reader options for a fixed topic (latest for unknown topics).
runtime::ReaderOptions reader_options(std::string_view name);
// Checks a built pipeline against the table: message types of fixed topics must match.
// Adds the table's rate expectations (rate >= half the nominal, silence <= 3 periods +
// 100 ms) for every fixed topic the pipeline writes. Throws WiringError on a type clash.
void apply_topic_table(runtime::Pipeline& pipeline);

}  // namespace onestack::topics
