#pragma once
// Perception and prediction outputs (paper Sec. II-C): the static environment as a 2D
// occupancy grid and the dynamic objects with their predicted trajectories.
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "onestack/msgs/geometry.hpp"
#include "onestack/runtime/time.hpp"

namespace onestack::msgs {

// Cost values follow costmap_2d: 0 free, 253 inscribed, 254 lethal, 255 unknown.
struct OccupancyGrid {
  static constexpr std::string_view kTypeName = "onestack.msgs.OccupancyGrid";
  static constexpr std::uint8_t kFree = 0, kInscribed = 253, kLethal = 254, kUnknown = 255;
  runtime::Time stamp{0};
  double resolution = 0.2;  // m per cell
  std::uint32_t width = 0, height = 0;
  Pose3 origin;             // world pose of cell (0, 0)'s corner
  std::vector<std::uint8_t> cells;  // row-major, width * height

  // Usable: a resolution of at least 1 cm, a finite origin, width * height cells.
  bool valid() const {
    return resolution >= 0.01 && std::isfinite(resolution) && std::isfinite(origin.position.x) && std::isfinite(origin.position.y) &&
           width > 0 && height > 0 && cells.size() == static_cast<std::size_t>(width) * height;
  }
  // The cell holding world (x, y) (the grid is axis-aligned at `origin`), or nullptr outside
  // it or for a non-finite point.
  const std::uint8_t* cell_at(double x, double y) const {
    const double gx = (x - origin.position.x) / resolution, gy = (y - origin.position.y) / resolution;
    if (!(gx >= 0 && gy >= 0 && gx < width && gy < height)) return nullptr;  // also false for NaN
    return &cells[static_cast<std::size_t>(gy) * width + static_cast<std::size_t>(gx)];
  }
};

enum class ObjectClass : std::uint8_t { kUnknown, kCar, kTruck, kBus, kBicycle, kMotorcycle, kPedestrian, kAnimal };

struct PredictedPoint {
  double t = 0;  // s after the object list's stamp
  double x = 0, y = 0, heading = 0, velocity = 0;
};

struct PredictedTrajectory {
  double probability = 0;
  std::vector<PredictedPoint> points;
};

struct Object {
  std::uint64_t id = 0;
  ObjectClass classification = ObjectClass::kUnknown;
  double class_confidence = 0;
  Vector3 position;   // world frame, box centre
  Vector3 extent;     // length, width, height
  double heading = 0;
  double velocity = 0, acceleration = 0, yaw_rate = 0;  // along the heading
  std::array<double, 25> covariance{};  // x, y, heading, v, yaw rate
  std::vector<PredictedTrajectory> predictions;
};

struct ObjectList {
  static constexpr std::string_view kTypeName = "onestack.msgs.ObjectList";
  runtime::Time stamp{0};
  std::vector<Object> objects;
};

}  // namespace onestack::msgs
