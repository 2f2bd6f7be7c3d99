// The whole closed loop (simulator, LiDAR perception, every stage, judge) in its steady
// state: the heap allocations of each component between two instants of simulated time,
// counted by the replaced global operator new and attributed to the component whose code
// runs on the allocating thread (runtime::current_component()). Own executable: the
// replacement applies to the whole program.
#include <catch2/catch.hpp>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include <execinfo.h>
#include <unistd.h>

#include "../../tests/support/counting_new.hpp"
#include "onestack/runtime/scheduler.hpp"
#include "onestack/scenario/scenario.hpp"
#include "onestack/topics.hpp"
#include "onestack/vehicles/vehicle.hpp"
#include "test_support.hpp"

using namespace onestack;
using namespace onestack::runtime;
namespace fs = std::filesystem;

namespace {

// Set between the probe's two instants.
std::atomic<bool> g_in_window{false};
// ONESTACK_ALLOC_TRACE=<component name> (or '*' for all): a stack trace (stderr) for each
// allocation of that component inside the window, followed by a line "-- <name>", to find
// what allocates. Unset: no traces.
const char* g_trace = std::getenv("ONESTACK_ALLOC_TRACE");

const void* attribute() noexcept {
  const ComponentSlot* s = current_component();
  if (g_trace && s && g_in_window.load(std::memory_order_relaxed) && (s->name() == g_trace || std::string_view(g_trace) == "*")) {
    void* frames[24];
    const int n = ::backtrace(frames, 24);
    ::backtrace_symbols_fd(frames, n, 2);
    const std::string_view tail = "-- ";
    (void)!::write(2, tail.data(), tail.size());
    (void)!::write(2, s->name().data(), s->name().size());
    (void)!::write(2, "\n", 1);
  }
  return s;
}

// Copies every component's count at two instants of simulated time, without allocating.
class AllocProbe : public Component {
 public:
  static inline double from_s = 0, to_s = 0;
  static inline std::array<std::uint64_t, test::kMaxKeys> at_from{}, at_to{};
  static inline std::array<const void*, test::kMaxKeys> keys{};
  static inline std::uint64_t unattributed_from = 0, unattributed_to = 0;
  static inline bool have_from = false, have_to = false;
  static inline const Pipeline* pipeline = nullptr;
  static constexpr std::size_t kMaxSlots = 64;
  static inline std::array<std::uint64_t, kMaxSlots> steps_from{}, steps_to{};
  void configure(Context& ctx) override {
    ctx_ = &ctx;
    ctx.set_default_trigger(Trigger::periodic(100));
  }
  void step() override {
    const double t = to_seconds(ctx_->now());
    if (!have_from && t >= from_s) {
      snapshot(at_from, unattributed_from);
      steps(steps_from);
      have_from = true;
      g_in_window = true;
    }
    if (!have_to && t >= to_s) {
      g_in_window = false;
      snapshot(at_to, unattributed_to);
      steps(steps_to);
      have_to = true;
    }
  }

