// The operator page's JSON and the requests it sends (src/operator_view.hpp).
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include "onestack/map/osm_loader.hpp"
#include "operator_view.hpp"

using namespace onestack;
using namespace onestack::plugins::foxglove_ws;
using nlohmann::json;

namespace {
const std::string kToken = "0123456789abcdef0123456789abcdef";
Parsed parse(const json& j) { return parse_request(j.dump(), kToken, "test"); }
}  // namespace

TEST_CASE("a page request needs the exact token, is checked field by field, and becomes its message") {
  auto ok = parse({{"token", kToken}, {"command", "pause"}});
  REQUIRE(ok.request);
  const auto& c = std::get<msgs::OperatorCommand>(*ok.request);
  CHECK(c.command == msgs::OperatorCommand::Kind::kPause);
  CHECK(c.source == "test");
  CHECK(std::get<msgs::OperatorCommand>(*parse({{"token", kToken}, {"command", "record_stop"}}).request).command ==
        msgs::OperatorCommand::Kind::kRecordStop);
  // The token: missing, wrong, a prefix, longer, or the server has none.
  CHECK(parse({{"command", "pause"}}).error == "no token (the one printed at start)");
  CHECK(parse({{"token", "f" + kToken.substr(1)}, {"command", "pause"}}).error == "wrong token");
  CHECK(parse({{"token", kToken.substr(0, 31)}, {"command", "pause"}}).error == "wrong token");
  CHECK(parse({{"token", kToken + "0"}, {"command", "pause"}}).error == "wrong token");
  CHECK(parse_request(json{{"token", ""}, {"command", "pause"}}.dump(), "", "test").error == "wrong token");
  // Shape.
  CHECK(parse_request("{not json", kToken, "t").error == "a request is a JSON object");
  CHECK(parse_request("[1]", kToken, "t").error == "a request is a JSON object");
  CHECK_THAT(parse({{"token", kToken}, {"command", "pause"}, {"speed", 3}}).error, Catch::Contains("unknown field 'speed'"));
  CHECK_THAT(parse({{"token", kToken}, {"command", "launch"}}).error, Catch::StartsWith("command: one of pause"));
  CHECK(parse({{"token", kToken}}).error == "a request has either command or mission");
  CHECK(parse({{"token", kToken}, {"command", "pause"}, {"mission", json::object()}}).error ==
        "a request has either command or mission");
  CHECK(parse({{"token", kToken}, {"command", "pause"}, {"reason", 5}}).error == "reason: not a string");
  // Without the token, nothing of the request is named back.
  CHECK(parse({{"token", "x"}, {"speed", 3}}).error == "wrong token");
  // A long reason is cut, not inside a UTF-8 character.
  const auto cut = parse({{"token", kToken}, {"command", "pause"}, {"reason", std::string(199, 'a') + "\u00e9"}});
  REQUIRE(cut.request);
  CHECK(std::get<msgs::OperatorCommand>(*cut.request).reason == std::string(199, 'a'));
}

TEST_CASE("a mission from the page: new, append and cancel, goals checked") {
  auto m = parse({{"token", kToken}, {"mission", {{"id", "m1"}, {"goals", {{150, 118.25}, {10, 20, 1.5}}}}}});
  REQUIRE(m.request);
  const auto& r = std::get<msgs::MissionRequest>(*m.request);
  CHECK(r.mission_id == "m1");
  CHECK(r.kind == msgs::MissionRequest::Kind::kNew);
  REQUIRE(r.goals.size() == 2);
  CHECK(r.goals[0].x == 150);
  CHECK(r.goals[0].y == 118.25);
  CHECK_FALSE(r.goals[0].has_heading);
  CHECK(r.goals[1].has_heading);
  CHECK(r.goals[1].heading == 1.5);
  CHECK(std::get<msgs::MissionRequest>(*parse({{"token", kToken}, {"mission", {{"id", "m1"}, {"kind", "cancel"}}}}).request).kind ==
        msgs::MissionRequest::Kind::kCancel);
  CHECK(std::get<msgs::MissionRequest>(
            *parse({{"token", kToken}, {"mission", {{"id", "m1"}, {"kind", "append"}, {"goals", {{1, 2}}}}}}).request)
            .kind == msgs::MissionRequest::Kind::kAppend);
  auto err = [](const json& mission) { return parse({{"token", kToken}, {"mission", mission}}).error; };
  CHECK(err({{"goals", {{1, 2}}}}) == "mission.id: a string of 1 to 64 characters");
  CHECK(err({{"id", std::string(65, 'a')}, {"goals", {{1, 2}}}}) == "mission.id: a string of 1 to 64 characters");
  CHECK(err({{"id", "m"}, {"kind", "later"}, {"goals", {{1, 2}}}}) == "mission.kind: new, append or cancel");
  CHECK(err({{"id", "m"}, {"kind", 2}, {"goals", {{1, 2}}}}) == "mission.kind: new, append or cancel");
  CHECK(err({{"id", "m"}}) == "mission.goals: 1 to 64 goals");
  CHECK(err({{"id", "m"}, {"goals", json::array()}}) == "mission.goals: 1 to 64 goals");
  CHECK(err({{"id", "m"}, {"goals", std::vector<std::vector<double>>(65, {1.0, 2.0})}}) == "mission.goals: 1 to 64 goals");
  CHECK(err({{"id", "m"}, {"kind", "cancel"}, {"goals", {{1, 2}}}}) == "mission.goals: a cancel has none");
  CHECK(err({{"id", "m"}, {"goals", {{1}}}}) == "mission.goals[0]: [x, y] or [x, y, heading]");
  CHECK(err({{"id", "m"}, {"goals", {{1, 2}, {1, "north"}}}}) == "mission.goals[1]: finite numbers");
  CHECK(err({{"id", "m"}, {"goals", "home"}}) == "mission.goals: an array of [x, y] or [x, y, heading]");
  CHECK(err({{"id", "m"}, {"goals", {{1, 2}}}, {"priority", 1}}) == "mission: unknown field 'priority' (id, kind, goals)");
  // An overflowing number is not JSON to the parser: refused before any field is read.
  const auto overflow = parse_request(R"({"token":")" + kToken + R"(","mission":{"id":"m","goals":[[1e999,2]]}})", kToken, "t");
  CHECK_FALSE(overflow.request);
  CHECK(overflow.error == "a request is a JSON object");
}

