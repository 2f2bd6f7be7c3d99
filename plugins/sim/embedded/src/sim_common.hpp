#pragma once
// Shared by the simulator's components (private to this plugin).
#include <cmath>
#include <cstdint>
#include <memory>
#include <random>
#include <string>

#include "onestack/map/lanelet_map.hpp"
#include "onestack/msgs/environment.hpp"
#include "onestack/msgs/pose.hpp"
#include "onestack/runtime/component.hpp"
#include "onestack/scenario/scenario.hpp"
#include "onestack/topics.hpp"
#include "onestack/vehicles/vehicle.hpp"

namespace onestack::sim {

namespace rt = onestack::runtime;

inline constexpr const char* kGroundTruth = "sim/ground_truth";  // Pose of the ego (exact)
inline constexpr const char* kSimObjects = "sim/objects";        // ObjectList, every actor (exact)

// An angle in (-pi, pi].
inline double wrap_angle(double a) { return std::atan2(std::sin(a), std::cos(a)); }

// A scenario (and vehicle) file given as parameters, resolved against the pipeline file.
inline rt::ParamSchema& add_scenario_params(rt::ParamSchema& s, bool vehicle) {
  s.add_string("scenario", "", "scenario file (set by `onestack scenario run`)");
  if (vehicle) s.add_string("vehicle", "", "vehicle file (set by `onestack scenario run`)");
  return s;
}

inline scenario::Scenario load_scenario(rt::Context& ctx) {
  const std::string f = ctx.params().get_string("scenario");
  if (f.empty()) throw std::runtime_error("parameter 'scenario' is required");
  return scenario::Scenario::load(ctx.resolve_path(f));
}

inline vehicles::VehicleDescription load_vehicle(rt::Context& ctx) {
  const std::string f = ctx.params().get_string("vehicle");
  if (f.empty()) throw std::runtime_error("parameter 'vehicle' is required");
  return vehicles::VehicleDescription::load(ctx.resolve_path(f));
}

// Portable normal noise (Box-Muller on the raw 64-bit engine: same numbers everywhere).
class Noise {
 public:
  explicit Noise(std::uint64_t seed) : rng_(seed) {}
  double normal(double sigma) {
    if (sigma <= 0) return 0;
    const double u1 = (static_cast<double>(rng_() >> 11) + 0.5) * 0x1.0p-53;
    const double u2 = (static_cast<double>(rng_() >> 11) + 0.5) * 0x1.0p-53;
    return sigma * std::sqrt(-2.0 * std::log(u1)) * std::cos(2 * M_PI * u2);
  }
  double uniform() { return (static_cast<double>(rng_() >> 11) + 0.5) * 0x1.0p-53; }

 private:
  std::mt19937_64 rng_;
};

inline std::uint64_t seed_for(const scenario::Scenario& s, std::uint64_t salt) {
  return s.seed * 0x9E3779B97F4A7C15ull + salt;
}

}  // namespace onestack::sim
