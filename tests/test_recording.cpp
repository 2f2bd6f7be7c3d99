// The trip recorder, bag tools and replay (docs/recording.md).
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <map>

#include <nlohmann/json.hpp>

#include "onestack/dds/convert.hpp"
#include "onestack/dds/schema.hpp"
#include "onestack/mcap/reader.hpp"
#include "onestack/mcap/writer.hpp"
#include "onestack/runtime/scheduler.hpp"
#include "onestack/topics.hpp"
#include "test_support.hpp"

using namespace onestack;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("onestack_rec_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// The example stage chain (pose 50 Hz -> planner -> guard -> controller) plus `extra`.
std::string chain(const std::string& extra) {
  return "pipeline: rec\nclock: simulated\nscheduler: {mode: deterministic}\nlog_level: warn\ncomponents:\n"
         "  - {name: localization, component: example_pose_source, params: {speed: 5.0}}\n"
         "  - {name: planner, component: example_line_planner}\n"
         "  - {name: guard, component: example_speed_cap_guard}\n"
         "  - {name: controller, component: example_echo_controller}\n" +
         extra;
}

struct RunResult {
  std::map<std::string, std::uint64_t> published;
  runtime::DiagnosticSummary diagnostics;
};

RunResult run(const std::string& yaml, double seconds, const fs::path& dir) {
  runtime::PluginRegistry reg;
  test::load_project_plugins(reg);
  runtime::Pipeline p(runtime::PipelineConfig::parse(yaml, (dir / "rec.yaml").string()), reg);
  topics::apply_topic_table(p);
  runtime::make_scheduler(p.config().scheduler)->run(p, runtime::from_seconds(seconds));
  RunResult r;
  for (auto* t : p.topics()) r.published[t->name()] = t->stats().published;
  r.diagnostics = p.diagnostics(p.clock().now());
  return r;
}

struct FileContent {
  mcap::ScanResult scan;
  std::map<std::string, std::vector<std::uint64_t>> times;  // by channel topic
  std::map<std::string, std::map<std::string, std::string>> metadata;
};

FileContent read(const fs::path& f) {
  FileContent c;
  mcap::Reader r(f);
  c.scan = r.scan([&](const mcap::MessageView& m) {
    c.times[m.channel->topic].push_back(m.log_time);
    c.metadata[m.channel->topic] = m.channel->metadata;
  });
  return c;
}

const runtime::DiagnosticStatus* status_of(const runtime::DiagnosticSummary& s, const std::string& name) {
  for (const auto& c : s.components)
    if (c.name == name) return &c;
  return nullptr;
}

// A recording of operator commands at the given times (s), for mcap_player to send.
void write_commands(const fs::path& file, const std::vector<std::pair<double, msgs::OperatorCommand::Kind>>& cmds) {
  mcap::Writer w(file, {});
  const auto* type = dds::find_type("onestack_msgs/msg/OperatorCommand");
  const auto s = w.add_schema(std::string(type->ros_name), "ros2msg", dds::ros2msg_schema(type->ros_name));
  const auto ch = w.add_channel(s, "/operator/command", "cdr", {{"onestack_topic", "operator/command"}});
  dds::CdrCodec codec(*type);
  for (const auto& [t, kind] : cmds) {
    msgs::OperatorCommand c;
    c.stamp = runtime::from_seconds(t);
    c.command = kind;
    c.source = "test";
    auto sample = dds::to_dds(c);
    std::vector<std::uint8_t> bytes;
    REQUIRE(codec.encode(&sample, bytes));
    const auto ns = static_cast<std::uint64_t>(c.stamp.count());
    w.write(ch, ns, ns, bytes.data(), bytes.size());
  }
  w.close();
}

}  // namespace

TEST_CASE("the recorder writes every publication at its publication time, in the edge's forms") {
  const auto dir = scratch("all");
  const auto r = run(chain("  - {name: rec, component: mcap_recorder, params: {file: trip.mcap, on_full: wait, "
                           "topics: [localization/pose, planning/trajectory, control/command]}}\n"),
                     3.0, dir);
  const auto f = read(dir / "trip.mcap");
  CHECK(f.scan.complete);
  REQUIRE(r.published.at("localization/pose") > 100);
  // A pose is three channels, as on the DDS edge.
  for (const char* ch : {"/localization/pose", "/localization/odometry", "/tf"})
    CHECK(f.times.at(ch).size() == r.published.at("localization/pose"));
  CHECK(f.times.at("/planning/trajectory").size() == r.published.at("planning/trajectory"));
  CHECK(f.times.at("/control/command").size() == r.published.at("control/command"));
  // Publication times: the pose source runs at 50 Hz from t = 0.
  const auto& t = f.times.at("/localization/pose");
  for (std::size_t i = 0; i < t.size(); ++i) CHECK(t[i] == 20'000'000u * i);
  CHECK(f.metadata.at("/localization/pose").at("onestack_topic") == "localization/pose");
  CHECK(f.metadata.at("/localization/pose").at("writer") == "localization");
  CHECK(f.metadata.at("/localization/odometry").count("reference") == 1);
  const auto* s = status_of(r.diagnostics, "rec");
  REQUIRE(s);
  CHECK(s->level == runtime::Level::kOk);
  fs::remove_all(dir);
}

