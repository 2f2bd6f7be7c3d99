// The DDS edge across processes on loopback: the stack (configs/dds_demo.yaml) runs in one
// process; the tools, a stalled external reader and a raw writer of malformed samples run
// in others and see it only through DDS.
#include <catch2/catch.hpp>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <functional>
#include <thread>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <nlohmann/json.hpp>

#include "onestack/dds/participant.hpp"
#include "onestack/runtime/pipeline.hpp"
#include "onestack/topics.hpp"
#include "child_process.hpp"
#include "dds_corpus.hpp"
#include "test_support.hpp"

using namespace onestack;
using nlohmann::json;
namespace fdds = eprosima::fastdds::dds;
using test::Child;
using test::eventually;
using test::run_onestack;
using test::slowdown;

namespace {

json echo_once(const std::string& topic) {
  auto r = run_onestack("echo " + topic + " --once --timeout " + std::to_string(10 * slowdown()));
  if (r.exit_code != 0) return nullptr;
  return json::parse(r.out, nullptr, false);
}

double speed() {
  const json s = echo_once("vehicle/state");
  return s.is_object() ? s.value("speed", -1.0) : -1.0;
}

// The dds component's key-values in the DDS diagnostics.
std::map<std::string, std::string> bridge_values() {
  std::map<std::string, std::string> out;
  const json d = echo_once("diagnostics/summary");
  if (!d.is_object()) return out;
  for (const auto& s : d["status"])
    if (s["name"] == "dds")
      for (const auto& kv : s["values"]) out[kv["key"].get<std::string>()] = kv["value"].get<std::string>();
  return out;
}

std::uint64_t written_of(const std::string& v) {  // "written N, dropped ..."
  return v.rfind("written ", 0) == 0 ? std::stoull(v.substr(8)) : 0;
}

// Writes raw CDR payloads under a given type name (the malformed corpus).
struct Raw {
  std::vector<std::uint8_t> bytes;
};
class RawType final : public fdds::TopicDataType {
 public:
  explicit RawType(const std::string& name) {
    setName(name.c_str());
    m_typeSize = 64 * 1024;
    m_isGetKeyDefined = false;
  }
  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override {
    const auto& raw = static_cast<Raw*>(data)->bytes;
    if (raw.size() > payload->max_size) return false;
    if (!raw.empty()) std::memcpy(payload->data, raw.data(), raw.size());
    payload->length = static_cast<std::uint32_t>(raw.size());
    payload->encapsulation = CDR_LE;
    return true;
  }
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t*, void*) override { return false; }
  std::function<std::uint32_t()> getSerializedSizeProvider(void* data) override {
    const auto n = static_cast<std::uint32_t>(static_cast<Raw*>(data)->bytes.size());
    return [n] { return n; };
  }
  void* createData() override { return new Raw(); }
  void deleteData(void* data) override { delete static_cast<Raw*>(data); }
  bool getKey(void*, eprosima::fastrtps::rtps::InstanceHandle_t*, bool) override { return false; }
};

// Sends every corpus sample from this process; returns how many were written.
std::size_t send_corpus(int domain, const std::vector<test::CorpusSample>& samples) {
  onestack::dds::ParticipantOptions po;
  po.domain = domain;
  po.name = "malformed_sender";
  auto* p = onestack::dds::create_participant(po);
  std::map<std::string, fdds::DataWriter*> writers;
  auto* pub = p->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  const std::map<std::string, std::string> types = {
      {"mission/request", "onestack_msgs::msg::dds_::MissionRequest_"},
      {"operator/command", "onestack_msgs::msg::dds_::OperatorCommand_"}};
  for (const auto& [topic, type] : types) {
    fdds::TypeSupport ts(new RawType(type));
    ts.register_type(p);
    auto* t = p->create_topic(onestack::dds::ros_topic(topic), type, fdds::TOPIC_QOS_DEFAULT);
    fdds::DataWriterQos q = fdds::DATAWRITER_QOS_DEFAULT;
    q.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
    writers[topic] = pub->create_datawriter(t, q);
  }
  for (auto& [topic, w] : writers)
    eventually(10, [&] {
      fdds::PublicationMatchedStatus st;
      w->get_publication_matched_status(st);
      return st.current_count > 0;
    });
  std::size_t sent = 0;
  for (const auto& s : samples) {
    Raw raw{s.bytes};
    if (writers.at(s.topic)->write(&raw)) ++sent;
  }
  for (auto& [topic, w] : writers) w->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(10, 0));
  onestack::dds::delete_participant(p);
  return sent;
}

