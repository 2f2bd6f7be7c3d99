// Missions over MQTT against a real broker on loopback: the stack (configs/mqtt_demo.yaml,
// real time) in one process, mosquitto in another, this test as the fleet server. Malformed
// and infeasible requests are refused with a reason while the vehicle keeps driving; the
// broker is killed and restarted mid-mission and the provider comes back by itself; a
// redelivered request (same request_id) is taken once.
#include <catch2/catch.hpp>
#include <mosquitto.h>
#include <netinet/in.h>
#include <sys/socket.h>

#include <filesystem>
#include <fstream>
#include <mutex>
#include <regex>

#include <nlohmann/json.hpp>

#include "child_process.hpp"
#include "test_support.hpp"

using namespace onestack;
using nlohmann::json;
using test::Child;
using test::eventually;
using test::slowdown;

namespace {

sockaddr_in loopback(int port) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  return a;
}

int free_loopback_port() {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a = loopback(0);
  REQUIRE(bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0);
  socklen_t n = sizeof a;
  getsockname(fd, reinterpret_cast<sockaddr*>(&a), &n);
  close(fd);
  return ntohs(a.sin_port);
}

// A mosquitto broker on 127.0.0.1 only, no persistence: a restart forgets everything.
struct Broker {
  std::filesystem::path conf;
  int port;
  std::unique_ptr<Child> process;
  Broker(const std::filesystem::path& dir, int p) : conf(dir / "mosquitto.conf"), port(p) {
    std::ofstream(conf) << "listener " << port << " 127.0.0.1\nallow_anonymous true\npersistence false\n";
  }
  void start() {
    REQUIRE(std::string(ONESTACK_MOSQUITTO).size() > 0);  // tools/install-deps installs the mosquitto package
    process = std::make_unique<Child>(std::vector<std::string>{ONESTACK_MOSQUITTO, "-c", conf.string()});
    REQUIRE(eventually(10, [&] { return accepts(); }));
  }
  bool accepts() const {
    const int fd = socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a = loopback(port);
    const bool ok = connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
    close(fd);
    return ok;
  }
  void kill_hard() {
    process->signal(SIGKILL);
    process.reset();
  }
};

// The fleet server's side: requests out, every status in (re-subscribed on each connect).
class FleetClient {
 public:
  explicit FleetClient(int port, const char* id = "fleet_test") {
    mosquitto_lib_init();
    m_ = mosquitto_new(id, true, this);
    mosquitto_connect_callback_set(m_, [](mosquitto* m, void*, int rc) {
      if (rc == 0) mosquitto_subscribe(m, nullptr, "onestack/mission/status", 1);
    });
    mosquitto_message_callback_set(m_, [](mosquitto*, void* self, const mosquitto_message* msg) {
      auto* me = static_cast<FleetClient*>(self);
      json j = json::parse(std::string(static_cast<const char*>(msg->payload), msg->payloadlen), nullptr, false);
      if (j.is_object()) j["_retained"] = msg->retain;
      std::lock_guard l(me->mu_);
      me->statuses_.push_back(j);
    });
    mosquitto_reconnect_delay_set(m_, 1, 2, false);
    mosquitto_connect_async(m_, "127.0.0.1", port, 10);
    mosquitto_loop_start(m_);
  }
  ~FleetClient() {
    mosquitto_disconnect(m_);
    mosquitto_loop_stop(m_, false);
    mosquitto_destroy(m_);
    mosquitto_lib_cleanup();
  }
  bool send(const std::string& payload) {
    return mosquitto_publish(m_, nullptr, "onestack/mission/request", static_cast<int>(payload.size()), payload.data(), 1,
                             false) == MOSQ_ERR_SUCCESS;
  }
  std::vector<json> statuses() {
    std::lock_guard l(mu_);
    return statuses_;
  }
  std::size_t count() {
    std::lock_guard l(mu_);
    return statuses_.size();
  }
  // The first status since index `from` that `pred` accepts, waiting up to `timeout_s`.
  json wait_for(std::size_t from, double timeout_s, const std::function<bool(const json&)>& pred) {
    json found;
    eventually(timeout_s, [&] {
      auto all = statuses();
      for (std::size_t i = from; i < all.size(); ++i)
        if (all[i].is_object() && pred(all[i])) {
          found = all[i];
          return true;
        }
      return false;
    });
    return found;
  }

