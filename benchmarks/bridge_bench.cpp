// Does the DDS edge change the pipeline's timing? In-process hop latency (publish -> a
// reader's step) on the realtime scheduler for a 100 Hz pose and a 10 Hz LiDAR cloud
// (57,600 points, 1.15 MB), in four runs of the same pipeline:
//   none      no bridge
//   active    dds_bridge exporting both topics, two external `onestack echo` processes reading
//   stalled   the same readers frozen (SIGSTOP): they stop reading and acknowledging
//   crashed   the same readers killed (SIGKILL) without leaving the domain
//   recording no bridge: mcap_recorder writing both topics (zstd) to a scratch file
//
//   onestack_bench_bridge [--quick] [--mode M] [--json FILE]
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "latency_stats.hpp"
#include "onestack/msgs/pose.hpp"
#include "onestack/msgs/sensors.hpp"
#include "onestack/runtime/pipeline.hpp"
#include "onestack/runtime/plugin.hpp"
#include "onestack/runtime/plugin_loader.hpp"
#include "onestack/runtime/scheduler.hpp"

namespace rt = onestack::runtime;
namespace msgs = onestack::msgs;
using SteadyClock = std::chrono::steady_clock;

namespace {

std::int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(SteadyClock::now().time_since_epoch()).count();
}

struct Latencies {
  std::vector<double> pose_us, cloud_us;
  std::atomic<std::uint64_t> pose_seen{0}, cloud_seen{0};
};
Latencies* g_lat = nullptr;

class Source final : public rt::Component {
 public:
  void configure(rt::Context& ctx) override {
    (void)ctx.writer<msgs::Pose>("localization/pose", {.pool_slots = 16, .pool_max = 16});
    (void)ctx.writer<msgs::PointCloud>("sensors/lidar/0", {.pool_slots = 8, .pool_max = 8});
    ctx.set_default_trigger(rt::Trigger::periodic(0.001));  // the bench thread publishes
  }
  void step() override {}
};

template <class T, bool kCloud>
class HopReader final : public rt::Component {
 public:
  void configure(rt::Context& ctx) override {
    port_ = kCloud ? "sensors/lidar/0" : "localization/pose";
    in_ = ctx.reader<T>(port_, rt::ReaderOptions::queue(16));
    ctx.set_default_trigger(rt::Trigger::on_message(port_));
  }
  void step() override {
    while (auto m = in_->take()) {
      const double us = static_cast<double>(now_ns() - m->stamp.count()) * 1e-3;
      auto& v = kCloud ? g_lat->cloud_us : g_lat->pose_us;
      if (v.size() < v.capacity()) v.push_back(us);
      (kCloud ? g_lat->cloud_seen : g_lat->pose_seen).fetch_add(1, std::memory_order_release);
    }
  }

 private:
  std::string port_;
  rt::Reader<T>* in_ = nullptr;
};

const rt::ComponentFactory kSource{"bench_source", "generic", "", [] { return rt::ParamSchema{}; },
                                   []() -> rt::Component* { return new Source(); }};
const rt::ComponentFactory kPoseReader{"bench_pose_reader", "generic", "", [] { return rt::ParamSchema{}; },
                                       []() -> rt::Component* { return new HopReader<msgs::Pose, false>(); }};
const rt::ComponentFactory kCloudReader{"bench_cloud_reader", "generic", "", [] { return rt::ParamSchema{}; },
                                        []() -> rt::Component* { return new HopReader<msgs::PointCloud, true>(); }};

using onestack::bench::latency_stats;
using Stats = onestack::bench::LatencyStats;

pid_t spawn_echo(const std::string& topic, int domain) {
  const pid_t pid = fork();
  if (pid == 0) {
    std::freopen("/dev/null", "w", stdout);
    std::freopen("/dev/null", "w", stderr);
    const std::string d = std::to_string(domain);
    execl(ONESTACK_BINARY, ONESTACK_BINARY, "echo", topic.c_str(), "--domain", d.c_str(), "--timeout", "3600",
          static_cast<char*>(nullptr));
    _exit(127);
  }
  return pid;
}

struct Run {
  std::string mode;
  Stats pose, cloud;
  std::string bridge_pose, bridge_cloud;  // the bridge's counters after the run
};