std::vector<std::string> read_lines(const std::filesystem::path& file) {
  std::vector<std::string> lines;
  std::ifstream in(file);
  for (std::string l; std::getline(in, l);)
    if (!l.empty()) lines.push_back(l);
  return lines;
}

}  // namespace

// Each test case runs in its own process (catch_discover_tests) on a domain range of its
// own, all at or below 101: 60-69 the bridged-name check, 70-79 this one, 80-89 discovery,
// 90-99 security (test_discovery.cpp uses 20-59).
TEST_CASE("two processes on loopback: the tools read and command the running stack over DDS") {
  const int domain = 70 + static_cast<int>(getpid() % 10);
  setenv("ROS_DOMAIN_ID", std::to_string(domain).c_str(), 1);
  Child stack({ONESTACK_BINARY, "run", (test::source_dir() / "configs/dds_demo.yaml").string(), "--duration",
               std::to_string(static_cast<int>(300 * slowdown()))});

  // topics: what the bridge exports, with types, rates and publisher counts.
  json topics;
  REQUIRE(eventually(30, [&] {
    auto r = run_onestack("topics --json --duration 1.5");
    if (r.exit_code != 0) return false;
    topics = json::parse(r.out, nullptr, false);
    if (!topics.is_object()) return false;
    for (const auto& t : topics["topics"])
      if (t["topic"] == "localization/pose" && t["rate_hz"].is_number() && t["rate_hz"].get<double>() > 20) return true;
    return false;
  }));
  std::map<std::string, json> by_name;
  for (const auto& t : topics["topics"]) by_name[t["topic"].get<std::string>()] = t;
  CHECK(by_name["localization/pose"]["type"] == "geometry_msgs/msg/PoseStamped");
  CHECK(by_name["localization/pose"]["publishers"] == 1);
  CHECK(by_name["localization/odometry"]["type"] == "nav_msgs/msg/Odometry");
  CHECK(by_name["diagnostics/summary"]["type"] == "diagnostic_msgs/msg/DiagnosticArray");
  CHECK(by_name["vehicle/state"]["rate_hz"].get<double>() > 40);
  CHECK(by_name.count("mission/request") == 0);  // inbound only: no onestack writer

  // echo: a sample as one JSON line; the vehicle waits for a mission.
  const json pose = echo_once("localization/pose");
  REQUIRE(pose.is_object());
  CHECK(pose["header"]["frame_id"] == "map");
  CHECK(std::abs(pose["pose"]["position"]["x"].get<double>() - 1.75) < 1.0);
  CHECK(speed() == Approx(0).margin(0.05));
  // tf: the vehicle in the map at the pose; the LiDAR mounts of the vehicle file, latched.
  const json tf = echo_once("tf");
  REQUIRE(tf.is_object());
  REQUIRE(tf["transforms"].size() == 1);
  CHECK(tf["transforms"][0]["header"]["frame_id"] == "map");
  CHECK(tf["transforms"][0]["child_frame_id"] == "base_link");
  CHECK(std::abs(tf["transforms"][0]["transform"]["translation"]["x"].get<double>() - 1.75) < 1.0);
  const json tf_static = echo_once("tf_static");
  REQUIRE(tf_static.is_object());
  REQUIRE(tf_static["transforms"].size() == 5);  // vehicles/cocar.yaml: five LiDARs
  for (std::size_t i = 0; i < 5; ++i) {
    CHECK(tf_static["transforms"][i]["header"]["frame_id"] == "base_link");
    CHECK(tf_static["transforms"][i]["child_frame_id"] == "lidar_" + std::to_string(i));
  }
  CHECK(tf_static["transforms"][0]["transform"]["translation"]["x"] == Approx(3.70));
  CHECK(tf_static["transforms"][0]["transform"]["translation"]["z"] == Approx(0.45));
  CHECK(tf_static["transforms"][1]["transform"]["rotation"]["z"] == Approx(std::sin(M_PI / 6)));  // yaw 60 deg
  // The map's metadata is latched (transient-local): a late reader still gets it.
  const json map = echo_once("map/info");
  REQUIRE(map.is_object());
  CHECK(map["source"] == "town_right.osm");
  CHECK(map["lanelets"].get<int>() > 10);

  // send mission: the stack drives it (mission/status is transient-local: echo gets it late).
  auto sent = run_onestack("send mission --id two-process --goal 150,118.25");
  INFO(sent.err);
  REQUIRE(sent.exit_code == 0);
  REQUIRE(eventually(15, [] {
    const json s = echo_once("mission/status");
    return s.is_object() && s["mission_id"] == "two-process" && s["state"] == 2;
  }));
  REQUIRE(eventually(20, [] { return speed() > 2.0; }));

  // pause: the guard holds the vehicle; the monitor shows it; resume drives on.
  REQUIRE(run_onestack("send pause --reason test").exit_code == 0);
  CHECK(eventually(20, [] {
    const double v = speed();
    return v >= 0 && v < 0.05;
  }));
  auto mon = run_onestack("monitor --once");
  REQUIRE(mon.exit_code == 0);
  CHECK_THAT(mon.out, Catch::Contains("operator pause"));
  CHECK_THAT(mon.out, Catch::Contains("localization/pose"));
  REQUIRE(run_onestack("send resume").exit_code == 0);
  CHECK(eventually(20, [] { return speed() > 1.0; }));

  // Command authority (configs/dds_demo.yaml: command_sources [onestack-cli]).
  auto intruder = run_onestack("send stop --source intruder");
  CHECK(intruder.exit_code == 1);
  CHECK_THAT(intruder.err, Catch::Contains("refused by the stack") && Catch::Contains("not in command_sources"));
  REQUIRE(eventually(20, [] { return speed() > 1.0; }));  // still driving
  REQUIRE(run_onestack("send stop --reason authority").exit_code == 0);
  REQUIRE(eventually(20, [] {
    const double v = speed();
    return v >= 0 && v < 0.05;
  }));
  // A pause does not soften the latched stop; a resume from a stranger or a replayed old
  // resume does not lift it.
  REQUIRE(run_onestack("send pause").exit_code == 0);
  auto stranger = run_onestack("send resume --source intruder");
  CHECK(stranger.exit_code == 1);
  auto replay = run_onestack("send resume --sequence 5");
  CHECK(replay.exit_code == 1);
  CHECK_THAT(replay.err, Catch::Contains("stale: sequence_number 5 is not newer"));
  std::this_thread::sleep_for(std::chrono::duration<double>(2 * slowdown()));
  CHECK(speed() < 0.05);
  auto held = run_onestack("monitor --once");
  CHECK_THAT(held.out, Catch::Contains("operator stop"));
  REQUIRE(run_onestack("send resume").exit_code == 0);
  CHECK(eventually(20, [] { return speed() > 1.0; }));

  // A stalled external reader (a frozen `onestack echo`) must not hold anything up.
  Child stalled({ONESTACK_BINARY, "echo", "localization/pose", "--timeout", "300"});
  std::this_thread::sleep_for(std::chrono::duration<double>(2 * slowdown()));  // started and matched
  stalled.signal(SIGSTOP);
  const auto before = written_of(bridge_values()["rt/localization/pose"]);
  std::this_thread::sleep_for(std::chrono::seconds(3));
  const auto after = written_of(bridge_values()["rt/localization/pose"]);
  CHECK(after > before + 100 / slowdown());  // ~50 Hz kept flowing while the reader was frozen
  // ... and the pipeline kept its own rate (the runtime's topic watch, seen over DDS).
  const json diag = echo_once("diagnostics/summary");
  double pose_rate = 0;
  REQUIRE(diag.is_object());
  for (const auto& st : diag["status"])
    if (st["name"] == "topic localization/pose")
      for (const auto& kv : st["values"])
        if (kv["key"] == "rate_hz") pose_rate = std::stod(kv["value"].get<std::string>());
  CHECK(pose_rate > 40 / slowdown());

  // Malformed samples from a raw writer: every one refused and counted, the stack runs on.
  const auto samples = test::dds_malformed_corpus(test::source_dir());
  REQUIRE(samples.size() >= 19);
  const auto rejected_before = std::stoull(bridge_values()["rejected_total"]);  // the refusals above
  REQUIRE(send_corpus(domain, samples) == samples.size());
  CHECK(eventually(10, [&] {
    return bridge_values()["rejected_total"] == std::to_string(rejected_before + samples.size());
  }));
  REQUIRE(run_onestack("send mission --id after-corpus --goal 150,118.25").exit_code == 0);
  CHECK(eventually(15, [] {
    const json s = echo_once("mission/status");
    return s.is_object() && s["mission_id"] == "after-corpus";
  }));
  CHECK(stack.alive());

  // The tool refuses bad input itself, naming it.
  auto bad = run_onestack("send mission --id x --goal 1,nan");
  CHECK(bad.exit_code == 2);
  CHECK_THAT(bad.err, Catch::Contains("--goal"));
  CHECK(run_onestack("echo no/such/topic --timeout 1").exit_code == 1);

  CHECK(stack.interrupt_and_wait(15 * slowdown()) == 0);
  unsetenv("ROS_DOMAIN_ID");
}

