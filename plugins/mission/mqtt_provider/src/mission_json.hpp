#pragma once
// The MQTT provider's wire format (docs/mission.md): a mission request from JSON, a
// mission status to JSON. Kept apart from the client so it is tested without a broker.
#include <optional>
#include <string>
#include <string_view>

#include "onestack/msgs/planning.hpp"

namespace onestack::plugins::mqtt_mission {

struct ParseLimits {
  std::size_t max_goals = 64;
  std::size_t max_bytes = 65536;
  std::size_t max_id_length = 128;
};

// Either the request or why it is refused (naming the field: "goals[1].x is not a finite number").
struct ParsedRequest {
  std::optional<msgs::MissionRequest> request;
  std::string error;
  std::string mission_id;  // as far as it could be read, for the refusal's status
  std::string request_id;  // optional: the sender's id of this request, for dropping redeliveries
};

ParsedRequest parse_request(std::string_view payload, const ParseLimits& limits);

const char* state_name(msgs::MissionStatus::State s);
// source: "stack" for the mission stage's status, "provider" for the provider's refusal.
std::string status_json(const msgs::MissionStatus& s, std::string_view source);

}  // namespace onestack::plugins::mqtt_mission
