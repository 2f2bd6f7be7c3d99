#include "mission_json.hpp"

#include <cmath>

#include <nlohmann/json.hpp>

namespace onestack::plugins::mqtt_mission {
namespace {
using nlohmann::json;

// A finite number at `j[key]`, or an error naming `where`.
bool read_number(const json& j, const char* key, const std::string& where, bool required, double& out, std::string& error) {
  auto it = j.find(key);
  if (it == j.end()) {
    if (required) error = where + key + " is missing";
    return !required;
  }
  if (!it->is_number()) {
    error = where + key + " is not a number";
    return false;
  }
  out = it->get<double>();
  if (!std::isfinite(out)) {
    error = where + key + " is not a finite number";
    return false;
  }
  return true;
}

}  // namespace

ParsedRequest parse_request(std::string_view payload, const ParseLimits& limits) {
  ParsedRequest p;
  if (payload.size() > limits.max_bytes) {
    p.error = "the request has " + std::to_string(payload.size()) + " bytes, more than " + std::to_string(limits.max_bytes);
    return p;
  }
  json j = json::parse(payload.begin(), payload.end(), nullptr, false);
  if (j.is_discarded()) {
    p.error = "the request is not JSON";
    return p;
  }
  if (!j.is_object()) {
    p.error = "the request is not a JSON object";
    return p;
  }
  msgs::MissionRequest r;
  if (auto it = j.find("mission_id"); it != j.end()) {
    if (!it->is_string()) {
      p.error = "mission_id is not text";
      return p;
    }
    r.mission_id = it->get<std::string>();
    if (r.mission_id.size() > limits.max_id_length) {
      p.error = "mission_id is longer than " + std::to_string(limits.max_id_length) + " characters";
      return p;
    }
    p.mission_id = r.mission_id;
  }
  if (auto it = j.find("request_id"); it != j.end()) {
    if (!it->is_string() || it->get_ref<const std::string&>().size() > limits.max_id_length) {
      p.error = "request_id is not text of at most " + std::to_string(limits.max_id_length) + " characters";
      return p;
    }
    p.request_id = it->get<std::string>();
  }
  std::string kind = "new";
  if (auto it = j.find("kind"); it != j.end()) {
    if (!it->is_string()) {
      p.error = "kind is not text";
      return p;
    }
    kind = it->get<std::string>();
  }
  if (kind == "new") {
    r.kind = msgs::MissionRequest::Kind::kNew;
  } else if (kind == "append") {
    r.kind = msgs::MissionRequest::Kind::kAppend;
  } else if (kind == "cancel") {
    r.kind = msgs::MissionRequest::Kind::kCancel;
  } else {
    p.error = "kind '" + kind.substr(0, 32) + "' is not one of new, append, cancel";
    return p;
  }
  if (r.kind != msgs::MissionRequest::Kind::kCancel && r.mission_id.empty()) {
    p.error = "mission_id is missing or empty";
    return p;
  }
  auto goals = j.find("goals");
  if (r.kind == msgs::MissionRequest::Kind::kCancel) {
    if (goals != j.end() && !(goals->is_array() && goals->empty())) {
      p.error = "a cancel has no goals";
      return p;
    }
    p.request = std::move(r);
    return p;
  }
  if (goals == j.end() || !goals->is_array()) {
    p.error = "goals is missing or not a list";
    return p;
  }
  if (goals->empty()) {
    p.error = "goals is empty";
    return p;
  }
  if (goals->size() > limits.max_goals) {
    p.error = "goals has " + std::to_string(goals->size()) + " entries, more than " + std::to_string(limits.max_goals);
    return p;
  }
  for (std::size_t i = 0; i < goals->size(); ++i) {
    const json& g = (*goals)[i];
    const std::string where = "goals[" + std::to_string(i) + "].";
    if (!g.is_object()) {
      p.error = "goals[" + std::to_string(i) + "] is not an object";
      return p;
    }
    msgs::Waypoint w;
    if (!read_number(g, "x", where, true, w.x, p.error) || !read_number(g, "y", where, true, w.y, p.error)) return p;
    double heading = 0;
    if (!read_number(g, "heading", where, false, heading, p.error)) return p;
    if (g.contains("heading")) {
      w.heading = heading;
      w.has_heading = true;
    }
    if (auto it = g.find("lanelet_id"); it != g.end()) {
      if (!it->is_number_integer()) {
        p.error = where + "lanelet_id is not a whole number";
        return p;
      }
      w.lanelet_id = it->get<std::int64_t>();
    }
    r.goals.push_back(w);
  }
  p.request = std::move(r);
  return p;
}

const char* state_name(msgs::MissionStatus::State s) {
  using S = msgs::MissionStatus::State;
  switch (s) {
    case S::kIdle: return "idle";
    case S::kPlanning: return "planning";
    case S::kDriving: return "driving";
    case S::kArrived: return "arrived";
    case S::kRejected: return "rejected";
    case S::kFailed: return "failed";
  }
  return "unknown";
}

std::string status_json(const msgs::MissionStatus& s, std::string_view source) {
  json j;
  j["mission_id"] = s.mission_id;
  j["state"] = state_name(s.state);
  j["reason"] = s.reason;
  j["goals_reached"] = s.goals_reached;
  j["goals_total"] = s.goals_total;
  j["remaining_m"] = std::isfinite(s.remaining_m) ? s.remaining_m : 0.0;
  j["stamp"] = runtime::to_seconds(s.stamp);
  j["source"] = std::string(source);
  // Text from outside (an id) may hold invalid UTF-8: replaced, never thrown.
  return j.dump(-1, ' ', false, json::error_handler_t::replace);
}

}  // namespace onestack::plugins::mqtt_mission
