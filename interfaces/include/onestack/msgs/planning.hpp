#pragma once
// Mission, route, driving area and maneuver limits (paper Sec. II-A, II-D, II-E), and
// the control command the controller sends to the vehicle.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "onestack/msgs/geometry.hpp"
#include "onestack/runtime/time.hpp"

namespace onestack::msgs {

struct Waypoint {
  double x = 0, y = 0;      // world frame, m
  double heading = 0;       // rad, used when has_heading
  bool has_heading = false;
  std::int64_t lanelet_id = 0;  // 0 = match by position
};

struct MissionRequest {
  static constexpr std::string_view kTypeName = "onestack.msgs.MissionRequest";
  enum class Kind : std::uint8_t { kNew, kAppend, kCancel };
  runtime::Time stamp{0};
  std::string mission_id;
  Kind kind = Kind::kNew;
  std::vector<Waypoint> goals;  // driven in order; the last one is the destination
};

struct MissionStatus {
  static constexpr std::string_view kTypeName = "onestack.msgs.MissionStatus";
  enum class State : std::uint8_t { kIdle, kPlanning, kDriving, kArrived, kRejected, kFailed };
  runtime::Time stamp{0};
  std::string mission_id;
  State state = State::kIdle;
  std::string reason;         // why rejected / failed
  std::uint32_t goals_reached = 0, goals_total = 0;
  double remaining_m = 0;
};

// A trip begins when mission control hands a route to the motion pipeline and ends when
// the mission does (arrived, cancelled, replaced, failed): the hook for a trip recorder.
struct TripEvent {
  static constexpr std::string_view kTypeName = "onestack.msgs.TripEvent";
  enum class Kind : std::uint8_t { kStart, kStop };
  runtime::Time stamp{0};
  std::string mission_id;
  Kind kind = Kind::kStart;
  std::string reason;  // stop: arrived, cancelled, replaced, failed
};

struct RouteSegment {
  enum class Change : std::uint8_t { kNone, kLeft, kRight };
  std::int64_t lanelet_id = 0;
  Change change_after = Change::kNone;  // lane change to the next segment
  double length = 0;                    // m, centerline
};

struct Route {
  static constexpr std::string_view kTypeName = "onestack.msgs.Route";
  runtime::Time stamp{0};
  std::string mission_id;
  std::uint64_t revision = 0;
  std::vector<RouteSegment> segments;
  double length = 0;  // m, sum of the segments' centerline lengths
  bool has_goal = false;
  Point2 goal;        // where the route ends: the mission's last goal (world frame)
};

// Where the vehicle may drive: left and right boundary polylines (in driving
// direction), as the paper's driving area; valid for right- and left-hand traffic.
struct DrivingArea {
  static constexpr std::string_view kTypeName = "onestack.msgs.DrivingArea";
  runtime::Time stamp{0};
  std::uint64_t route_revision = 0;
  std::vector<Point2> left;
  std::vector<Point2> right;
  std::vector<double> speed_limit;  // m/s per point of `left` (the lane's limit there)
};

struct ManeuverLimits {
  static constexpr std::string_view kTypeName = "onestack.msgs.ManeuverLimits";
  runtime::Time stamp{0};
  double max_speed = 0;           // m/s
  double max_acceleration = 0;    // m/s^2
  double max_deceleration = 0;    // m/s^2, positive
  double stop_distance = -1;      // m along the route to a required stop, -1 = none
  double left_extension = 0;      // m the driving area may grow (+) or shrink (-)
  double right_extension = 0;
  double pass_clearance = 0;      // m to keep to what is passed on an extended side (0: the planner's own)
};

// The maneuver stage's trait votes of one decision and what the resolver made of them
// (paper Sec. II-E, Fig. 3; the report shows them over time).
struct ManeuverVotes {
  static constexpr std::string_view kTypeName = "onestack.msgs.ManeuverVotes";
  static constexpr std::size_t kMax = 48;
  enum class Quantity : std::uint8_t { kExtendLeft, kExtendRight, kSpeed, kStop };
  static constexpr std::size_t kQuantities = 4;
  struct Entry {
    std::array<char, 24> trait{};  // name, zero-terminated (cut to 23 characters)
    Quantity quantity = Quantity::kExtendLeft;
    std::array<std::uint8_t, 7> reserved_{};  // explicit padding: byte-comparable
    double min = 0, max = 0, weight = 0;
  };
  runtime::Time stamp{0};
  std::array<Entry, kMax> votes{};
  std::uint32_t count = 0;                  // entries used; votes beyond kMax are counted in `dropped`
  std::uint32_t dropped = 0;
  std::array<double, kQuantities> result{};  // the resolved value per quantity
  std::array<bool, kQuantities> decided{};
  std::array<std::uint8_t, 4> reserved_{};  // explicit padding
};

struct ControlCommand {
  static constexpr std::string_view kTypeName = "onestack.msgs.ControlCommand";
  enum class Mode : std::uint8_t { kCurvature, kAxleSteering };
  runtime::Time stamp{0};
  double curvature = 0;          // 1/m (kCurvature)
  double front_steering = 0;     // rad (kAxleSteering)
  double rear_steering = 0;      // rad (kAxleSteering, dual-axle vehicles)
  double acceleration = 0;       // m/s^2
  double velocity = 0;           // m/s target
  Mode mode = Mode::kCurvature;
  bool emergency_stop = false;
  std::uint8_t reserved_[6]{};  // explicit padding: byte-comparable
};

}  // namespace onestack::msgs
