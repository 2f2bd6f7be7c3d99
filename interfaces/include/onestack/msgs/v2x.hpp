#pragma once
// V2X messages (paper Sec. II-G): MAP (intersection topology), SPaT (signal phase and
// timing) and CPM (collective perception), reduced to what the stack consumes.
#include <cstdint>
#include <vector>

#include "onestack/msgs/environment.hpp"
#include "onestack/msgs/geometry.hpp"
#include "onestack/runtime/time.hpp"

namespace onestack::msgs {

struct V2xLane {
  std::uint32_t lane_id = 0;
  std::uint32_t signal_group = 0;
  std::vector<Point2> centerline;  // world frame
  std::vector<std::uint32_t> connects_to;
};

struct V2xMap {
  static constexpr std::string_view kTypeName = "onestack.msgs.V2xMap";
  runtime::Time stamp{0};
  std::uint32_t intersection_id = 0;
  GeoPoint reference;
  std::vector<V2xLane> lanes;
};

struct SignalState {
  enum class Phase : std::uint8_t { kUnknown, kDark, kRed, kRedAmber, kGreen, kAmber, kFlashingAmber };
  std::uint32_t signal_group = 0;
  Phase phase = Phase::kUnknown;
  double min_end_s = -1;     // earliest change, s after stamp (-1 unknown)
  double likely_end_s = -1;
};

struct V2xSpat {
  static constexpr std::string_view kTypeName = "onestack.msgs.V2xSpat";
  runtime::Time stamp{0};
  std::uint32_t intersection_id = 0;
  std::vector<SignalState> signals;
};

struct V2xCpm {
  static constexpr std::string_view kTypeName = "onestack.msgs.V2xCpm";
  runtime::Time stamp{0};
  std::uint32_t station_id = 0;
  std::vector<Object> objects;  // world frame
};

}  // namespace onestack::msgs
