// The onestack binary, driven like a script would: --json output, exit codes, stderr.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>
#include <sys/resource.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "test_support.hpp"

using namespace onestack;
using nlohmann::json;

namespace {
std::string cfg(const std::string& name) { return "\"" + (test::source_dir() / "configs" / name).string() + "\""; }
std::string bad(const std::string& name) { return "\"" + (test::source_dir() / "tests" / "bad_yaml" / name).string() + "\""; }
}  // namespace

TEST_CASE("onestack run --json reports components, topics and diagnostics") {
  auto r = test::run_onestack("run " + cfg("example_pipeline.yaml") + " --duration 3 --json");
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  json j = json::parse(r.out);
  CHECK(j["ok"] == true);
  CHECK(j["scheduler"] == "deterministic");
  CHECK(j["end_time_s"].get<double>() == Approx(3.0));
  std::map<std::string, json> comps;
  for (auto& c : j["components"]) comps[c["name"]] = c;
  CHECK(comps["counter"]["steps"] == 31);
  CHECK(comps["controller"]["steps"] == 151);
  CHECK(comps["speed_guard"]["stage"] == "guard");
  CHECK(comps["blob_check"]["level"] == "OK");
  std::map<std::string, json> topics;
  for (auto& t : j["topics"]) topics[t["name"]] = t;
  CHECK(topics["planning/trajectory"]["type"] == "onestack.msgs.Curvepoints");
  CHECK(topics["counter/value"]["published"] == 31);
  CHECK(j["diagnostics"]["overall"].is_string());
}

TEST_CASE("onestack check validates without running") {
  auto r = test::run_onestack("check " + cfg("example_pipeline.yaml") + " --json");
  REQUIRE(r.exit_code == 0);
  json j = json::parse(r.out);
  CHECK(j["ok"] == true);
  for (auto& c : j["components"]) CHECK(c["steps"] == 0);
}

TEST_CASE("onestack check reports a bad file with its place, on stderr and in JSON") {
  auto r = test::run_onestack("check " + bad("unknown_param.yaml") + " --json");
  CHECK(r.exit_code == 2);
  CHECK(r.err.find("unknown_param.yaml:8:7: unknown parameter 'noise'") != std::string::npos);
  json j = json::parse(r.out);
  CHECK(j["ok"] == false);
  CHECK(j["error"]["line"] == 8);
  CHECK(j["error"]["column"] == 7);
}

TEST_CASE("onestack plugins --json lists components with stage kinds") {
  auto r = test::run_onestack("plugins --json");
  REQUIRE(r.exit_code == 0);
  json j = json::parse(r.out);
  std::map<std::string, std::string> stage;
  for (auto& p : j["plugins"])
    for (auto& c : p["components"]) stage[c["name"]] = c["stage"];
  CHECK(stage["example_line_planner"] == "planner");
  CHECK(stage["example_echo_controller"] == "controller");
  CHECK(stage["example_counter"] == "generic");
  CHECK(j["search_path"].size() >= 1);
}

TEST_CASE("onestack plugins shows refused plugins with the reason") {
  auto r = test::run_onestack("plugins --plugin-path \"" + test::bad_plugin_dir().string() + "\"");
  REQUIRE(r.exit_code == 0);
  CHECK(r.out.find("REFUSED bad_abi") != std::string::npos);
  CHECK(r.out.find("plugin compiler gcc-3") != std::string::npos);
}

TEST_CASE("onestack describe prints the parameter schema") {
  auto r = test::run_onestack("describe example_counter --json");
  REQUIRE(r.exit_code == 0);
  json j = json::parse(r.out);
  CHECK(j["component"] == "example_counter");
  bool found = false;
  for (auto& p : j["params"])
    if (p["name"] == "increment") {
      found = true;
      CHECK(p["type"] == "int");
      CHECK(p["default"] == 1);
      CHECK(p["min"] == -1000.0);
    }
  CHECK(found);
  auto unknown = test::run_onestack("describe no_such_thing");
  CHECK(unknown.exit_code == 2);
  CHECK(unknown.err.find("unknown component 'no_such_thing'") != std::string::npos);
}

TEST_CASE("a fault policy 'stop' ends onestack run with a non-zero exit") {
  auto r = test::run_onestack(std::string("run ") + "\"" + (test::source_dir() / "tests" / "configs" / "stop_on_fault.yaml").string() + "\"" + " --duration 5");
  CHECK(r.exit_code == 3);
  CHECK(r.err.find("stopped by a fault policy") != std::string::npos);
}

TEST_CASE("onestack run stops cleanly on SIGINT") {
  const std::string cmd = std::string("\"") + ONESTACK_BINARY + "\" run " + cfg("example_realtime.yaml") +
                          " --json > /tmp/onestack_sigint.json 2>/dev/null & pid=$!; sleep 1; kill -INT $pid; wait $pid";
  const int status = std::system(cmd.c_str());
  CHECK(WEXITSTATUS(status) == 0);
  std::ifstream in("/tmp/onestack_sigint.json");
  json j = json::parse(in);
  CHECK(j["ok"] == true);
  for (auto& c : j["components"]) CHECK(c["state"] == "stopped");
  std::filesystem::remove("/tmp/onestack_sigint.json");
}