TEST_CASE("the scene: the valid trajectory points ahead of the vehicle, the ego's footprint, missing topics left out") {
  msgs::Curvepoints t;
  t.spacing = 0.5;
  for (int i = 0; i < 6; ++i) {
    msgs::CurvePoint p;
    p.x = 10.0 + 0.5 * i;
    p.y = 5.0;
    p.velocity = i;
    t.push_back(p);
  }
  t.car_index = 1;  // point 0 is history
  msgs::Pose pose;
  pose.valid = true;
  pose.pose.position = {10.5, 5.0, 0.0};
  auto vehicle = vehicles::VehicleDescription::load(std::string(ONESTACK_SOURCE_DIR) + "/vehicles/cocar.yaml");
  const json s = json::parse(scene_json({&pose, nullptr, nullptr, &t, nullptr, nullptr, nullptr, &vehicle}, runtime::Time{7}));
  CHECK(s["t"] == 7);
  // 0.5 m spacing: every second point from car_index (1, 3, 5), none of the unused capacity.
  REQUIRE(s["trajectory"].size() == 3);
  CHECK(s["trajectory"][0] == json::array({10.5, 5.0, 1.0}));
  CHECK(s["trajectory"][2] == json::array({12.5, 5.0, 5.0}));
  // Six points from index 1 with step 2 end on the last one; with five the last is added.
  t.num_valid = 5;
  const json s5 = json::parse(scene_json({nullptr, nullptr, nullptr, &t, nullptr, nullptr, nullptr, nullptr}, runtime::Time{0}));
  REQUIRE(s5["trajectory"].size() == 3);  // 1, 3, 4
  CHECK(s5["trajectory"][2][0] == 12.0);
  REQUIRE(s["ego"]["footprint"].size() == 4);
  CHECK(s["ego"]["vehicle"] == vehicle.name);
  const double len = std::hypot(s["ego"]["footprint"][0][0].get<double>() - s["ego"]["footprint"][3][0].get<double>(),
                                s["ego"]["footprint"][0][1].get<double>() - s["ego"]["footprint"][3][1].get<double>());
  CHECK(len == Approx(vehicle.length).margin(0.02));
  CHECK_FALSE(s.contains("objects"));
  CHECK_FALSE(s.contains("mission"));
  pose.valid = false;
  CHECK_FALSE(json::parse(scene_json({&pose, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr}, {}))
                  .contains("ego"));
}

TEST_CASE("the diagnostics tree: grouped by declared stage in pipeline order, each stage at its worst level") {
  runtime::DiagnosticSummary sum;
  auto add = [&](std::string name, std::string stage, runtime::Level level) {
    runtime::DiagnosticStatus d;
    d.name = std::move(name);
    d.level = level;
    d.message = "m";
    d.values = {{"state", "running"}, {"stage", std::move(stage)}};
    sum.components.push_back(d);
  };
  add("sim", "generic", runtime::Level::kWarn);
  add("guard_a", "guard", runtime::Level::kOk);
  add("guard_b", "guard", runtime::Level::kError);
  add("ekf", "localization", runtime::Level::kOk);
  add("pso", "planner", runtime::Level::kStale);
  sum.overall = runtime::Level::kError;
  const json j = json::parse(diagnostics_json(sum));
  CHECK(j["overall"] == "ERROR");
  REQUIRE(j["stages"].size() == 4);
  CHECK(j["stages"][0]["stage"] == "localization");
  CHECK(j["stages"][1]["stage"] == "planner");
  CHECK(j["stages"][1]["level"] == "STALE");
  CHECK(j["stages"][2]["stage"] == "guard");
  CHECK(j["stages"][2]["level"] == "ERROR");
  REQUIRE(j["stages"][2]["components"].size() == 2);
  CHECK(j["stages"][2]["components"][1]["name"] == "guard_b");
  CHECK(j["stages"][2]["components"][1]["values"][0] == json::array({"state", "running"}));
  CHECK(j["stages"][3]["stage"] == "generic");
  CHECK(j["stages"][3]["level"] == "WARN");
}

TEST_CASE("the map for the page: every lanelet's bounds, areas and stop lines") {
  const auto m = map::load_osm_file(std::string(ONESTACK_SOURCE_DIR) + "/configs/maps/town_right.osm");
  const json j = json::parse(map_json(*m));
  REQUIRE(j["lanelets"].size() == m->lanelets.size());
  for (std::size_t i = 0; i < m->lanelets.size(); ++i) {
    CHECK(j["lanelets"][i]["left"].size() == m->polyline(m->lanelets[i].left).size());
    CHECK(j["lanelets"][i]["right"].size() == m->polyline(m->lanelets[i].right).size());
  }
  CHECK(j["lanelets"][0]["left"][0][0] == Approx(m->polyline(m->lanelets[0].left)[0].x).margin(0.005));
  CHECK(j["stop_lines"].size() > 0);
}
