#pragma once
// A pipeline: the components of one pipeline file, created from plugin factories,
// validated, configured and wired, ready for a scheduler to run. Building checks
// everything (factories, parameters, ports, types, triggers) before any component starts.
#include <atomic>
#include <condition_variable>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "onestack/runtime/clock.hpp"
#include "onestack/runtime/component.hpp"
#include "onestack/runtime/diagnostics.hpp"
#include "onestack/runtime/pipeline_config.hpp"
#include "onestack/runtime/plugin_loader.hpp"

namespace onestack::runtime {

enum class ComponentState { kConfigured, kRunning, kError, kDisabled, kStopped };
const char* to_string(ComponentState s);

inline constexpr const char* kDiagnosticsTopic = "diagnostics/summary";

class Pipeline;

// One component instance with its context, trigger and fault bookkeeping.
class ComponentSlot {
 public:
  // The component goes first: its destructor may still use its context, logger and status
  // (a disabled component is never stopped, so its threads may run until here).
  ~ComponentSlot();
  const std::string& name() const { return config_.name; }
  const std::string& factory_name() const { return config_.component; }
  const SourceLocation& where() const { return config_.where; }  // in the pipeline file
  const std::string& stage() const { return stage_; }
  const Trigger& trigger() const { return trigger_; }
  int priority() const { return config_.priority; }
  ComponentState state() const { return state_.load(); }
  std::uint64_t steps() const { return steps_.load(); }
  std::uint64_t faults() const { return faults_.load(); }
  std::uint64_t restarts() const { return restarts_.load(); }
  std::uint64_t overruns() const { return overruns_.load(); }  // steps longer than the deadline
  std::string last_error() const;
  Duration deadline() const { return deadline_; }
  Duration hung_after() const { return hung_after_; }
  // True while a step declared hung by the watchdog has not returned.
  bool hung() const {
    const std::uint64_t seq = step_seq_.load(std::memory_order_acquire);
    return (seq & 1) != 0 && hung_seq_.load(std::memory_order_acquire) == seq;
  }
  bool in_step() const { return (step_seq_.load(std::memory_order_acquire) & 1) != 0; }
  // True while a thread is inside the component: anywhere in execute() (a hung step
  // included) or in the pipeline's start()/stop() of it. Until then it must not be destroyed.
  bool busy() const { return busy_.load(std::memory_order_acquire); }
  const std::vector<std::string>& inputs() const { return inputs_; }    // topic names
  const std::vector<std::string>& outputs() const { return outputs_; }  // topic names
  // Topic an input port is wired to ("" if the component has no such input).
  std::string input_topic(const std::string& port) const;
  StatusReporter& status() { return status_; }
  const StatusReporter& status() const { return status_; }
  spdlog::logger& log() const { return *logger_; }

  // Runs one step under the fault policy. Called by schedulers only, never concurrently.
  void execute();

 private:
  friend class Pipeline;
  friend class ContextImpl;
  friend class Context;
  void handle_fault(const std::string& what);
  void handle_fault_locked(const std::string& what);  // fault_mutex_ held
  // The watchdog: the step numbered `seq` has run for `for_how_long`.
  void declare_hung(std::uint64_t seq, Duration for_how_long);