TEST_CASE("onestack run ends within 2 s of SIGINT/SIGTERM even with a hung plugin") {
  // realtime: the scheduler leaves the hung worker behind; deterministic: the hung step
  // holds the scheduler's own thread and the watchdog's last resort ends the process.
  for (const char* file : {"hang_realtime.yaml", "hang_deterministic.yaml"})
    for (const char* sig : {"INT", "TERM"}) {
      CAPTURE(file, sig);
      const std::string out = "/tmp/onestack_hang_" + std::to_string(::getpid()) + ".txt";
      const std::string cmd = std::string("\"") + ONESTACK_BINARY + "\" run \"" +
                              (test::source_dir() / "tests" / "configs" / file).string() + "\" > /dev/null 2> " + out +
                              " & pid=$!; sleep 1; start=$(date +%s%N); kill -" + sig +
                              " $pid; (sleep 6; kill -9 $pid 2>/dev/null) & wait $pid; rc=$?; end=$(date +%s%N); echo \"rc=$rc ms=$(( (end - start) / 1000000 ))\" >> " + out;
      std::system(cmd.c_str());
      std::ifstream in(out);
      std::stringstream ss;
      ss << in.rdbuf();
      std::filesystem::remove(out);
      const std::string text = ss.str();
      INFO(text);
      CHECK(text.find("[stuck] [error] step() has not returned for") != std::string::npos);  // the watchdog, before the signal
      CHECK(text.find("stuck; exiting (exit 3)") != std::string::npos);
      const auto rc = text.rfind("rc=");
      REQUIRE(rc != std::string::npos);
      CHECK(std::stoi(text.substr(rc + 3)) == 3);
      const int ms = std::stoi(text.substr(text.rfind("ms=") + 3));
      CHECK(ms < 2000);
    }
}

TEST_CASE("real-time settings without the privilege: a clear error naming the key, nothing runs") {
  // setpriv drops the capability from the child's bounding set (root keeps the others).
  if (std::system("command -v setpriv > /dev/null 2>&1") != 0) {
    WARN("skipped: setpriv (util-linux) is not installed");
    return;
  }
  // Limits that would grant the settings without the capability make the check moot.
  rlimit rtprio{}, memlock{};
  getrlimit(RLIMIT_RTPRIO, &rtprio);
  getrlimit(RLIMIT_MEMLOCK, &memlock);
  const bool rtprio_grants = rtprio.rlim_cur == RLIM_INFINITY || rtprio.rlim_cur >= 21;
  const bool memlock_grants = memlock.rlim_cur == RLIM_INFINITY || memlock.rlim_cur >= (rlim_t{1} << 34);
  struct Case {
    const char* file;
    const char* drop;
    const char* expect;
  };
  for (const Case c : {Case{"realtime_fifo.yaml", "-sys_nice", "scheduler.realtime.fifo_priority: SCHED_FIFO priority 21 refused"},
                       Case{"realtime_mlock.yaml", "-ipc_lock", "scheduler.realtime.lock_memory: mlockall failed"}}) {
    CAPTURE(c.file);
    if ((c.drop[1] == 's' && rtprio_grants) || (c.drop[1] == 'i' && memlock_grants)) {
      WARN("skipped " << c.file << ": this machine's limits grant it without the capability");
      continue;
    }
    if (std::system((std::string("setpriv --bounding-set=") + c.drop + " true > /dev/null 2>&1").c_str()) != 0) {
      WARN("skipped " << c.file << ": setpriv cannot drop capabilities here (no CAP_SETPCAP)");
      continue;
    }
    const std::string cmd = std::string("setpriv --bounding-set=") + c.drop + " \"" + ONESTACK_BINARY + "\" run \"" +
                            (test::source_dir() / "tests" / "configs" / c.file).string() + "\" --duration 1";
    auto r = test::run_shell(cmd);
    CHECK(r.exit_code == 2);
    CHECK(r.err.find(c.expect) != std::string::npos);
    CHECK(r.err.find(std::string(c.file) + ":5:13:") != std::string::npos);  // the realtime section
  }
}

TEST_CASE("bad command lines are refused with usage") {
  CHECK(test::run_onestack("").exit_code == 2);
  auto r = test::run_onestack("run x.yaml --duration abc");
  CHECK(r.exit_code == 2);
  CHECK(r.err.find("--duration") != std::string::npos);
  CHECK(test::run_onestack("frobnicate").exit_code == 2);
  auto missing = test::run_onestack("run /nonexistent/p.yaml");
  CHECK(missing.exit_code == 2);
  CHECK(missing.err.find("/nonexistent/p.yaml: cannot open pipeline file") != std::string::npos);
}
