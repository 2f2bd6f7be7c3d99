#include "operator_view.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include <nlohmann/json.hpp>

#include "onestack/topics.hpp"

namespace onestack::plugins::foxglove_ws {
namespace rt = onestack::runtime;
using nlohmann::json;

namespace {

double cm(double v) { return std::isfinite(v) ? std::round(v * 100.0) / 100.0 : 0.0; }
json xy(double x, double y) { return json::array({cm(x), cm(y)}); }
json polyline(const std::vector<msgs::Point2>& pts) {
  json a = json::array();
  for (const auto& p : pts) a.push_back(xy(p.x, p.y));
  return a;
}
std::string dump(const json& j) { return j.dump(-1, ' ', false, json::error_handler_t::replace); }
// At most `n` bytes of `s`, not cutting a UTF-8 sequence.
std::string utf8_prefix(const std::string& s, std::size_t n) {
  if (s.size() <= n) return s;
  while (n > 0 && (static_cast<unsigned char>(s[n]) & 0xC0) == 0x80) --n;
  return s.substr(0, n);
}

const char* class_name(msgs::ObjectClass c) {
  static constexpr const char* kNames[] = {"unknown", "car", "truck", "bus", "bicycle", "motorcycle", "pedestrian", "animal"};
  const auto i = static_cast<std::size_t>(c);
  return i < std::size(kNames) ? kNames[i] : "unknown";
}
const char* mission_state(msgs::MissionStatus::State s) {
  static constexpr const char* kNames[] = {"idle", "planning", "driving", "arrived", "rejected", "failed"};
  const auto i = static_cast<std::size_t>(s);
  return i < std::size(kNames) ? kNames[i] : "unknown";
}

// The stages in the order of the driving pipeline; others follow by name.
int stage_rank(const std::string& s) {
  static const std::vector<std::string> kOrder = {"map", "localization", "perception", "prediction", "mission",
                                                  "maneuver", "planner", "guard", "controller"};
  const auto it = std::find(kOrder.begin(), kOrder.end(), s);
  return it == kOrder.end() ? static_cast<int>(kOrder.size()) : static_cast<int>(it - kOrder.begin());
}

}  // namespace

std::string map_json(const map::LaneletMap& m) {
  json lanelets = json::array();
  for (const auto& l : m.lanelets) {
    lanelets.push_back({{"id", l.id},
                        {"subtype", l.subtype},
                        {"left", polyline(m.polyline(l.left))},
                        {"right", polyline(m.polyline(l.right))}});
  }
  json areas = json::array();
  for (const auto& a : m.areas) areas.push_back({{"id", a.id}, {"subtype", a.subtype}, {"outline", polyline(a.outer_polygon)}});
  json stops = json::array();
  for (const auto& r : m.regulatory)
    if (const auto s = m.stop_line(r)) stops.push_back(json::array({xy(s->first.x, s->first.y), xy(s->second.x, s->second.y)}));
  return dump({{"source", m.source}, {"lanelets", lanelets}, {"areas", areas}, {"stop_lines", stops}});
}

std::string diagnostics_json(const rt::DiagnosticSummary& s) {
  // Grouped by each component's declared stage (the runtime's "stage" value): the worst
  // level of a stage first, its components with message and values below.
  std::map<std::pair<int, std::string>, std::vector<const rt::DiagnosticStatus*>> by_stage;
  for (const auto& c : s.components) {
    std::string stage = "other";
    for (const auto& kv : c.values)
      if (kv.key == "stage" && !kv.value.empty()) stage = kv.value;
    by_stage[{stage_rank(stage), stage}].push_back(&c);
  }
  json stages = json::array();
  for (const auto& [key, members] : by_stage) {
    rt::Level level = rt::Level::kOk;
    json comps = json::array();
    for (const auto* c : members) {
      level = rt::worse(level, c->level);
      json values = json::array();
      for (const auto& kv : c->values) values.push_back(json::array({kv.key, kv.value}));
      comps.push_back({{"name", c->name}, {"level", rt::to_string(c->level)}, {"message", c->message}, {"values", values}});
    }
    stages.push_back({{"stage", key.second}, {"level", rt::to_string(level)}, {"components", comps}});
  }
  json topics = json::array();
  for (const auto& t : s.topics)
    topics.push_back({{"topic", t.topic},
                      {"writer", t.writer},
                      {"level", rt::to_string(t.level)},
                      {"rate_hz", cm(t.rate_hz)},
                      {"message", t.message}});
  return dump({{"t", s.stamp.count()}, {"overall", rt::to_string(s.overall)}, {"stages", stages}, {"topics", topics}});
}

std::string scene_json(const SceneInputs& in, rt::Time now) {
  json scene = {{"t", now.count()}};
  if (const auto* p = in.pose; p && p->valid) {
    const double x = p->pose.position.x, y = p->pose.position.y, yaw = p->pose.orientation.yaw();
    json ego = {{"x", cm(x)}, {"y", cm(y)}, {"yaw", std::round(yaw * 1000.0) / 1000.0}};
    if (in.vehicle) {
      json fp = json::array();
      for (const auto& c : in.vehicle->footprint(x, y, yaw)) fp.push_back(xy(c.x, c.y));
      ego["footprint"] = fp;
      ego["vehicle"] = in.vehicle->name;
    }
    scene["ego"] = ego;
  }
  if (const auto* s = in.state) {
    scene["speed"] = cm(s->speed);
    scene["autonomous"] = s->autonomous;
  }
  if (const auto* o = in.objects) {
    json list = json::array();
    for (const auto& ob : o->objects) {
      json item = {{"id", ob.id},
                   {"class", class_name(ob.classification)},
                   {"x", cm(ob.position.x)},
                   {"y", cm(ob.position.y)},
                   {"yaw", std::round(ob.heading * 1000.0) / 1000.0},
                   {"length", cm(ob.extent.x)},
                   {"width", cm(ob.extent.y)},
                   {"speed", cm(ob.velocity)}};
      // The most probable prediction, at most 12 points of it.
      const msgs::PredictedTrajectory* best = nullptr;
      for (const auto& pr : ob.predictions)
        if (!best || pr.probability > best->probability) best = &pr;
      if (best && !best->points.empty()) {
        json pts = json::array();
        const std::size_t step = std::max<std::size_t>(1, (best->points.size() + 11) / 12);
        for (std::size_t i = 0; i < best->points.size(); i += step) pts.push_back(xy(best->points[i].x, best->points[i].y));
        item["prediction"] = pts;
      }
      list.push_back(std::move(item));
    }
    scene["objects"] = list;
  }
  if (const auto* t = in.trajectory) {
    json pts = json::array();
    // The valid points ahead of the vehicle (from car_index), about one per metre, the last
    // one always (the page draws a line coloured by speed).
    const std::size_t step = std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(1.0 / std::max(t->spacing, 0.05))));
    const std::size_t n = std::min<std::size_t>(t->num_valid, t->points.size());
    const std::size_t first = std::min<std::size_t>(t->car_index, n);
    auto add = [&](std::size_t i) { pts.push_back(json::array({cm(t->points[i].x), cm(t->points[i].y), cm(t->points[i].velocity)})); };
    for (std::size_t i = first; i < n; i += step) add(i);
    if (n > first && (n - 1 - first) % step != 0) add(n - 1);
    scene["trajectory"] = pts;
  }
  if (const auto* a = in.area) scene["area"] = {{"left", polyline(a->left)}, {"right", polyline(a->right)}};
  if (const auto* r = in.route; r && r->has_goal) scene["goal"] = xy(r->goal.x, r->goal.y);
  if (const auto* m = in.mission)
    scene["mission"] = {{"id", m->mission_id},
                        {"state", mission_state(m->state)},
                        {"reason", m->reason},
                        {"goals_reached", m->goals_reached},
                        {"goals_total", m->goals_total},
                        {"remaining_m", cm(m->remaining_m)}};
  return dump(scene);
}