  Pipeline* pipeline_ = nullptr;
  ComponentConfig config_;
  std::string stage_;
  const ComponentFactory* factory_ = nullptr;
  std::unique_ptr<Component> component_;
  std::unique_ptr<ContextImpl> context_impl_;
  std::unique_ptr<Context> context_;  // lives as long as the component
  Params params_;
  Trigger trigger_;
  Trigger default_trigger_;
  std::shared_ptr<spdlog::logger> logger_;
  StatusReporter status_;
  std::vector<std::string> inputs_, outputs_, ports_in_, ports_out_;
  std::atomic<ComponentState> state_{ComponentState::kConfigured};
  std::atomic<std::uint64_t> steps_{0}, faults_{0}, restarts_{0}, overruns_{0};
  std::atomic<std::uint64_t> step_seq_{0};  // odd while inside step()
  std::atomic<std::uint64_t> hung_seq_{0};  // the step the watchdog declared hung
  std::atomic<bool> busy_{false};
  std::atomic<std::uint64_t> ok_steps_since_restart_{0};
  bool simulated_ = false;
  std::atomic<std::int64_t> last_overrun_ns_{0};
  Duration deadline_{0}, hung_after_{0};
  // Fault bookkeeping: written by the step's thread and the watchdog, read by diagnostics.
  mutable std::mutex fault_mutex_;
  std::string last_error_;
  Duration backoff_{0};
  Time restart_at_{0};
  Time healthy_since_{0};  // last (re)start
  int restarts_in_row_ = 0;
  std::uint64_t overruns_reported_ = 0;  // by diagnostics (its mutex)
};

// The component whose code runs on this thread now: inside its slot's execute() (a step or
// a restart) or the pipeline's start()/stop() of it; nullptr anywhere else. For tools that
// attribute work to components, such as the tests' allocation counter. A thread-local read.
const ComponentSlot* current_component() noexcept;

struct BuildReport {
  std::vector<std::string> warnings;  // e.g. an input nobody writes (external source)
};

class Pipeline {
 public:
  // Builds and configures; throws ConfigError / PluginError / WiringError on any problem.
  Pipeline(PipelineConfig config, PluginRegistry& registry);
  // Builds with a clock supplied by the caller (tests, embedding).
  Pipeline(PipelineConfig config, PluginRegistry& registry, std::unique_ptr<Clock> clock);
  ~Pipeline();
  Pipeline(const Pipeline&) = delete;
  Pipeline& operator=(const Pipeline&) = delete;

  const PipelineConfig& config() const { return config_; }
  const BuildReport& report() const { return report_; }
  Clock& clock() { return *clock_; }
  SimulatedClock* simulated_clock() { return dynamic_cast<SimulatedClock*>(clock_.get()); }

  const std::vector<std::unique_ptr<ComponentSlot>>& slots() const { return slots_; }
  ComponentSlot* slot(const std::string& name) const;
  TopicBase* topic(const std::string& name) const;
  std::vector<TopicBase*> topics() const;

  void expect_topic(const std::string& topic, TopicExpectation expectation);
  // Sees every publication on every topic (set before start).
  void set_publish_observer(PublishObserver observer);

  // Lifecycle (called by schedulers): start every component, stop every component.
  void start();
  void stop();
  bool started() const { return started_; }

  // Any thread, and async-signal-safe: asks the scheduler to end the run.
  void request_stop(int exit_code = 0);
  bool stop_requested() const { return stop_requested_.load(std::memory_order_acquire); }
  int exit_code() const { return exit_code_.load(); }

  DiagnosticSummary diagnostics(Time now);
  // The same into `sum`, reusing its storage.
  void diagnostics_into(Time now, DiagnosticSummary& sum);

  // Called on the watchdog's thread when a stop was requested and a step still has not
  // returned watchdog.exit_grace later (the scheduler cannot end the run): it should end
  // the process. Without one the watchdog only logs. Set before start.
  void set_hang_handler(std::function<void(const std::string& why)> handler) { hang_handler_ = std::move(handler); }

 private:
  friend class ContextImpl;
  friend class ComponentSlot;
  void build(PluginRegistry& registry);
  void check_wiring();
  TopicBase* resolve_topic(ComponentSlot& slot, const std::string& port, const TypeId& type,
                           bool as_writer, bool latched, Context::TopicMaker make);
  friend class Context;

  PipelineConfig config_;
  std::unique_ptr<Clock> clock_;
  std::map<std::string, std::unique_ptr<TopicBase>> topics_;
  std::vector<std::unique_ptr<ComponentSlot>> slots_;
  std::map<std::string, TopicExpectation> expectations_;
  std::map<std::string, std::uint64_t> last_counts_;
  Time last_diag_{-1};
  std::mutex diag_mutex_;
  BuildReport report_;
  void watchdog_loop();
  // The watchdog's last resort comes this long after the scheduler's own exit grace.
  static constexpr Duration kExitMargin = std::chrono::milliseconds(300);
  std::thread watchdog_;
  std::mutex watchdog_mutex_;
  std::condition_variable watchdog_cv_;
  bool watchdog_quit_ = false;
  std::function<void(const std::string&)> hang_handler_;
  bool started_ = false;
  Time started_at_{0};  // clock time of start() (fault injection counts from it)
  std::atomic<bool> stop_requested_{false};
  std::atomic<int> exit_code_{0};
};

}  // namespace onestack::runtime
