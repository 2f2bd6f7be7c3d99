#pragma once
// The operator page's side of the live view (docs/recording.md, "Operator page"): readers of
// the driving topics, their JSON for the page's three channels, and the page's requests
// (commands and missions) checked against the token.
#include <cstdint>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "onestack/map/lanelet_map.hpp"
#include "onestack/msgs/environment.hpp"
#include "onestack/msgs/operator.hpp"
#include "onestack/msgs/planning.hpp"
#include "onestack/msgs/curvepoints.hpp"
#include "onestack/msgs/pose.hpp"
#include "onestack/msgs/sensors.hpp"
#include "onestack/runtime/component.hpp"
#include "onestack/runtime/diagnostics.hpp"
#include "onestack/vehicles/vehicle.hpp"

namespace onestack::plugins::foxglove_ws {

inline constexpr const char* kMapChannel = "/onestack/operator/map";
inline constexpr const char* kSceneChannel = "/onestack/operator/scene";
inline constexpr const char* kDiagnosticsChannel = "/onestack/operator/diagnostics";
inline constexpr const char* kRequestChannel = "/onestack/operator/request";  // the page publishes here

// JSON of single messages, as the page draws them (metres in the map frame, 2 decimals).
std::string map_json(const map::LaneletMap& m);
std::string diagnostics_json(const runtime::DiagnosticSummary& s);
// The scene from the newest of each of its topics (any may be null): the ego (its footprint
// when the vehicle is known), speed, objects with their most probable prediction, the
// trajectory ahead of the vehicle (from car_index), the driving area, the route's goal and
// the mission status.
struct SceneInputs {
  const msgs::Pose* pose = nullptr;
  const msgs::VehicleState* state = nullptr;
  const msgs::ObjectList* objects = nullptr;
  const msgs::Curvepoints* trajectory = nullptr;
  const msgs::DrivingArea* area = nullptr;
  const msgs::Route* route = nullptr;
  const msgs::MissionStatus* mission = nullptr;
  const vehicles::VehicleDescription* vehicle = nullptr;
};
std::string scene_json(const SceneInputs& in, runtime::Time now);

// The newest of each topic the scene shows, read from the server's thread (the readers lock).
class OperatorView {
 public:
  // `objects`: the object list shown (prediction/objects carries the predictions too).
  OperatorView(runtime::Context& ctx, const std::string& objects, std::optional<vehicles::VehicleDescription> vehicle);
  // What changed since the last poll, as JSON (null when unchanged); the scene is rebuilt
  // from the newest of each of its topics whenever any of them changed, and at least once a
  // second.
  struct Update {
    std::optional<std::string> map, scene, diagnostics;
  };
  Update poll(runtime::Time now);

 private:
  runtime::Reader<map::LaneletMap>* map_;
  runtime::Reader<msgs::Pose>* pose_;
  runtime::Reader<msgs::VehicleState>* state_;
  runtime::Reader<msgs::ObjectList>* objects_;
  runtime::Reader<msgs::Curvepoints>* trajectory_;
  runtime::Reader<msgs::DrivingArea>* area_;
  runtime::Reader<msgs::Route>* route_;
  runtime::Reader<msgs::MissionStatus>* mission_;
  runtime::Reader<runtime::DiagnosticSummary>* diagnostics_;
  std::optional<vehicles::VehicleDescription> vehicle_;
  bool scene_sent_ = false;
  runtime::Time last_scene_{0};
};

// A request from the page: an operator command or a mission request, ready to publish.
using Request = std::variant<msgs::OperatorCommand, msgs::MissionRequest>;
struct Parsed {
  std::optional<Request> request;
  std::string error;  // why it was refused, naming the field
};
// `{"token", "command": "pause"|...}` or `{"token", "mission": {"id", "kind", "goals"}}`.
// The token is compared in constant time; unknown fields are refused. `source` goes into the
// message (who sent it).
Parsed parse_request(std::string_view payload, const std::string& token, const std::string& source);

}  // namespace onestack::plugins::foxglove_ws