OperatorView::OperatorView(rt::Context& ctx, const std::string& objects, std::optional<vehicles::VehicleDescription> vehicle)
    : vehicle_(std::move(vehicle)) {
  const auto opt = rt::ReaderOptions::latest().as_optional();
  map_ = ctx.reader<map::LaneletMap>(topics::kMap, opt);
  pose_ = ctx.reader<msgs::Pose>(topics::kPose, opt);
  state_ = ctx.reader<msgs::VehicleState>(topics::kVehicleState, opt);
  objects_ = ctx.reader<msgs::ObjectList>(objects, opt);
  trajectory_ = ctx.reader<msgs::Curvepoints>(topics::kGuardedTrajectory, opt);
  area_ = ctx.reader<msgs::DrivingArea>(topics::kDrivingArea, opt);
  route_ = ctx.reader<msgs::Route>(topics::kRoute, opt);
  mission_ = ctx.reader<msgs::MissionStatus>(topics::kMissionStatus, opt);
  diagnostics_ = ctx.reader<rt::DiagnosticSummary>(topics::kDiagnostics, opt);
}

OperatorView::Update OperatorView::poll(rt::Time now) {
  Update u;
  if (auto m = map_->latest_if_new()) u.map = map_json(*m);
  if (auto d = diagnostics_->latest_if_new()) u.diagnostics = diagnostics_json(*d);
  // The scene: the newest of each (latest() does not consume), rebuilt when any is new.
  // At least once a second even when nothing changed: the page tells a quiet stack from a
  // silent server by it.
  bool fresh = !scene_sent_ || now - last_scene_ >= std::chrono::seconds(1);
  fresh |= pose_->latest_if_new() != nullptr;  // each marked seen; latest() below reads the newest
  fresh |= state_->latest_if_new() != nullptr;
  fresh |= objects_->latest_if_new() != nullptr;
  fresh |= trajectory_->latest_if_new() != nullptr;
  fresh |= area_->latest_if_new() != nullptr;
  fresh |= route_->latest_if_new() != nullptr;
  fresh |= mission_->latest_if_new() != nullptr;
  if (!fresh) return u;
  scene_sent_ = true;
  last_scene_ = now;
  const auto pose = pose_->latest();
  const auto state = state_->latest();
  const auto objects = objects_->latest();
  const auto trajectory = trajectory_->latest();
  const auto area = area_->latest();
  const auto route = route_->latest();
  const auto mission = mission_->latest();
  u.scene = scene_json({pose.get(), state.get(), objects.get(), trajectory.get(), area.get(), route.get(), mission.get(),
                        vehicle_ ? &*vehicle_ : nullptr},
                       now);
  return u;
}

