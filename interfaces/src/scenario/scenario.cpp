#include "onestack/scenario/scenario.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "onestack/runtime/pipeline_config.hpp"

namespace onestack::scenario {

namespace rt = onestack::runtime;
namespace fs = std::filesystem;

namespace {
struct R {
  std::string file;
  [[noreturn]] void fail(const YAML::Node& n, const std::string& m) const { throw rt::ConfigError(rt::location_of(n, file), m); }
  double num(const YAML::Node& n, const std::string& what, double lo, double hi) const {
    return rt::yaml_number(n, file, what, lo, hi);
  }
  std::string str(const YAML::Node& n, const std::string& what) const { return rt::yaml_string(n, file, what); }
  Pose2 pose(const YAML::Node& n, const std::string& what) const {
    rt::require_map(n, file, what);
    rt::check_keys(n, {"x", "y", "yaw_deg"}, file, what);
    if (!n["x"] || !n["y"]) fail(n, what + " needs x and y");
    Pose2 p{num(n["x"], "x", -1e6, 1e6), num(n["y"], "y", -1e6, 1e6), 0};
    if (n["yaw_deg"]) p.yaw = num(n["yaw_deg"], "yaw_deg", -360, 360) * M_PI / 180;
    return p;
  }
  msgs::Point2 point(const YAML::Node& n, const std::string& what) const {
    rt::require_map(n, file, what);
    rt::check_keys(n, {"x", "y"}, file, what);
    if (!n["x"] || !n["y"]) fail(n, what + " needs x and y");
    return {num(n["x"], "x", -1e6, 1e6), num(n["y"], "y", -1e6, 1e6)};
  }
  std::vector<msgs::Point2> points(const YAML::Node& n, const std::string& what) const {
    if (!n.IsSequence() || n.size() == 0) fail(n, what + " must be a non-empty list of {x, y}");
    std::vector<msgs::Point2> out;
    for (const auto& p : n) out.push_back(point(p, what));
    return out;
  }
};
}  // namespace

std::string LightProgram::state_at(double t) const {
  double cycle = 0;
  for (const auto& p : phases) cycle += p.duration_s;
  if (phases.empty() || cycle <= 0) return "green";
  double u = std::fmod(t + offset_s, cycle);
  if (u < 0) u += cycle;
  for (const auto& p : phases) {
    if (u < p.duration_s) return p.state;
    u -= p.duration_s;
  }
  return phases.back().state;
}

std::string Scenario::light_state(std::int64_t id, double t) const {
  for (const auto& l : lights)
    if (l.regulatory_id == id) return l.state_at(t);
  return default_light;
}

fs::path Scenario::vehicle_file(const std::string& v, const std::vector<fs::path>& extra_dirs) const {
  fs::path p(v);
  if (p.extension() == ".yaml") return p.is_absolute() ? p : (fs::path(file).parent_path() / p).lexically_normal();
  // A name: vehicles/<name>.yaml of the project the scenario lives in, or the install share dir.
  for (fs::path dir = fs::absolute(fs::path(file)).parent_path(); !dir.empty() && dir != dir.root_path(); dir = dir.parent_path())
    if (fs::exists(dir / "vehicles" / (v + ".yaml"))) return dir / "vehicles" / (v + ".yaml");
  for (fs::path dir = fs::absolute(fs::path(file)).parent_path(); !dir.empty() && dir != dir.root_path(); dir = dir.parent_path())
    if (fs::exists(dir / "share" / "onestack" / "vehicles" / (v + ".yaml"))) return dir / "share" / "onestack" / "vehicles" / (v + ".yaml");
  for (const auto& dir : extra_dirs)
    if (fs::exists(dir / (v + ".yaml"))) return dir / (v + ".yaml");
  std::string where;
  for (const auto& dir : extra_dirs) where += ", " + dir.string();
  throw rt::ConfigError({file, 0, 0}, "vehicle '" + v + "' not found (looked for vehicles/" + v + ".yaml above the scenario" + where + ")");
}

Scenario Scenario::load(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw rt::ConfigError({file.string(), 0, 0}, "cannot open scenario file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse(ss.str(), file.string());
}

Scenario Scenario::parse(const std::string& text, const std::string& file) {
  const R r{file};
  const YAML::Node root = rt::load_yaml_string(text, file);
  rt::require_map(root, file, "a scenario file");
  rt::check_keys(root, {"scenario", "description", "map", "rules", "vehicles", "duration_s", "seed", "ego", "actors", "lights",
                        "sensors", "expect"},
                 file, "the scenario file");
  Scenario s;
  s.file = file;
  if (!root["scenario"]) r.fail(root, "the scenario file has no 'scenario' name");
  s.name = r.str(root["scenario"], "scenario");
  if (root["description"]) s.description = r.str(root["description"], "description");
  if (!root["map"]) r.fail(root, "the scenario file has no 'map'");
  s.map = (fs::path(file).parent_path() / r.str(root["map"], "map")).lexically_normal();
  if (root["rules"]) {
    s.rules = r.str(root["rules"], "rules");
    if (s.rules != "de" && s.rules != "gb" && s.rules != "jp") r.fail(root["rules"], "rules: '" + s.rules + "' is not one of de, gb, jp");
  }
  if (const auto v = root["vehicles"]) {
    if (!v.IsSequence() || v.size() == 0) r.fail(v, "vehicles must be a non-empty list");
    for (const auto& x : v) s.vehicles.push_back(r.str(x, "vehicle"));
  } else {
    s.vehicles = {"cocar"};
  }
  if (root["duration_s"]) s.duration_s = r.num(root["duration_s"], "duration_s", 0.1, 3600);
  if (root["seed"]) s.seed = static_cast<std::uint64_t>(r.num(root["seed"], "seed", 0, 1e15));
  const YAML::Node ego = root["ego"];
  if (!ego) r.fail(root, "the scenario file has no 'ego'");
  rt::require_map(ego, file, "ego");
  rt::check_keys(ego, {"start", "start_at", "speed", "goals", "missions", "script", "goal_region"}, file, "ego");
  if (ego["start_at"]) {
    const std::string v = r.str(ego["start_at"], "ego.start_at");
    if (v != "reference" && v != "center") r.fail(ego["start_at"], "ego.start_at: '" + v + "' is not one of reference, center");
    s.ego_start_at_center = v == "center";
  }
  if (const auto gr = ego["goal_region"]) {
    auto one = [&](const YAML::Node& g) {
      rt::require_map(g, file, "a goal region");
      rt::check_keys(g, {"polygons", "time_s", "velocity", "orientation_deg"}, file, "a goal region");
      GoalRegion region;
      if (const auto polys = g["polygons"]) {
        if (!polys.IsSequence()) r.fail(polys, "goal_region.polygons must be a list of point lists");
        for (const auto& poly : polys) {
          region.polygons.push_back(r.points(poly, "goal polygon"));
          const auto& pg = region.polygons.back();
          if (pg.size() < 3) r.fail(poly, "a goal polygon needs at least 3 points");
          double area = 0;
          for (std::size_t i = 0; i < pg.size(); ++i) {
            const auto& a = pg[i];
            const auto& b = pg[(i + 1) % pg.size()];
            area += a.x * b.y - b.x * a.y;
          }
          if (std::abs(area) / 2 < 1e-4) r.fail(poly, "a goal polygon encloses no area");
        }
      }
      auto interval = [&](const char* key, double lo, double hi, bool& has, double& a, double& b) {
        const auto n = g[key];
        if (!n) return;
        if (!n.IsSequence() || n.size() != 2) r.fail(n, std::string(key) + " must be [low, high]");
        a = r.num(n[0], key, lo, hi);
        b = r.num(n[1], key, lo, hi);
        if (b < a) r.fail(n, std::string(key) + ": high is below low");
        has = true;
      };
      interval("time_s", 0, 1e5, region.has_time, region.time_lo, region.time_hi);
      interval("velocity", -100, 100, region.has_velocity, region.velocity_lo, region.velocity_hi);
      interval("orientation_deg", -720, 720, region.has_orientation, region.orientation_lo, region.orientation_hi);
      region.orientation_lo *= M_PI / 180;
      region.orientation_hi *= M_PI / 180;
      if (region.polygons.empty() && !region.has_time && !region.has_velocity && !region.has_orientation)
        r.fail(g, "a goal region needs polygons, time_s, velocity or orientation_deg");
      s.goal_regions.push_back(std::move(region));
    };
    if (gr.IsSequence())
      for (const auto& g : gr) one(g);
    else
      one(gr);
  }
  if (!ego["start"]) r.fail(ego, "ego has no 'start'");
  s.ego_start = r.pose(ego["start"], "ego.start");
  if (ego["speed"]) s.ego_speed = r.num(ego["speed"], "ego.speed", 0, 50);
  if (!ego["goals"]) r.fail(ego, "ego has no 'goals'");
  s.goals = r.points(ego["goals"], "ego.goals");
  if (const auto ms = ego["missions"]) {
    if (!ms.IsSequence() || ms.size() == 0) r.fail(ms, "ego.missions must be a non-empty list of requests");
    for (const auto& m : ms) {
      rt::require_map(m, file, "a mission request");
      rt::check_keys(m, {"at_s", "id", "kind", "goals", "expect"}, file, "a mission request");
      if (!m["at_s"]) r.fail(m, "a mission request needs at_s");
      MissionEvent e;
      e.at_s = r.num(m["at_s"], "at_s", 0, 3600);
      e.id = m["id"] ? r.str(m["id"], "id") : s.name;
      if (m["kind"]) e.kind = r.str(m["kind"], "kind");
      if (e.kind != "new" && e.kind != "append" && e.kind != "cancel")
        r.fail(m["kind"], "kind: '" + e.kind + "' is not one of new, append, cancel");
      if (e.kind == "cancel") {
        if (m["goals"]) r.fail(m["goals"], "a cancel has no goals");
      } else {
        if (!m["goals"]) r.fail(m, "a " + e.kind + " request needs goals");
        e.goals = r.points(m["goals"], "goals");
      }
      if (m["expect"]) {
        e.expect = r.str(m["expect"], "expect");
        if (e.expect != "accepted" && e.expect != "rejected")
          r.fail(m["expect"], "expect: '" + e.expect + "' is not one of accepted, rejected");
      }
      if (!s.missions.empty() && e.at_s < s.missions.back().at_s) r.fail(m["at_s"], "ego.missions must be in time order");
      s.missions.push_back(std::move(e));
    }
  }
  if (const auto script = ego["script"]) {
    if (!script.IsSequence() || script.size() == 0) r.fail(script, "ego.script must be a non-empty list of segments");
    for (const auto& g : script) {
      rt::require_map(g, file, "a script segment");
      rt::check_keys(g, {"duration_s", "accel", "jerk", "yaw_rate", "yaw_accel"}, file, "a script segment");
      if (!g["duration_s"]) r.fail(g, "a script segment needs duration_s");
      ScriptSegment seg;
      seg.duration_s = r.num(g["duration_s"], "duration_s", 0.01, 3600);
      if (g["accel"]) seg.has_accel = true, seg.accel = r.num(g["accel"], "accel", -20, 20);
      if (g["jerk"]) seg.jerk = r.num(g["jerk"], "jerk", -100, 100);
      if (g["yaw_rate"]) seg.has_yaw_rate = true, seg.yaw_rate = r.num(g["yaw_rate"], "yaw_rate", -5, 5);
      if (g["yaw_accel"]) seg.yaw_accel = r.num(g["yaw_accel"], "yaw_accel", -20, 20);
      s.ego_script.push_back(seg);
    }
  }
  if (const auto actors = root["actors"]) {
    if (!actors.IsSequence()) r.fail(actors, "actors must be a list");
    for (const auto& a : actors) {
      rt::require_map(a, file, "an actor");
      rt::check_keys(a, {"id", "type", "start", "path", "goals", "speed", "initial_speed", "trigger_s", "trigger_ego_within_m",
                                "length", "width", "height", "idm", "brake", "lane_change", "mobil", "yields", "trajectory", "class"}, file,
                     "an actor");
      Actor x;
      if (!a["id"] || !a["type"]) r.fail(a, "an actor needs id and type");
      x.id = r.str(a["id"], "actor id");
      const std::string type = r.str(a["type"], "actor type");
      if (type == "parked_car") x.type = Actor::Type::kParkedCar;
      else if (type == "vehicle") x.type = Actor::Type::kVehicle;
      else if (type == "pedestrian") x.type = Actor::Type::kPedestrian, x.length = 0.6, x.width = 0.6, x.height = 1.8;
      else if (type == "static_object") x.type = Actor::Type::kStaticObject, x.length = 0.5, x.width = 0.5, x.height = 1.0;
      else if (type == "cyclist") x.type = Actor::Type::kCyclist, x.length = 1.8, x.width = 0.7, x.height = 1.7, x.speed = 5;
      else if (type == "replay") x.type = Actor::Type::kReplay;
      else r.fail(a["type"], "actor type: '" + type + "' is not one of parked_car, vehicle, pedestrian, static_object, cyclist, replay");
      const bool moving = x.type == Actor::Type::kVehicle || x.type == Actor::Type::kCyclist;
      if (x.type != Actor::Type::kReplay && (a["trajectory"] || a["class"]))
        r.fail(a["trajectory"] ? a["trajectory"] : a["class"], "trajectory and class are for replay actors");
      if (a["trigger_ego_within_m"] && (x.type == Actor::Type::kParkedCar || x.type == Actor::Type::kStaticObject || x.type == Actor::Type::kReplay))
        r.fail(a["trigger_ego_within_m"], "trigger_ego_within_m is for vehicles, cyclists and pedestrians");
      if (x.type == Actor::Type::kReplay) {
        const auto tr = a["trajectory"];
        if (!tr || !tr.IsSequence() || tr.size() == 0) r.fail(a, "replay actor '" + x.id + "' needs a trajectory");
        for (const auto& st : tr) {
          rt::require_map(st, file, "a trajectory state");
          rt::check_keys(st, {"t", "x", "y", "yaw_deg", "v"}, file, "a trajectory state");
          if (!st["t"] || !st["x"] || !st["y"]) r.fail(st, "a trajectory state needs t, x and y");
          Actor::State q;
          q.t = r.num(st["t"], "t", 0, 1e5);
          q.x = r.num(st["x"], "x", -1e6, 1e6);
          q.y = r.num(st["y"], "y", -1e6, 1e6);
          if (st["yaw_deg"]) q.yaw = r.num(st["yaw_deg"], "yaw_deg", -720, 720) * M_PI / 180;
          if (st["v"]) q.v = r.num(st["v"], "v", -100, 100);
          if (!x.trajectory.empty() && q.t <= x.trajectory.back().t) r.fail(st["t"], "trajectory times must increase");
          x.trajectory.push_back(q);
        }
        if (a["class"]) {
          x.replay_class = r.str(a["class"], "class");
          static const char* kClasses[] = {"car", "truck", "bus", "motorcycle", "bicycle", "pedestrian", "unknown"};
          if (std::find(std::begin(kClasses), std::end(kClasses), x.replay_class) == std::end(kClasses))
            r.fail(a["class"], "class: '" + x.replay_class + "' is not one of car, truck, bus, motorcycle, bicycle, pedestrian, unknown");
        }
        const auto& f = x.trajectory.front();
        x.start = {f.x, f.y, f.yaw};
      } else if (x.type != Actor::Type::kPedestrian) {
        if (!a["start"]) r.fail(a, "actor '" + x.id + "' needs a start pose");
        x.start = r.pose(a["start"], "actor start");
      }
      if (x.type == Actor::Type::kPedestrian) {
        if (!a["path"]) r.fail(a, "pedestrian '" + x.id + "' needs a path");
        x.path = r.points(a["path"], "actor path");
        x.start = {x.path.front().x, x.path.front().y, 0};
      }
      if (moving) {
        if (!a["goals"]) r.fail(a, type + " '" + x.id + "' needs goals");
        x.path = r.points(a["goals"], "actor goals");
      }
      if (a["speed"]) x.speed = r.num(a["speed"], "speed", 0, 50);
      if (a["initial_speed"]) {
        if (!moving) r.fail(a["initial_speed"], "initial_speed is for vehicles and cyclists");
        x.initial_speed = r.num(a["initial_speed"], "initial_speed", 0, 50);
      }
      if (a["trigger_s"]) x.trigger_s = r.num(a["trigger_s"], "trigger_s", 0, 3600);
      if (a["trigger_ego_within_m"]) x.trigger_ego_within_m = r.num(a["trigger_ego_within_m"], "trigger_ego_within_m", 0.1, 1000);
      auto flag = [&](const char* key, bool& out) {
        if (!a[key]) return;
        const std::string v = r.str(a[key], key);
        if (v != "true" && v != "false") r.fail(a[key], std::string(key) + " must be true or false");
        out = v == "true";
      };
      flag("mobil", x.mobil);
      flag("yields", x.yields);
      if (const auto b = a["brake"]) {
        if (!moving) r.fail(b, "brake is for vehicles and cyclists");
        rt::require_map(b, file, "brake");
        rt::check_keys(b, {"at_s", "decel"}, file, "brake");
        if (!b["at_s"] || !b["decel"]) r.fail(b, "brake needs at_s and decel");
        x.brake_at_s = r.num(b["at_s"], "at_s", 0, 3600);
        x.brake_decel = r.num(b["decel"], "decel", 0.5, 12);
      }
      if (const auto lc = a["lane_change"]) {
        if (!moving) r.fail(lc, "lane_change is for vehicles and cyclists");
        rt::require_map(lc, file, "lane_change");
        rt::check_keys(lc, {"at_s", "to"}, file, "lane_change");
        if (!lc["at_s"] || !lc["to"]) r.fail(lc, "lane_change needs at_s and to");
        x.lane_change_at_s = r.num(lc["at_s"], "at_s", 0, 3600);
        const std::string to = r.str(lc["to"], "to");
        if (to != "left" && to != "right") r.fail(lc["to"], "lane_change.to: '" + to + "' is not one of left, right");
        x.lane_change_to = to == "left" ? 1 : -1;
      }
      if (a["length"]) x.length = r.num(a["length"], "length", 0.1, 30);
      if (a["width"]) x.width = r.num(a["width"], "width", 0.1, 5);
      if (a["height"]) x.height = r.num(a["height"], "height", 0.1, 6);
      if (const auto idm = a["idm"]) {
        rt::require_map(idm, file, "idm");
        rt::check_keys(idm, {"time_gap_s", "min_gap_m", "accel", "decel"}, file, "idm");
        if (idm["time_gap_s"]) x.idm_time_gap = r.num(idm["time_gap_s"], "time_gap_s", 0.1, 10);
        if (idm["min_gap_m"]) x.idm_min_gap = r.num(idm["min_gap_m"], "min_gap_m", 0, 50);
        if (idm["accel"]) x.idm_accel = r.num(idm["accel"], "accel", 0.1, 10);
        if (idm["decel"]) x.idm_decel = r.num(idm["decel"], "decel", 0.1, 10);
      }
      for (const auto& other : s.actors)
        if (other.id == x.id) r.fail(a["id"], "actor id '" + x.id + "' is used twice");
      s.actors.push_back(x);
    }
  }
  if (const auto sn = root["sensors"]) {
    rt::require_map(sn, file, "sensors");
    rt::check_keys(sn, {"gnss_outages_s", "gnss_float_s", "gnss_float_noise_m", "odometry_speed_scale", "odometry_yaw_rate_bias"},
                   file, "sensors");
    auto windows = [&](const char* key, std::vector<double>& out) {
      const auto n = sn[key];
      if (!n) return;
      if (!n.IsSequence() || n.size() % 2) r.fail(n, std::string(key) + " must be a list of start, end pairs");
      for (const auto& v : n) out.push_back(r.num(v, key, 0, 1e5));
      for (std::size_t i = 0; i + 1 < out.size(); i += 2)
        if (out[i + 1] <= out[i]) r.fail(n, std::string(key) + ": each window must end after it starts");
    };
    windows("gnss_outages_s", s.sensors.gnss_outages_s);
    windows("gnss_float_s", s.sensors.gnss_float_s);
    if (sn["gnss_float_noise_m"]) s.sensors.gnss_float_noise_m = r.num(sn["gnss_float_noise_m"], "gnss_float_noise_m", 0, 20);
    if (sn["odometry_speed_scale"]) s.sensors.odometry_speed_scale = r.num(sn["odometry_speed_scale"], "odometry_speed_scale", 0.8, 1.2);
    if (sn["odometry_yaw_rate_bias"])
      s.sensors.odometry_yaw_rate_bias = r.num(sn["odometry_yaw_rate_bias"], "odometry_yaw_rate_bias", -0.1, 0.1);
  }
  if (const auto lights = root["lights"]) {
    rt::require_map(lights, file, "lights");
    rt::check_keys(lights, {"default", "programs"}, file, "lights");
    auto state = [&](const YAML::Node& n) {
      const std::string v = r.str(n, "light state");
      if (v != "red" && v != "amber" && v != "green" && v != "red_amber")
        r.fail(n, "light state: '" + v + "' is not one of red, amber, green, red_amber");
      return v;
    };
    if (lights["default"]) s.default_light = state(lights["default"]);
    if (const auto progs = lights["programs"]) {
      if (!progs.IsSequence()) r.fail(progs, "lights.programs must be a list");
      for (const auto& p : progs) {
        rt::require_map(p, file, "a light program");
        rt::check_keys(p, {"id", "offset_s", "phases"}, file, "a light program");
        LightProgram lp;
        lp.regulatory_id = static_cast<std::int64_t>(r.num(p["id"], "id", 0, 9.2e18));
        if (p["offset_s"]) lp.offset_s = r.num(p["offset_s"], "offset_s", -3600, 3600);
        if (!p["phases"] || !p["phases"].IsSequence()) r.fail(p, "a light program needs a list of phases");
        for (const auto& ph : p["phases"]) {
          rt::require_map(ph, file, "a phase");
          rt::check_keys(ph, {"state", "duration_s"}, file, "a phase");
          lp.phases.push_back({state(ph["state"]), r.num(ph["duration_s"], "duration_s", 0.1, 3600)});
        }
        s.lights.push_back(lp);
      }
    }
  }
  if (const auto e = root["expect"]) {
    rt::require_map(e, file, "expect");
    rt::check_keys(e, {"min_score", "must_complete", "reference_progress_m", "waive"}, file, "expect");
    if (e["min_score"]) s.min_score = r.num(e["min_score"], "min_score", 0, 1);
    if (e["reference_progress_m"]) s.reference_progress_m = r.num(e["reference_progress_m"], "reference_progress_m", 0.1, 1e5);
    if (const auto w = e["waive"]) {
      rt::require_map(w, file, "expect.waive");
      rt::check_keys(w, {"metric", "reason"}, file, "expect.waive");
      if (!w["metric"] || !w["reason"]) r.fail(w, "expect.waive needs a metric and a written reason");
      s.waive_metric = r.str(w["metric"], "waive metric");
      static const char* kMetrics[] = {"no_ego_at_fault_collisions", "drivable_area_compliance", "driving_direction_compliance",
                                       "ego_is_making_progress", "no_red_light_violation", "ego_progress",
                                       "time_to_collision_within_bound", "speed_limit_compliance", "ego_is_comfortable"};
      if (std::find(std::begin(kMetrics), std::end(kMetrics), s.waive_metric) == std::end(kMetrics))
        r.fail(w["metric"], "waive metric: '" + s.waive_metric +
                                "' is not one of no_ego_at_fault_collisions, drivable_area_compliance, driving_direction_compliance, "
                                "ego_is_making_progress, no_red_light_violation, ego_progress, time_to_collision_within_bound, "
                                "speed_limit_compliance, ego_is_comfortable");
      s.waive_reason = r.str(w["reason"], "waive reason");
      if (s.waive_reason.size() < 10) r.fail(w["reason"], "expect.waive.reason must say why (at least 10 characters)");
    }
    if (e["must_complete"]) {
      const std::string v = r.str(e["must_complete"], "must_complete");
      if (v != "true" && v != "false") r.fail(e["must_complete"], "must_complete must be true or false");
      s.must_complete = v == "true";
    }
  }
  return s;
}

}  // namespace onestack::scenario