TEST_CASE("record_stop closes the file with its summary, record_start begins the next, rotation by time") {
  const auto dir = scratch("control");
  write_commands(dir / "commands.mcap",
                 {{0.5, msgs::OperatorCommand::Kind::kRecordStop}, {1.0, msgs::OperatorCommand::Kind::kRecordStart}});
  // The player sends the commands; the guard must not hold the vehicle for them.
  const auto r = run(chain("  - {name: operator, component: mcap_player, params: {file: commands.mcap, topics: [operator/command]}}\n"
                           "  - {name: rec, component: mcap_recorder, params: {file: trip.mcap, on_full: wait, "
                           "topics: [localization/pose, control/command]}}\n"),
                     2.0, dir);
  const auto first = read(dir / "trip.mcap"), second = read(dir / "trip_001.mcap");
  CHECK(first.scan.complete);  // closed at the stop, summary and all
  CHECK(second.scan.complete);
  REQUIRE_FALSE(first.times.at("/localization/pose").empty());
  // The stop at 0.5 s comes before the pose published then (the recorder reads commands first).
  CHECK(first.times.at("/localization/pose").back() == 480'000'000u);
  CHECK(second.times.at("/localization/pose").front() >= 1'000'000'000u);
  CHECK(second.times.at("/localization/pose").back() == 2'000'000'000u);
  // Nothing between the stop and the start; everything else is in one of them.
  CHECK(first.times.at("/localization/pose").size() + second.times.at("/localization/pose").size() ==
        r.published.at("localization/pose") - 25);  // 0.5 .. 0.98 s: 25 poses at 50 Hz
  CHECK_FALSE(fs::exists(dir / "trip_002.mcap"));

  // Rotation every 0.5 s of log time: 0-0.48, 0.5-0.98, 1-1.48, 1.5-1.98, 2.0.
  const auto r2 = run(chain("  - {name: rec, component: mcap_recorder, params: {file: rot.mcap, on_full: wait, "
                            "max_file_duration: 0.5, topics: [localization/pose]}}\n"),
                      2.0, dir);
  std::size_t total = 0;
  for (const char* name : {"rot.mcap", "rot_001.mcap", "rot_002.mcap", "rot_003.mcap", "rot_004.mcap"}) {
    INFO(name);
    const auto c = read(dir / name);
    CHECK(c.scan.complete);
    total += c.times.at("/localization/pose").size();
  }
  CHECK_FALSE(fs::exists(dir / "rot_005.mcap"));
  CHECK(total == r2.published.at("localization/pose"));
  fs::remove_all(dir);
}

TEST_CASE("recording: false waits for record_start, a stop never overwrites: the next start takes the next free name") {
  const auto dir = scratch("wait");
  std::ofstream(dir / "trip.mcap") << "an earlier trip";
  write_commands(dir / "commands.mcap", {{1.0, msgs::OperatorCommand::Kind::kRecordStart}});
  run(chain("  - {name: operator, component: mcap_player, params: {file: commands.mcap, topics: [operator/command]}}\n"
            "  - {name: rec, component: mcap_recorder, params: {file: trip.mcap, on_full: wait, recording: false, "
            "topics: [localization/pose]}}\n"),
      2.0, dir);
  std::ifstream earlier(dir / "trip.mcap");
  CHECK(std::string((std::istreambuf_iterator<char>(earlier)), {}) == "an earlier trip");
  const auto f = read(dir / "trip_001.mcap");
  CHECK(f.scan.complete);
  REQUIRE(f.times.at("/localization/pose").size() == 51);  // 1.0 .. 2.0 s at 50 Hz
  CHECK(f.times.at("/localization/pose").front() == 1'000'000'000u);
  fs::remove_all(dir);
}

TEST_CASE("recorder errors: bad topics and files are refused by name, a file that cannot be written is an ERROR status") {
  const auto dir = scratch("bad");
  auto refused = [&](const std::string& params, const std::string& why) {
    INFO(params);
    CHECK_THROWS_WITH(run(chain("  - {name: rec, component: mcap_recorder, params: " + params + "}\n"), 0.1, dir),
                      Catch::Contains(why));
  };
  refused("{topics: [no/such/topic]}", "no/such/topic");
  refused("{topics: [sensors/imu]}", "has no DDS form");
  refused("{topics: [control/command, control/command]}", "named twice");
  refused("{topics: []}", "nothing to record");
  refused("{file: trip.bag, topics: [control/command]}", "does not end in .mcap");
  refused("{topics: [control/command], metadata: [novalue]}", "not key=value");
  // wait holds the step: only in simulated time.
  {
    std::string yaml = chain("  - {name: rec, component: mcap_recorder, params: {on_full: wait, topics: [control/command]}}\n");
    yaml.replace(yaml.find("clock: simulated"), 16, "clock: system");
    yaml.replace(yaml.find("mode: deterministic"), 19, "mode: realtime");
    const auto r = run(yaml, 0.3, dir);  // start() fails: the component is in ERROR, the rest runs
    const auto* s = status_of(r.diagnostics, "rec");
    REQUIRE(s);
    CHECK(s->level == runtime::Level::kError);
    CHECK_THAT(s->message, Catch::Contains("simulated time only"));
  }
  CHECK_THROWS_WITH(run(chain("  - {name: p, component: mcap_player, params: {file: none.mcap, topics: [localization/pose]}}\n"), 0.1,
                        dir),
                    Catch::Contains("none.mcap"));
  // A path under a regular file cannot be opened: the pipeline runs on, the status says why.
  std::ofstream(dir / "plain") << "x";
  const auto r = run(chain("  - {name: rec, component: mcap_recorder, params: {file: plain/trip.mcap, on_full: wait, "
                           "topics: [control/command]}}\n"),
                     1.0, dir);
  const auto* s = status_of(r.diagnostics, "rec");
  REQUIRE(s);
  CHECK(s->level == runtime::Level::kError);
  CHECK_THAT(s->message, Catch::Contains("plain/trip.mcap"));
  CHECK(r.published.at("control/command") >= 49);  // the stack drove on
  fs::remove_all(dir);
}

TEST_CASE("a recorded scenario run: the same run, bag info on it, replayed equal, a swapped controller diffed") {
  const auto dir = scratch("scenario");
  const std::string scenario = (test::source_dir() / "configs/scenarios/slower_lead.yaml").string();
  const auto plain = test::run_onestack("scenario run \"" + scenario + "\" --vehicle cocar --out \"" + (dir / "a").string() + "\"");
  const auto rec = test::run_onestack("scenario run \"" + scenario + "\" --vehicle cocar --record --out \"" + (dir / "b").string() + "\"");
  REQUIRE(fs::exists(dir / "b/slower_lead/cocar/trip.mcap"));
  // Recording changes nothing in the run.
  std::ifstream ra(dir / "a/slower_lead/cocar/result.json"), rb(dir / "b/slower_lead/cocar/result.json");
  CHECK(json::parse(ra) == json::parse(rb));

  const auto trip = dir / "b/slower_lead/cocar/trip.mcap";
  const auto info = test::run_onestack("bag info \"" + trip.string() + "\" --json");
  REQUIRE(info.exit_code == 0);
  const auto j = json::parse(info.out);
  CHECK(j["complete"] == true);
  std::map<std::string, json> by_topic;
  for (const auto& c : j["channels"]) by_topic[c["topic"]] = c;
  for (const char* t : {"/sensors/lidar_0", "/sensors/lidar_4", "/localization/pose", "/vehicle/state", "/perception/objects",
                        "/perception/costmap", "/planning/trajectory", "/guards/trajectory", "/control/command", "/map/info"}) {
    INFO(t);
    REQUIRE(by_topic.count(t));
    CHECK(by_topic[t]["messages"].get<int>() > 0);
  }
  CHECK(by_topic["/control/command"]["rate_hz"].get<double>() == Approx(50).epsilon(0.01));
  CHECK(by_topic["/control/command"]["writer"] == "controller");
  // The clouds' mounts, so that a viewer can place them; how the file was made.
  REQUIRE(by_topic.count("/tf_static"));
  CHECK(by_topic["/tf_static"]["messages"] == 5);  // one per LiDAR of the car
  CHECK(j["metadata"]["onestack"]["vehicle"] == "cocar");
  CHECK(j["metadata"]["onestack"]["clock"] == "simulated");
  CHECK(j["metadata"]["onestack"]["start_ns"] == "0");
  const auto echo = test::run_onestack("bag echo \"" + trip.string() + "\" control/command --limit 3");
  CHECK(echo.exit_code == 0);
  CHECK(std::count(echo.out.begin(), echo.out.end(), '\n') == 3);
  CHECK_THAT(echo.out, Catch::Contains("\"topic\":\"/control/command\""));

  const std::string pipeline = (test::source_dir() / "configs/closed_loop.yaml").string();
  // The file names its pipeline, scenario and vehicle: nothing else is needed.
  const auto replay = test::run_onestack("replay \"" + trip.string() + "\" --json --out \"" + (dir / "r1").string() + "\"");
  INFO(replay.err);
  REQUIRE(replay.exit_code == 0);
  const auto rj = json::parse(replay.out);
  CHECK(rj["equal"] == true);
  std::set<std::string> fed(rj["fed"].begin(), rj["fed"].end());
  CHECK(fed == std::set<std::string>{"localization/pose", "mission/request", "sensors/lidar/0", "sensors/lidar/1", "sensors/lidar/2",
                                     "sensors/lidar/3", "sensors/lidar/4", "vehicle/state"});
  std::size_t compared = 0;
  for (const auto& t : rj["topics"]) {
    INFO(t.dump());
    CHECK(t["equal"] == true);
    CHECK(t["recorded"] == t["replayed"]);
    compared += t["recorded"].get<std::size_t>();
  }
  CHECK(compared > 5000);

  // The same recording through another controller: its commands differ, nothing upstream.
  const auto swapped = dir / "swapped.yaml";
  {
    std::string text = test::read_text(pipeline);
    REQUIRE(test::replace_first(text, "component: pure_pursuit", "component: trajectory_controller"));
    test::write_pipeline_copy(text, swapped);  // relative paths of the template resolve from configs/
  }
  const auto diff = test::run_onestack("replay \"" + trip.string() + "\" --pipeline \"" + swapped.string() + "\" --scenario \"" +
                                       scenario + "\" --vehicle cocar --json --out \"" + (dir / "r1").string() + "\"");  // the same folder again
  INFO(diff.err);
  CHECK(diff.exit_code == 1);
  const auto dj = json::parse(diff.out);
  CHECK(dj["equal"] == false);
  for (const auto& t : dj["topics"]) {
    INFO(t.dump());
    if (t["topic"] == "/control/command") {
      CHECK(t["equal"] == false);
      CHECK(t["why"] == "payload differs");
    } else {
      CHECK(t["equal"] == true);
    }
  }
  CHECK(fs::exists(dir / "r1/diff.json"));
  CHECK_FALSE(fs::exists(dir / "r1/replay_001.mcap"));  // the earlier replay's file was replaced, not kept beside
  fs::remove_all(dir);
}

TEST_CASE("bag and replay refuse bad input with the reason") {
  const auto dir = scratch("badbag");
  std::ofstream(dir / "x.mcap") << "not mcap";
  auto r = test::run_onestack("bag info \"" + (dir / "x.mcap").string() + "\"");
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.err, Catch::Contains("not an MCAP file"));
  r = test::run_onestack("bag info \"" + (dir / "none.mcap").string() + "\"");
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.err, Catch::Contains("none.mcap"));
  r = test::run_onestack("replay \"" + (dir / "x.mcap").string() + "\"");
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.err, Catch::Contains("not an MCAP file"));
  write_commands(dir / "cmd.mcap", {{0.1, msgs::OperatorCommand::Kind::kPause}});
  r = test::run_onestack("replay \"" + (dir / "cmd.mcap").string() + "\"");  // not mcap_recorder's: no metadata
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.err, Catch::Contains("names no pipeline: give --pipeline"));
  r = test::run_onestack("bag echo \"" + (dir / "cmd.mcap").string() + "\" /operator/command");
  CHECK(r.exit_code == 0);
  CHECK_THAT(r.out, Catch::Contains("\"source\":\"test\""));
  r = test::run_onestack("bag echo \"" + (dir / "cmd.mcap").string() + "\" /nothing");
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.err, Catch::Contains("no channel '/nothing'"));
  // A cut file: info reads what is complete and says it is not.
  {
    mcap::WriterOptions o;
    o.chunk_size = 64;
    mcap::Writer w(dir / "cut.mcap", o);
    const auto s = w.add_schema("std_msgs/msg/String", "ros2msg", "string data\n");
    const auto c = w.add_channel(s, "/s", "cdr");
    for (int i = 0; i < 50; ++i) w.write(c, static_cast<std::uint64_t>(i), 0, "0123456789abcdef", 16);
    w.close();
  }
  fs::resize_file(dir / "cut.mcap", fs::file_size(dir / "cut.mcap") - 200);
  r = test::run_onestack("bag info \"" + (dir / "cut.mcap").string() + "\" --json");
  CHECK(r.exit_code == 1);
  const auto j = json::parse(r.out);
  CHECK(j["complete"] == false);
  CHECK(j["messages"].get<int>() == 50);  // the summary was cut, not the data
  fs::remove_all(dir);
}