Parsed parse_request(std::string_view payload, const std::string& token, const std::string& source) {
  const json j = json::parse(payload, nullptr, false);
  if (j.is_discarded() || !j.is_object()) return {std::nullopt, "a request is a JSON object"};
  // The token first: without it nothing else is looked at (nor named back). Constant time
  // over its length.
  if (!j.contains("token") || !j["token"].is_string()) return {std::nullopt, "no token (the one printed at start)"};
  const std::string given = j["token"];
  unsigned diff = given.size() == token.size() ? 0u : 1u;
  for (std::size_t i = 0; i < token.size(); ++i) diff |= static_cast<unsigned char>(token[i] ^ (i < given.size() ? given[i] : 0));
  if (diff != 0 || token.empty()) return {std::nullopt, "wrong token"};
  for (auto it = j.begin(); it != j.end(); ++it)
    if (it.key() != "token" && it.key() != "command" && it.key() != "mission" && it.key() != "reason")
      return {std::nullopt, "unknown field '" + utf8_prefix(it.key(), 32) + "' (token, command, mission, reason)"};
  std::string reason;
  if (j.contains("reason")) {
    if (!j["reason"].is_string()) return {std::nullopt, "reason: not a string"};
    reason = utf8_prefix(j["reason"].get<std::string>(), 200);
  }
  if (j.contains("command") == j.contains("mission")) return {std::nullopt, "a request has either command or mission"};
  if (j.contains("command")) {
    using K = msgs::OperatorCommand::Kind;
    static const std::map<std::string, K> kKinds = {{"pause", K::kPause}, {"resume", K::kResume}, {"stop", K::kStop},
                                                    {"record_start", K::kRecordStart}, {"record_stop", K::kRecordStop}};
    const auto it = j["command"].is_string() ? kKinds.find(j["command"].get<std::string>()) : kKinds.end();
    if (it == kKinds.end()) return {std::nullopt, "command: one of pause, resume, stop, record_start, record_stop"};
    msgs::OperatorCommand c;
    c.command = it->second;
    c.source = source;
    c.reason = reason.empty() ? "operator page" : reason;
    return {c, ""};
  }
  const json& m = j["mission"];
  if (!m.is_object()) return {std::nullopt, "mission: not an object"};
  for (auto it = m.begin(); it != m.end(); ++it)
    if (it.key() != "id" && it.key() != "kind" && it.key() != "goals")
      return {std::nullopt, "mission: unknown field '" + utf8_prefix(it.key(), 32) + "' (id, kind, goals)"};
  msgs::MissionRequest r;
  if (!m.contains("id") || !m["id"].is_string() || m["id"].get<std::string>().empty() || m["id"].get<std::string>().size() > 64)
    return {std::nullopt, "mission.id: a string of 1 to 64 characters"};
  r.mission_id = m["id"];
  if (m.contains("kind") && !m["kind"].is_string()) return {std::nullopt, "mission.kind: new, append or cancel"};
  const std::string kind = m.contains("kind") ? m["kind"].get<std::string>() : "new";
  if (kind == "new") r.kind = msgs::MissionRequest::Kind::kNew;
  else if (kind == "append") r.kind = msgs::MissionRequest::Kind::kAppend;
  else if (kind == "cancel") r.kind = msgs::MissionRequest::Kind::kCancel;
  else return {std::nullopt, "mission.kind: new, append or cancel"};
  const json goals = m.contains("goals") ? m["goals"] : json::array();
  if (!goals.is_array()) return {std::nullopt, "mission.goals: an array of [x, y] or [x, y, heading]"};
  if (r.kind == msgs::MissionRequest::Kind::kCancel && !goals.empty()) return {std::nullopt, "mission.goals: a cancel has none"};
  if (r.kind != msgs::MissionRequest::Kind::kCancel && (goals.empty() || goals.size() > 64))
    return {std::nullopt, "mission.goals: 1 to 64 goals"};
  for (std::size_t i = 0; i < goals.size(); ++i) {
    const json& g = goals[i];
    const std::string where = "mission.goals[" + std::to_string(i) + "]";
    if (!g.is_array() || g.size() < 2 || g.size() > 3) return {std::nullopt, where + ": [x, y] or [x, y, heading]"};
    for (const auto& v : g)
      if (!v.is_number() || !std::isfinite(v.get<double>())) return {std::nullopt, where + ": finite numbers"};
    msgs::Waypoint w;
    w.x = g[0];
    w.y = g[1];
    if (g.size() == 3) {
      w.heading = g[2];
      w.has_heading = true;
    }
    r.goals.push_back(w);
  }
  return {r, ""};
}

}  // namespace onestack::plugins::foxglove_ws
