// The operator page (plugins/bridge/foxglove_ws/page) in headless Chromium against a running
// closed loop (tests/operator/page_test.js; docs/recording.md, "Operator page").
#include <catch2/catch.hpp>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <thread>

#include "test_support.hpp"

namespace fs = std::filesystem;

using onestack::test::read_text;

TEST_CASE("the operator page in Chromium: mission, pause and resume from the page, a failing component's row red") {
  INFO("needs Node.js (" ONESTACK_NODE "), Chromium (" ONESTACK_CHROMIUM ") and the npm packages of tools/install-deps");
  REQUIRE(std::string(ONESTACK_NODE) != "");
  REQUIRE(std::string(ONESTACK_CHROMIUM) != "");
  REQUIRE(fs::exists(fs::path(ONESTACK_NODE_MODULES) / "playwright-core"));
  const fs::path dir = fs::temp_directory_path() / ("onestack_page_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path src = onestack::test::source_dir();
  const std::string configs = (src / "configs").string(), vehicle = (src / "vehicles/cocar.yaml").string();
  // Traffic around the ego (the page draws the objects), on the urban map.
  const std::string scenario = configs + "/scenarios/urban_dense_traffic.yaml";
  const fs::path fault = dir / "fail_now";
  // The closed loop in real time (ground-truth perception: the page is under test, not the
  // LiDAR stack), a component that fails once `fault` exists, and the page with commands.
  std::ofstream(dir / "page.yaml")
      << "pipeline: page\nclock: system\nscheduler: {mode: realtime, threads: 2}\nlog_level: warn\n"
         "diagnostics: {rate_hz: 4}\ncomponents:\n"
         "  - {name: map, component: lanelet2_map_loader, params: {file: " << configs << "/maps/urban_right.osm}}\n"
         "  - {name: sim_vehicle, component: sim_vehicle, params: {scenario: " << scenario << ", vehicle: " << vehicle << "}}\n"
         "  - {name: sim_world, component: sim_world, params: {scenario: " << scenario << "}}\n"
         "  - {name: sim_gnss_imu, component: sim_gnss_imu, params: {scenario: " << scenario << ", vehicle: " << vehicle << "}}\n"
         "  - {name: localization, component: ekf_gnss_odom, params: {vehicle: " << vehicle << "}}\n"
         "  - {name: perception, component: ground_truth_perception, params: {vehicle: " << vehicle << "}}\n"
         "  - {name: prediction, component: constant_velocity_prediction}\n"
         "  - {name: mission, component: route_mission}\n"
         "  - {name: maneuver, component: route_area}\n"
         "  - {name: planner, component: centerline_planner, params: {vehicle: " << vehicle << "}}\n"
         "  - {name: guard, component: collision_guard, params: {vehicle: " << vehicle << "}}\n"
         "  - {name: controller, component: pure_pursuit, params: {vehicle: " << vehicle << "}, priority: 10}\n"
         "  - {name: faulty, component: example_thrower, on_error: {policy: disable}, params: {fail_when_file: "
      << fault.string() << "}}\n"
         "  - {name: live, component: foxglove_ws, params: {port: 0, vehicle: " << vehicle
      << ", commands: [operator/command, mission/request]}}\n";
  const fs::path log = dir / "stack.log";
  const pid_t stack = onestack::test::spawn_run(dir / "page.yaml", log, 150);
  REQUIRE(stack > 0);
  // The page's address and token, as printed at start (at warn level: shown whatever the
  // log level).
  const auto found = onestack::test::wait_for_log(
      log, std::regex(R"(operator page: http://127\.0\.0\.1:(\d+)/#token=([0-9a-f]{32}) )"), 150);
  const std::string port = found.empty() ? "" : found[1], token = found.empty() ? "" : found[2];
  INFO(read_text(log));
  REQUIRE_FALSE(port.empty());
  // The scenario's own goal.
  const char* shots = std::getenv("ONESTACK_PAGE_SCREENSHOTS");  // docs' screenshots: tools/operator-screenshots
  const auto r = onestack::test::run_shell("NODE_PATH=\"" ONESTACK_NODE_MODULES "\" \"" ONESTACK_NODE "\" \"" +
                                           (src / "tests/operator/page_test.js").string() + "\" \"" ONESTACK_CHROMIUM "\" " +
                                           port + " " + token + " \"" + fault.string() + "\" 40 -1.75" +
                                           (shots ? " \"" + std::string(shots) + "\"" : std::string()));
  kill(stack, SIGINT);
  int status = 0;
  waitpid(stack, &status, 0);
  std::printf("%s\n", r.out.c_str());  // every check with its figures, also when all pass
  INFO(r.out << r.err);
  CHECK(r.exit_code == 0);
  CHECK_THAT(r.out, Catch::Contains("\"fault_to_red_ms\""));
  // The stack saw the page's commands and the fault, and shut down cleanly.
  const std::string text = read_text(log);
  CHECK_THAT(text, Catch::Contains("operator pause"));
  CHECK_THAT(text, Catch::Contains("request refused: wrong token"));
  CHECK_THAT(text, Catch::Contains("deliberate failure"));
  CHECK(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 0);
  fs::remove_all(dir);
}