TEST_CASE("discovery in any start order: eight tools and a ROS 2 node first, then the stack") {
  // Fast DDS's default announces to four participant ports per peer address; a stack
  // started after four tools used to meet only those four.
  const int domain = 80 + static_cast<int>(getpid() % 10);
  setenv("ROS_DOMAIN_ID", std::to_string(domain).c_str(), 1);
  const double wait_s = 60 * slowdown();
  const auto dir = std::filesystem::temp_directory_path() / ("onestack_dds_discovery_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  std::vector<std::unique_ptr<Child>> tools;
  for (int i = 0; i < 8; ++i)
    tools.push_back(std::make_unique<Child>(
        std::vector<std::string>{ONESTACK_BINARY, "echo", "localization/pose", "--count", "2", "--timeout",
                                 std::to_string(wait_s)},
        (dir / ("echo" + std::to_string(i) + ".jsonl")).string()));
  // ROS 2 nodes on this host in localhost-only mode (docs/dds.md): UDP only, and with shared memory.
  const std::string dom = std::to_string(domain), secs = std::to_string(wait_s);
  Child ros_udp({ROS2_NODE_PROBE, dom, "3", secs}, (dir / "ros_udp.txt").string());
  Child ros_shm({ROS2_NODE_PROBE, dom, "3", secs, "--shm"}, (dir / "ros_shm.txt").string());
  std::this_thread::sleep_for(std::chrono::duration<double>(3 * slowdown()));  // all of them up and announcing
  for (auto& t : tools) REQUIRE(t->alive());
  REQUIRE(ros_udp.alive());

  Child stack({ONESTACK_BINARY, "run", (test::source_dir() / "configs/dds_demo.yaml").string(), "--duration",
               std::to_string(static_cast<int>(120 * slowdown()))});
  // ... and one ROS 2 node after the stack.
  Child ros_late({ROS2_NODE_PROBE, dom, "3", secs}, (dir / "ros_late.txt").string());
  auto exited_ok = [&](Child& c, const std::string& what) {
    const bool done = eventually(wait_s, [&] { return !c.alive(); });
    INFO(what);
    CHECK(done);
    return done && c.interrupt_and_wait(1) == 0;
  };
  for (std::size_t i = 0; i < tools.size(); ++i) CHECK(exited_ok(*tools[i], "echo " + std::to_string(i)));
  CHECK(exited_ok(ros_udp, "ROS 2 node, UDP only, started before the stack"));
  CHECK(exited_ok(ros_shm, "ROS 2 node with shared memory, started before the stack"));
  CHECK(exited_ok(ros_late, "ROS 2 node, UDP only, started after the stack"));
  // What they printed is the stack's pose (the vehicle's start, frame map).
  for (int i = 0; i < 8; ++i) {
    const auto lines = read_lines(dir / ("echo" + std::to_string(i) + ".jsonl"));
    REQUIRE(lines.size() == 2);
    const json pose = json::parse(lines[0], nullptr, false);
    CHECK(pose["header"]["frame_id"] == "map");
  }
  for (const char* f : {"ros_udp.txt", "ros_shm.txt", "ros_late.txt"}) {
    const auto lines = read_lines(dir / f);
    REQUIRE(lines.size() == 3);
    CHECK_THAT(lines[0], Catch::StartsWith("pose map 1.7"));
  }
  CHECK(stack.interrupt_and_wait(15 * slowdown()) == 0);
  unsetenv("ROS_DOMAIN_ID");
  std::filesystem::remove_all(dir);
}

TEST_CASE("DDS Security across processes: identities read and command as permitted, strangers do neither") {
  const auto dir = std::filesystem::temp_directory_path() / ("onestack_dds_security_" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  const std::string tool = (test::source_dir() / "tools/dds-security").string();
  REQUIRE(test::run_shell(tool + " " + (dir / "ours").string() + " >/dev/null").exit_code == 0);
  // Another CA's operator: a valid certificate, but not one this stack's CA signed.
  REQUIRE(test::run_shell(tool + " " + (dir / "foreign").string() + " --operator operator >/dev/null").exit_code == 0);
  const int domain = 90 + static_cast<int>(getpid() % 10);
  const std::string pipeline = (dir / "secure.yaml").string();
  {
    std::ofstream f(pipeline);
    f << "clock: system\nscheduler: {mode: realtime, threads: 2}\ndiagnostics: {rate_hz: 5}\ncomponents:\n"
      << "  - name: dds\n    component: dds_bridge\n    params:\n      domain: " << domain
      << "\n      security: ours/stack\n      outbound: [diagnostics/summary]\n      inbound: [operator/command]\n"
      << "      command_sources: [onestack-cli]\n";
  }
  Child stack({ONESTACK_BINARY, "run", pipeline, "--duration", std::to_string(static_cast<int>(120 * slowdown()))});
  const std::string d = " --domain " + std::to_string(domain) + " ";
  const std::string viewer = "--security " + (dir / "ours" / "viewer").string();
  const std::string ours = "--security " + (dir / "ours" / "operator").string();
  const std::string foreign = "--security " + (dir / "foreign" / "operator").string();
  auto secs = [](double s) { return " --timeout " + std::to_string(s * slowdown()) + " "; };

  // A viewer reads (the topic is encrypted on the wire; it decrypts with its session keys).
  test::CommandResult viewed;
  REQUIRE(eventually(30, [&] {
    viewed = run_onestack("echo diagnostics/summary --once" + d + viewer + secs(5));
    return viewed.exit_code == 0;
  }));
  const json diag = json::parse(viewed.out, nullptr, false);
  REQUIRE(diag.is_object());
  CHECK(diag["status"][0]["name"] == "dds");
  // ... but may not command: access control refuses its writer.
  auto viewer_cmd = run_onestack("send stop" + d + viewer + secs(5));
  CHECK(viewer_cmd.exit_code != 0);
  CHECK_THAT(viewer_cmd.err, Catch::Contains("cannot create a DDS writer on rt/operator/command"));
  // Nor may the stack's own identity (a stolen one must not command other vehicles).
  auto stack_cmd = run_onestack("send stop" + d + "--security " + (dir / "ours" / "stack").string() + secs(5));
  CHECK(stack_cmd.exit_code != 0);
  CHECK_THAT(stack_cmd.err, Catch::Contains("cannot create a DDS writer on rt/operator/command"));
  // The operator commands, and the stack accepts.
  auto op = run_onestack("send stop --reason secure" + d + ours + secs(15));
  INFO(op.err);
  CHECK(op.exit_code == 0);
  CHECK_THAT(op.out, Catch::Contains("accepted by the stack"));
  // Without security, or with another CA's certificate: neither reading nor commanding.
  for (const std::string& who : {std::string(), foreign}) {
    INFO("tool options: '" << who << "'");
    CHECK(run_onestack("echo diagnostics/summary --once" + d + who + secs(4)).exit_code == 1);
    auto cmd = run_onestack("send stop" + d + who + secs(4));
    CHECK(cmd.exit_code == 1);
    CHECK_THAT(cmd.err, Catch::Contains("no reader of rt/operator/command"));
  }
  // What the bridge counted: only the operator's command arrived.
  auto after = run_onestack("echo diagnostics/summary --once" + d + viewer + secs(5));
  REQUIRE(after.exit_code == 0);
  CHECK_THAT(after.out, Catch::Contains("accepted 1, rejected 0"));
  CHECK(stack.interrupt_and_wait(15 * slowdown()) == 0);
  std::filesystem::remove_all(dir);
}

TEST_CASE("DDS Security files that are missing are named") {
  onestack::dds::ParticipantOptions o;
  o.security = {"/nonexistent/onestack-dds-security/stack", ""};
  CHECK_THROWS_WITH(onestack::dds::create_participant(o),
                    Catch::Contains("/nonexistent/onestack-dds-security/stack/ca.pem is missing"));
  // The identity is the bundle's folder name unless given: its files are named after it.
  const auto dir = std::filesystem::temp_directory_path() / ("onestack_dds_sec_files_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir / "stack");
  for (const char* f : {"ca.pem", "governance.p7s", "permissions.p7s"}) std::ofstream(dir / "stack" / f) << "x";
  o.security = {(dir / "stack").string() + "/", ""};
  CHECK_THROWS_WITH(onestack::dds::create_participant(o), Catch::Contains("stack/stack.pem is missing"));
  o.security.identity = "other";
  CHECK_THROWS_WITH(onestack::dds::create_participant(o), Catch::Contains("stack/other.pem is missing"));
  std::filesystem::remove_all(dir);
}

TEST_CASE("every topic the table marks as bridged has a DDS mapping in the bridge") {
  runtime::PluginRegistry reg;
  test::load_project_plugins(reg);
  std::vector<std::string> names;
  std::string out;
  for (const auto& t : topics::kTopicTable) {
    if (!t.bridged) continue;
    std::string name(t.name);
    if (name.back() == '*') name = name.substr(0, name.size() - 1) + "0";
    out += (out.empty() ? "" : ", ") + name;
    names.push_back(name);
  }
  const std::string yaml = "components:\n  - {name: dds, component: dds_bridge, params: {domain: " +
                           std::to_string(60 + getpid() % 10) + ", outbound: [" + out +  // not the other tests' domains
                           "], inbound: [mission/request, operator/command]}}\n";
  INFO(yaml);
  // Building the bridge creates every topic, and a DDS topic whose name breaks the rmw rules
  // is refused there (dds::find_or_create_topic): a bad default name turns this red.
  CHECK_NOTHROW(runtime::Pipeline(runtime::PipelineConfig::parse(yaml, "all_bridged.yaml"), reg));
  for (const auto& name : names) {
    INFO(name << " -> " << onestack::dds::edge_dds_name(name));
    CHECK(onestack::dds::dds_name_problem(onestack::dds::edge_dds_name(name)).empty());
  }
}
