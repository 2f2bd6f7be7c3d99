// The MQTT provider's wire format: every refusal names its field; valid requests read whole.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "mission_json.hpp"

using namespace onestack::plugins::mqtt_mission;
using onestack::msgs::MissionRequest;

namespace {
std::string refusal(const std::string& payload, ParseLimits limits = {}) {
  auto p = parse_request(payload, limits);
  CHECK_FALSE(p.request);
  return p.error;
}
}  // namespace

TEST_CASE("mqtt mission json: a new mission with headings and lanelets is read whole") {
  auto p = parse_request(R"({"mission_id": "m1", "kind": "new", "goals": [{"x": 1.5, "y": -2, "heading": 0.5},
                                                                       {"x": 3, "y": 4, "lanelet_id": 1012}]})", {});
  REQUIRE(p.request);
  CHECK(p.error.empty());
  CHECK(p.request->mission_id == "m1");
  CHECK(p.request->kind == MissionRequest::Kind::kNew);
  REQUIRE(p.request->goals.size() == 2);
  CHECK(p.request->goals[0].x == 1.5);
  CHECK(p.request->goals[0].y == -2);
  CHECK(p.request->goals[0].has_heading);
  CHECK(p.request->goals[0].heading == 0.5);
  CHECK_FALSE(p.request->goals[1].has_heading);
  CHECK(p.request->goals[1].lanelet_id == 1012);
}

TEST_CASE("mqtt mission json: a request_id is read, and refused when it is not short text") {
  auto p = parse_request(R"({"mission_id": "a", "request_id": "r-17", "goals": [{"x": 0, "y": 0}]})", {});
  REQUIRE(p.request);
  CHECK(p.request_id == "r-17");
  CHECK(refusal(R"({"mission_id": "a", "request_id": 17, "goals": [{"x": 0, "y": 0}]})") ==
        "request_id is not text of at most 128 characters");
}

TEST_CASE("mqtt mission json: kind defaults to new, append and cancel are read") {
  auto n = parse_request(R"({"mission_id": "a", "goals": [{"x": 0, "y": 0}]})", {});
  REQUIRE(n.request);
  CHECK(n.request->kind == MissionRequest::Kind::kNew);
  auto a = parse_request(R"({"mission_id": "a", "kind": "append", "goals": [{"x": 0, "y": 0}]})", {});
  REQUIRE(a.request);
  CHECK(a.request->kind == MissionRequest::Kind::kAppend);
  auto c = parse_request(R"({"kind": "cancel"})", {});
  REQUIRE(c.request);
  CHECK(c.request->kind == MissionRequest::Kind::kCancel);
  CHECK(c.request->goals.empty());
}

TEST_CASE("mqtt mission json: malformed requests are refused naming the field") {
  CHECK(refusal("not json {") == "the request is not JSON");
  CHECK(refusal("[1, 2]") == "the request is not a JSON object");
  CHECK(refusal(R"({"goals": [{"x": 0, "y": 0}]})") == "mission_id is missing or empty");
  CHECK(refusal(R"({"mission_id": 7, "goals": []})") == "mission_id is not text");
  CHECK(refusal(R"({"mission_id": "m", "kind": "teleport", "goals": [{"x": 0, "y": 0}]})") ==
        "kind 'teleport' is not one of new, append, cancel");
  CHECK(refusal(R"({"mission_id": "m"})") == "goals is missing or not a list");
  CHECK(refusal(R"({"mission_id": "m", "goals": []})") == "goals is empty");
  CHECK(refusal(R"({"mission_id": "m", "goals": [{"x": 0, "y": 0}, 5]})") == "goals[1] is not an object");
  CHECK(refusal(R"({"mission_id": "m", "goals": [{"x": 0, "y": 0}, {"x": "abc", "y": 1}]})") == "goals[1].x is not a number");
  CHECK(refusal(R"({"mission_id": "m", "goals": [{"x": 0}]})") == "goals[0].y is missing");
  // A number JSON cannot hold as a double is refused by the parser as a whole.
  CHECK(refusal(R"({"mission_id": "m", "goals": [{"x": 0, "y": 1e999}]})") == "the request is not JSON");
  CHECK(refusal(R"({"mission_id": "m", "goals": [{"x": 0, "y": 0, "heading": "north"}]})") == "goals[0].heading is not a number");
  CHECK(refusal(R"({"mission_id": "m", "goals": [{"x": 0, "y": 0, "lanelet_id": 1.5}]})") == "goals[0].lanelet_id is not a whole number");
  CHECK(refusal(R"({"kind": "cancel", "goals": [{"x": 0, "y": 0}]})") == "a cancel has no goals");
}

TEST_CASE("mqtt mission json: limits on goals, size and id length") {
  ParseLimits l;
  l.max_goals = 2;
  CHECK(refusal(R"({"mission_id": "m", "goals": [{"x": 0, "y": 0}, {"x": 1, "y": 0}, {"x": 2, "y": 0}]})", l) ==
        "goals has 3 entries, more than 2");
  l.max_bytes = 20;
  CHECK(refusal(R"({"mission_id": "m", "goals": [{"x": 0, "y": 0}]})", l) == "the request has 48 bytes, more than 20");
  ParseLimits id;
  id.max_id_length = 4;
  CHECK(refusal(R"({"mission_id": "longer", "goals": [{"x": 0, "y": 0}]})", id) == "mission_id is longer than 4 characters");
  // The id is kept for the refusal's status as far as it was read.
  auto p = parse_request(R"({"mission_id": "m7", "goals": 3})", {});
  CHECK(p.mission_id == "m7");
}

TEST_CASE("mqtt mission json: the status is JSON with the state's name, even for invalid UTF-8 ids") {
  onestack::msgs::MissionStatus s;
  s.mission_id = "m\xff";
  s.state = onestack::msgs::MissionStatus::State::kDriving;
  s.goals_total = 2;
  s.remaining_m = 12.5;
  s.stamp = onestack::runtime::from_seconds(3.25);
  const auto j = nlohmann::json::parse(status_json(s, "stack"));
  CHECK(j["state"] == "driving");
  CHECK(j["goals_total"] == 2);
  CHECK(j["remaining_m"] == 12.5);
  CHECK(j["stamp"] == 3.25);
  CHECK(j["source"] == "stack");
  CHECK(j["mission_id"].get<std::string>().rfind("m", 0) == 0);
}