 private:
  static void steps(std::array<std::uint64_t, kMaxSlots>& into) {
    const auto& slots = pipeline->slots();
    for (std::size_t i = 0; i < slots.size() && i < kMaxSlots; ++i) into[i] = slots[i]->steps();
  }
  static void snapshot(std::array<std::uint64_t, test::kMaxKeys>& into, std::uint64_t& unattributed) {
    for (std::size_t i = 0; i < test::kMaxKeys; ++i) {
      keys[i] = test::g_by_key[i].key.load();
      into[i] = test::g_by_key[i].count.load();
    }
    unattributed = test::g_unattributed.load();
  }
  Context* ctx_ = nullptr;
};
const ComponentFactory kProbe{"alloc_probe", "generic", "", []() { return ParamSchema{}; },
                              []() -> Component* { return new AllocProbe(); }};

void set_param(ComponentConfig& c, const std::string& key, const std::string& value) {
  if (!c.params || !c.params.IsMap()) c.params = YAML::Node(YAML::NodeType::Map);
  c.params[key] = value;
}

struct Row {
  std::string name, component;
  std::uint64_t steps = 0, allocations = 0;  // inside the window
  bool healthy = false;                      // running at the end
};

// Runs `scenario` with `vehicle` on the shipped closed_loop.yaml (filled in as
// `onestack scenario run` does) and counts per component from `from_s` to `to_s`.
std::vector<Row> count_closed_loop(const std::string& scenario, const std::string& vehicle, double from_s, double to_s) {
  const fs::path scenario_file = test::source_dir() / "configs" / "scenarios" / (scenario + ".yaml");
  const fs::path vehicle_file = test::source_dir() / "vehicles" / (vehicle + ".yaml");
  const fs::path report_dir = fs::temp_directory_path() / ("onestack_alloc_" + std::to_string(::getpid())) / (scenario + "_" + vehicle);
  const auto sc = scenario::Scenario::load(scenario_file);
  PluginRegistry reg;
  test::load_project_plugins(reg);
  reg.add_builtin(&kProbe, "test");
  PipelineConfig cfg = PipelineConfig::load(test::source_dir() / "configs" / "closed_loop.yaml");
  std::size_t lidars = 0;
  for (const auto& m : vehicles::VehicleDescription::load(vehicle_file).sensors) lidars += m.type == "lidar";
  for (auto& c : cfg.components) {
    const ParamSchema schema = reg.find(c.component).schema();
    if (schema.find("scenario")) set_param(c, "scenario", scenario_file.string());
    if (schema.find("vehicle")) set_param(c, "vehicle", vehicle_file.string());
    if (schema.find("rules")) set_param(c, "rules", sc.rules);
    if (schema.find("lidar_count")) set_param(c, "lidar_count", std::to_string(lidars));
    if (schema.find("report_dir")) set_param(c, "report_dir", report_dir.string());
    if (c.component == "lanelet2_map_loader") set_param(c, "file", sc.map.string());
  }
  ComponentConfig probe;
  probe.name = "alloc_probe";
  probe.component = "alloc_probe";
  cfg.components.push_back(probe);
  AllocProbe::from_s = from_s;
  AllocProbe::to_s = to_s;
  AllocProbe::have_from = AllocProbe::have_to = false;
  Pipeline p(std::move(cfg), reg);
  topics::apply_topic_table(p);
  REQUIRE(p.slots().size() <= AllocProbe::kMaxSlots);
  AllocProbe::pipeline = &p;
  // A fresh table per run: a slot of this pipeline may sit where one of the last run did.
  for (auto& k : test::g_by_key) k.key = nullptr, k.count = 0;
  test::g_unattributed = 0;
  test::g_attribute_to = &attribute;
  make_scheduler(p.config().scheduler)->run(p, from_seconds(to_s + 0.5));
  test::g_attribute_to = nullptr;
  REQUIRE(AllocProbe::have_to);
  std::vector<Row> rows;
  for (std::size_t i = 0; i < p.slots().size(); ++i) {
    const auto& s = p.slots()[i];
    Row r{s->name(), s->factory_name(), AllocProbe::steps_to[i] - AllocProbe::steps_from[i], 0,
          s->state() == ComponentState::kRunning || s->state() == ComponentState::kStopped};
    for (std::size_t k = 0; k < test::kMaxKeys; ++k)
      if (AllocProbe::keys[k] == s.get()) r.allocations = AllocProbe::at_to[k] - AllocProbe::at_from[k];
    rows.push_back(r);
  }
  rows.push_back({"(outside any component)", "runtime", 0, AllocProbe::unattributed_to - AllocProbe::unattributed_from, true});
  std::printf("\n%s / %s, allocations from %.0f s to %.0f s of simulated time:\n", scenario.c_str(), vehicle.c_str(), from_s, to_s);
  for (const auto& r : rows)
    std::printf("  %-26s %-30s %8llu allocations in %6llu steps\n", r.name.c_str(), r.component.c_str(),
                static_cast<unsigned long long>(r.allocations), static_cast<unsigned long long>(r.steps));
  fs::remove_all(report_dir.parent_path());
  return rows;
}

}  // namespace

// Not held to zero, only tabled: the simulator's traffic (sim_world re-plans its actors'
// lane changes every step) and the judge (it keeps every frame for its report). Neither
// runs on a vehicle; every other component of the loop does, or stands in for a sensor.
bool harness_only(const std::string& factory) { return factory == "sim_world" || factory == "sim_judge"; }

TEST_CASE("the closed loop's steady state allocates nothing, per component") {
  const std::string scenario = GENERATE(as<std::string>{}, "urban_dense_traffic", "urban_red_light_queue");
  const std::string vehicle = GENERATE(as<std::string>{}, "cocar", "ez10_shuttle");
  INFO(scenario << " / " << vehicle);
  // From the end of the warm-up to near the end of either scenario: the dense traffic's
  // overtaking, the queue at the red light and its start on green at 30 s.
  const auto rows = count_closed_loop(scenario, vehicle, 10.0, 60.0);
  for (const auto& r : rows) {
    INFO(r.name << " (" << r.component << ")");
    CHECK(r.healthy);
    // Every component worked in the window (the map loader and the mission request only
    // publish once), and the runtime outside the components allocates nothing either.
    if (r.component != "lanelet2_map_loader" && r.component != "sim_mission_request" && r.component != "runtime")
      CHECK(r.steps > 0);
    if (r.component == "lidar_perception" || r.component == "centerline_planner") CHECK(r.steps >= 400);
    if (!harness_only(r.component)) CHECK(r.allocations == 0);
  }
  // The counter and its attribution work: the harness's traffic allocates in the window.
  std::uint64_t harness = 0;
  for (const auto& r : rows) harness += harness_only(r.component) ? r.allocations : 0;
  CHECK(harness > 0);
}