 private:
  mosquitto* m_ = nullptr;
  std::mutex mu_;
  std::vector<json> statuses_;
};

bool is(const json& s, const std::string& id, const std::string& state) {
  return s.value("mission_id", "") == id && s.value("state", "") == state;
}

}  // namespace

TEST_CASE("mqtt missions: refusals with reasons, appends, a broker restart mid-mission, cancel") {
  const auto dir = std::filesystem::temp_directory_path() / ("onestack_mqtt_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const int port = free_loopback_port();
  std::string text = test::read_text(test::source_dir() / "configs/mqtt_demo.yaml");
  // Reconnects at least every second: the vehicle drives on in real time meanwhile.
  REQUIRE(test::replace_first(text, "port: 1883", "port: " + std::to_string(port) + ", reconnect_max_s: 1"));
  const auto pipeline = test::write_pipeline_copy(text, dir / "mqtt_demo.yaml");
  const auto log = dir / "stack.log";

  // The stack first, the broker later: the provider connects when the broker appears.
  const pid_t stack = test::spawn_run(pipeline, log, static_cast<int>(240 * slowdown()));
  struct Reap {
    pid_t pid;
    ~Reap() {
      kill(pid, SIGTERM);
      waitpid(pid, nullptr, 0);
    }
  } reap{stack};
  std::this_thread::sleep_for(std::chrono::duration<double>(2 * slowdown()));
  Broker broker(dir, port);
  broker.start();
  FleetClient fleet(port);
  // On connecting, the provider publishes its status (retained): idle, no mission yet.
  const json hello = fleet.wait_for(0, 30, [](const json& s) { return s.value("state", "") == "idle"; });
  INFO(test::read_text(log));
  REQUIRE(hello.is_object());
  CHECK(hello["source"] == "provider");

  // Malformed requests: each refused by the provider, naming the field.
  std::size_t mark = fleet.count();
  REQUIRE(fleet.send("this is not json"));
  REQUIRE(fleet.send(R"({"mission_id": "bad-x", "goals": [{"x": "east", "y": 1}]})"));
  REQUIRE(fleet.send(R"({"mission_id": "bad-kind", "kind": "teleport", "goals": [{"x": 1, "y": 1}]})"));
  auto refused = [&](const std::string& reason) {
    return fleet.wait_for(mark, 15, [&](const json& s) { return s.value("state", "") == "rejected" && s.value("reason", "") == reason; });
  };
  CHECK(refused("the request is not JSON").value("source", "") == "provider");
  CHECK(refused("goals[0].x is not a number").value("mission_id", "") == "bad-x");
  CHECK(refused("kind 'teleport' is not one of new, append, cancel").is_object());
  // Too large a payload, and a flood beyond what one step takes: refused, counted.
  REQUIRE(fleet.send(std::string(70000, ' ')));
  CHECK(refused("the request has 70000 bytes, more than 65536").is_object());
  for (int i = 0; i < 60; ++i) fleet.send("{}");
  CHECK(fleet.wait_for(mark, 15, [](const json& s) {
               return s.value("state", "") == "rejected" && s.value("reason", "").find("dropped") != std::string::npos;
             }).is_object());

  // An infeasible goal (far off the map): rejected by mission control with its reason.
  mark = fleet.count();
  REQUIRE(fleet.send(R"({"mission_id": "nowhere", "goals": [{"x": 5000, "y": 5000}]})"));
  const json nowhere = fleet.wait_for(mark, 15, [](const json& s) { return is(s, "nowhere", "rejected"); });
  REQUIRE(nowhere.is_object());
  CHECK(nowhere["source"] == "stack");
  CHECK_THAT(nowhere["reason"].get<std::string>(), Catch::Contains("from any drivable lanelet"));

  // A mission to the first goal on the east leg: driving, the distance shrinks.
  mark = fleet.count();
  REQUIRE(fleet.send(R"({"mission_id": "trip", "goals": [{"x": 100, "y": 118.25}]})"));
  const json driving = fleet.wait_for(mark, 20, [](const json& s) { return is(s, "trip", "driving"); });
  REQUIRE(driving.is_object());
  const double start_remaining = driving["remaining_m"].get<double>();
  CHECK(start_remaining > 90);
  // A malformed request while driving changes nothing.
  REQUIRE(fleet.send(R"({"mission_id": "trip", "kind": "append", "goals": []})"));
  CHECK(refused("goals is empty").is_object());

  // The broker dies mid-mission and comes back empty (no persistence): the provider
  // reconnects by itself (its statuses reach us again); the vehicle drove on meanwhile.
  broker.kill_hard();
  std::this_thread::sleep_for(std::chrono::seconds(1));
  mark = fleet.count();
  broker.start();
  const json again = fleet.wait_for(mark, 30, [](const json& s) { return s.value("mission_id", "") == "trip"; });
  REQUIRE(again.is_object());
  CHECK(again["source"] == "stack");

  // Appending the second goal after the restart: two goals, one route, arrival at the end.
  mark = fleet.count();
  // Sent twice with one request_id, as a QoS 1 redelivery would: taken once.
  const std::string append = R"({"mission_id": "trip", "request_id": "append-1", "kind": "append", "goals": [{"x": 150, "y": 118.25}]})";
  REQUIRE(fleet.send(append));
  REQUIRE(fleet.send(append));
  const json appended = fleet.wait_for(mark, 20, [](const json& s) { return is(s, "trip", "driving") && s["goals_total"] == 2; });
  REQUIRE(appended.is_object());
  const double after_append = appended["remaining_m"].get<double>();
  CHECK(after_append > 50);
  CHECK(fleet.wait_for(mark, 30, [&](const json& s) {
               return is(s, "trip", "driving") && s["remaining_m"].get<double>() < after_append - 15;
             }).is_object());  // it keeps driving
  // Passing the first goal: goals_reached counts it before the arrival.
  const json first = fleet.wait_for(mark, 60, [](const json& s) { return is(s, "trip", "driving") && s["goals_reached"] == 1; });
  CHECK(first.is_object());
  const json arrived = fleet.wait_for(mark, 60, [](const json& s) { return is(s, "trip", "arrived"); });
  REQUIRE(arrived.is_object());
  CHECK(arrived["goals_reached"] == 2);
  CHECK(arrived["goals_total"] == 2);  // the redelivered append added nothing

  // After arrival nothing changes; the broker restarts empty once more. A tool connecting
  // afterwards still finds the status retained: only the provider's republish put it there.
  broker.kill_hard();
  std::this_thread::sleep_for(std::chrono::seconds(1));
  mark = fleet.count();
  broker.start();
  // Once the fleet client has it again (live or retained), the broker holds it retained.
  REQUIRE(fleet.wait_for(mark, 30, [](const json& s) { return is(s, "trip", "arrived"); }).is_object());
  FleetClient late(port, "fleet_late");
  const json kept = late.wait_for(0, 20, [](const json& s) { return is(s, "trip", "arrived"); });
  REQUIRE(kept.is_object());
  CHECK(kept["_retained"] == true);
  CHECK(kept["goals_reached"] == 2);

  // Cancel: mission control goes idle; a later request is served again.
  mark = fleet.count();
  REQUIRE(fleet.send(R"({"mission_id": "trip", "kind": "cancel"})"));
  CHECK(fleet.wait_for(mark, 15, [](const json& s) { return s.value("state", "") == "idle" && s.value("source", "") == "stack"; })
            .is_object());
  // The stack ran throughout: still running (not exited, not a zombie).
  CHECK(waitpid(stack, nullptr, WNOHANG) == 0);
  std::filesystem::remove_all(dir);
}