Run run(const std::string& mode, int domain, int seconds) {
  Latencies lat;
  lat.pose_us.reserve(static_cast<std::size_t>(seconds) * 100 + 16);
  lat.cloud_us.reserve(static_cast<std::size_t>(seconds) * 10 + 16);
  g_lat = &lat;
  rt::PluginRegistry reg;
  reg.add_builtin(&kSource, "bench");
  reg.add_builtin(&kPoseReader, "bench");
  reg.add_builtin(&kCloudReader, "bench");
  const bool recording = mode == "recording";
  const bool bridge = mode != "none" && !recording;
  if (bridge || recording) reg.scan({ONESTACK_PLUGIN_DIR});
  const std::string trip =
      (std::filesystem::temp_directory_path() / ("onestack_bench_trip_" + std::to_string(getpid()) + ".mcap")).string();
  std::string yaml =
      "clock: system\nscheduler: {mode: realtime, threads: 2}\ndiagnostics: {rate_hz: 1}\ncomponents:\n"
      "  - {name: src, component: bench_source}\n"
      "  - {name: pose_reader, component: bench_pose_reader}\n"
      "  - {name: cloud_reader, component: bench_cloud_reader}\n";
  if (bridge)
    yaml += "  - {name: dds, component: dds_bridge, params: {domain: " + std::to_string(domain) +
            ", outbound: [localization/pose, 'sensors/lidar/0 depth=2']}}\n";
  if (recording)
    yaml += "  - {name: rec, component: mcap_recorder, params: {file: " + trip +
            ", topics: [localization/pose, sensors/lidar/0]}}\n";
  rt::Pipeline p(rt::PipelineConfig::parse(yaml, "bridge_bench.yaml"), reg);
  auto* pose_topic = static_cast<rt::Topic<msgs::Pose>*>(p.topic("localization/pose"));
  auto* cloud_topic = static_cast<rt::Topic<msgs::PointCloud>*>(p.topic("sensors/lidar/0"));
  {
    std::vector<rt::Loan<msgs::PointCloud>> loans;  // fill every cloud slot once
    while (auto l = cloud_topic->pool().loan()) {
      l->points.assign(57'600, msgs::PointXYZI{1, 2, 0.5f, 0.3f, 7, 0});
      loans.push_back(std::move(l));
    }
  }
  auto sched = rt::make_scheduler(p.config().scheduler);
  std::thread runner([&] { sched->run(p, rt::Duration{0}); });
  while (!p.started()) std::this_thread::sleep_for(std::chrono::milliseconds(1));

  std::vector<pid_t> readers;
  if (bridge) {
    readers = {spawn_echo("localization/pose", domain), spawn_echo("sensors/lidar/0", domain)};
    std::this_thread::sleep_for(std::chrono::seconds(3));  // discovery and matching
    if (mode == "stalled" || mode == "crashed") {
      for (pid_t r : readers) kill(r, mode == "stalled" ? SIGSTOP : SIGKILL);
      std::this_thread::sleep_for(std::chrono::seconds(1));
    }
  }
  lat.pose_us.clear();
  lat.cloud_us.clear();
  // 100 Hz pose, every 10th period a cloud; the next message waits for the period.
  const auto t0 = SteadyClock::now();
  for (int i = 0; i < seconds * 100; ++i) {
    std::this_thread::sleep_until(t0 + std::chrono::milliseconds(10) * i);
    if (auto l = pose_topic->pool().loan()) {
      l->stamp = rt::Time(now_ns());
      pose_topic->publish(std::move(l).freeze(), p.clock().now());
    }
    if (i % 10 == 0)
      if (auto l = cloud_topic->pool().loan()) {
        l->stamp = rt::Time(now_ns());
        cloud_topic->publish(std::move(l).freeze(), p.clock().now());
      }
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  Run r{mode, latency_stats(lat.pose_us), latency_stats(lat.cloud_us), "", ""};
  p.request_stop();
  runner.join();
  if (bridge)  // the bridge reports its final counts when it stops
    for (const auto& kv : p.slot("dds")->status().snapshot().values) {
      if (kv.key == "rt/localization/pose") r.bridge_pose = kv.value;
      if (kv.key == "rt/sensors/lidar_0") r.bridge_cloud = kv.value;
    }
  if (recording) {  // so does the recorder
    for (const auto& kv : p.slot("rec")->status().snapshot().values) {
      if (kv.key == "localization/pose") r.bridge_pose = kv.value;
      if (kv.key == "sensors/lidar/0") r.bridge_cloud = kv.value;
      if (kv.key == "queue_dropped") r.bridge_cloud += ", queue_dropped " + kv.value;
    }
    std::remove(trip.c_str());
  }
  for (pid_t pid : readers) {  // a clean exit frees their shared-memory segments
    kill(pid, SIGCONT);
    kill(pid, SIGTERM);
    waitpid(pid, nullptr, 0);
  }
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  int seconds = 20;
  std::string json_file;
  std::vector<std::string> modes = {"none", "active", "stalled", "crashed", "recording"};
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--quick") seconds = 5;
    else if (a == "--mode" && i + 1 < argc) modes = {argv[++i]};
    else if (a == "--json" && i + 1 < argc) json_file = argv[++i];
    else {
      std::fprintf(stderr, "usage: onestack_bench_bridge [--quick] [--mode none|active|stalled|crashed|recording] [--json FILE]\n");
      return 2;
    }
  }
  const int domain = 200 + static_cast<int>(getpid() % 30);
  nlohmann::json out = nlohmann::json::array();
  std::printf("%-8s | %-32s | %-32s | bridge counters (pose; cloud)\n", "mode", "pose median / p99 / max us",
              "cloud median / p99 / max us");
  for (const auto& m : modes) {
    const char* mode = m.c_str();
    const Run r = run(mode, domain, seconds);
    std::printf("%-8s | %8.1f / %8.1f / %8.1f     | %8.1f / %8.1f / %8.1f     | %s; %s\n", mode, r.pose.median,
                r.pose.p99, r.pose.max, r.cloud.median, r.cloud.p99, r.cloud.max, r.bridge_pose.c_str(),
                r.bridge_cloud.c_str());
    std::fflush(stdout);
    out.push_back({{"mode", mode},
                   {"pose", {{"median_us", r.pose.median}, {"p99_us", r.pose.p99}, {"max_us", r.pose.max}, {"n", r.pose.n}}},
                   {"cloud", {{"median_us", r.cloud.median}, {"p99_us", r.cloud.p99}, {"max_us", r.cloud.max}, {"n", r.cloud.n}}},
                   {"bridge_pose", r.bridge_pose},
                   {"bridge_cloud", r.bridge_cloud}});
  }
  if (!json_file.empty()) std::ofstream(json_file) << out.dump(2) << "\n";
  return 0;
}
