// The live view's Foxglove WebSocket server against the npm Foxglove client
// (tests/foxglove/ws_client.js; docs/recording.md, "Live view").
#include <catch2/catch.hpp>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <thread>

#include "test_support.hpp"

namespace fs = std::filesystem;

using onestack::test::read_text;

TEST_CASE("a Foxglove client subscribes to the running stack, decodes its topics, bad requests get a status") {
  INFO("needs Node.js (" ONESTACK_NODE ") and the npm packages of tools/install-deps");
  REQUIRE(std::string(ONESTACK_NODE) != "");
  REQUIRE(fs::exists(fs::path(ONESTACK_NODE_MODULES) / "@foxglove" / "ws-protocol"));
  const fs::path dir = fs::temp_directory_path() / ("onestack_live_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  // The example stage chain in real time, and the server on a free port (port 0).
  std::ofstream(dir / "live.yaml")
      << "pipeline: live\nclock: system\nscheduler: {mode: realtime, threads: 2}\nlog_level: info\ncomponents:\n"
         "  - {name: localization, component: example_pose_source, params: {speed: 5.0}}\n"
         "  - {name: planner, component: example_line_planner}\n"
         "  - {name: guard, component: example_speed_cap_guard}\n"
         "  - {name: controller, component: example_echo_controller}\n"
         "  - {name: live, component: foxglove_ws, params: {port: 0, max_clients: 2, topics: [localization/pose, "
         "planning/trajectory, control/command], allowed_origins: [\"https://app.foxglove.dev\"]}}\n";
  const fs::path log = dir / "stack.log";
  const pid_t stack = onestack::test::spawn_run(dir / "live.yaml", log, 30);
  REQUIRE(stack > 0);
  // The port the server chose, from its log line.
  const auto found = onestack::test::wait_for_log(log, std::regex(R"(ws://127\.0\.0\.1:(\d+))"), 100);
  const std::string port = found.empty() ? "" : found[1];
  INFO(read_text(log));
  REQUIRE_FALSE(port.empty());
  const auto r = onestack::test::run_shell("NODE_PATH=\"" ONESTACK_NODE_MODULES "\" \"" ONESTACK_NODE "\" \"" +
                                           (onestack::test::source_dir() / "tests/foxglove/ws_client.js").string() +
                                           "\" " + port);
  INFO(r.out << r.err);
  CHECK(r.exit_code == 0);
  CHECK_THAT(r.out, Catch::StartsWith("ok "));
  // SIGINT with a client connected: the client gets a Close frame (1001, going away), the
  // stack exits 0.
  const fs::path held = dir / "hold.out";
  const std::string hold = "NODE_PATH=\"" ONESTACK_NODE_MODULES "\" \"" ONESTACK_NODE "\" \"" +
                           (onestack::test::source_dir() / "tests/foxglove/ws_client.js").string() + "\" " + port +
                           " hold > \"" + held.string() + "\" 2>&1 &";
  REQUIRE(std::system(hold.c_str()) == 0);
  for (int i = 0; i < 100 && read_text(held).find("holding") == std::string::npos; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  kill(stack, SIGINT);
  int status = 0;
  waitpid(stack, &status, 0);
  CHECK(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 0);
  for (int i = 0; i < 50 && read_text(held).find("closed") == std::string::npos; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  INFO(read_text(held));
  CHECK_THAT(read_text(held), Catch::Contains("closed 1001"));
  fs::remove_all(dir);
}

TEST_CASE("the live view's command settings are checked: one writer per topic, known topics, a long enough token") {
  const fs::path dir = fs::temp_directory_path() / ("onestack_live_cfg_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  auto check = [&](const std::string& name, const std::string& components) {
    std::ofstream(dir / name) << "pipeline: cfg\ncomponents:\n" << components;
    return onestack::test::run_onestack("check \"" + (dir / name).string() + "\"");
  };
  // A second source of operator commands (here a second page; the DDS bridge's inbound is the
  // same case) is refused, naming both writers.
  auto r = check("two.yaml",
                 "  - {name: page_a, component: foxglove_ws, params: {port: 0, commands: [operator/command]}}\n"
                 "  - {name: page_b, component: foxglove_ws, params: {port: 0, commands: [operator/command]}}\n");
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.err, Catch::Contains("topic 'operator/command' has two writers: 'page_a' and 'page_b'"));
  // Settings refused at configure, each with its reason.
  const std::pair<std::string, std::string> refused[] = {
      {"{port: 0, commands: [control/command]}", "commands[0]: 'control/command' is neither operator/command nor mission/request"},
      {"{port: 0, commands: [mission/request, mission/request]}", "commands[1]: 'mission/request' is named twice"},
      {"{port: 0, commands: [operator/command], token: short}", "token: at least 16 characters"},
      {"{port: 0, objects: mission/status}", "objects: 'mission/status' is neither perception/objects nor prediction/objects"},
      {"{port: 0, page: false}", "topics: nothing to offer (and page: false)"}};
  for (const auto& [params, why] : refused) {
    INFO(params);
    r = check("refused.yaml", "  - {name: page, component: foxglove_ws, params: " + params + "}\n");
    CHECK(r.exit_code == 2);
    CHECK_THAT(r.err, Catch::Contains(why));
  }
  // The page alone, without CDR topics, is a valid live view.
  r = check("page.yaml", "  - {name: page, component: foxglove_ws, params: {port: 0}}\n");
  CHECK(r.exit_code == 0);
  fs::remove_all(dir);
}
