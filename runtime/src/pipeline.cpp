// Pipeline building (factories, parameters, configure, wiring) and fault handling.
#include "onestack/runtime/pipeline.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "scheduler_internal.hpp"

namespace onestack::runtime {

const char* to_string(ComponentState s) {
  switch (s) {
    case ComponentState::kConfigured: return "configured";
    case ComponentState::kRunning: return "running";
    case ComponentState::kError: return "error";
    case ComponentState::kDisabled: return "disabled";
    case ComponentState::kStopped: return "stopped";
  }
  return "?";
}

class ContextImpl {
 public:
  ContextImpl(Pipeline* p, ComponentSlot* s) : pipeline(p), slot(s) {}
  Pipeline* pipeline;
  ComponentSlot* slot;
  bool configuring = true;
};

const std::string& Context::name() const { return impl_->slot->name(); }
const Params& Context::params() const { return impl_->slot->params_; }
const Clock& Context::clock() const { return impl_->pipeline->clock(); }
spdlog::logger& Context::log() const { return impl_->slot->log(); }
StatusReporter& Context::status() const { return impl_->slot->status(); }
std::string Context::topic_for(const std::string& port) const {
  const auto& remap = impl_->slot->config_.remap;
  auto it = remap.find(port);
  return it == remap.end() ? port : it->second;
}
Duration Context::silence_timeout(const std::string& port) const {
  const auto& ex = impl_->pipeline->expectations_;
  auto it = ex.find(topic_for(port));
  return it == ex.end() ? Duration{0} : it->second.timeout;
}
std::string Context::resolve_path(const std::string& path) const {
  std::filesystem::path p(path);
  if (p.empty() || p.is_absolute()) return path;
  const std::filesystem::path base = impl_->pipeline->config().file.parent_path();
  return (base / p).lexically_normal().string();
}
ComponentSlot::~ComponentSlot() { component_.reset(); }

void Context::set_default_trigger(Trigger t) { impl_->slot->default_trigger_ = std::move(t); }
TopicBase* Context::resolve(const std::string& port, const TypeId& type, bool as_writer, bool latched,
                            TopicMaker make) {
  if (!impl_->configuring)
    throw WiringError("component '" + name() + "': ports can only be declared in configure()");
  return impl_->pipeline->resolve_topic(*impl_->slot, port, type, as_writer, latched, make);
}

namespace {

// The runtime's own component: aggregates component and topic health into a summary.
class DiagnosticsComponent final : public Component {
 public:
  explicit DiagnosticsComponent(Pipeline* p) : pipeline_(p) {}
  void configure(Context& ctx) override {
    ctx_ = &ctx;
    out_ = ctx.writer<DiagnosticSummary>(kDiagnosticsTopic, {.latched = true});
  }
  void step() override {
    // Into a slot of the topic's pool: refilled in place, no allocation while all is well.
    if (auto loan = out_.loan()) {
      pipeline_->diagnostics_into(ctx_->now(), *loan);
      out_.publish(std::move(loan));
    } else {
      out_.publish(pipeline_->diagnostics(ctx_->now()));
    }
  }

 private:
  Pipeline* pipeline_;
  Context* ctx_ = nullptr;
  Writer<DiagnosticSummary> out_;
};

ComponentFactory kDiagnosticsFactory{"runtime_diagnostics", "generic",
                                     "aggregates component and topic health into diagnostics/summary",
                                     []() { return ParamSchema{}; }, []() -> Component* { return nullptr; }};

std::shared_ptr<spdlog::sinks::sink> shared_sink() {
  static auto sink = std::make_shared<spdlog::sinks::stderr_color_sink_mt>();
  return sink;
}

}  // namespace

Pipeline::Pipeline(PipelineConfig config, PluginRegistry& registry)
    : Pipeline(config, registry, make_clock(config.clock)) {}

Pipeline::Pipeline(PipelineConfig config, PluginRegistry& registry, std::unique_ptr<Clock> clock)
    : config_(std::move(config)), clock_(std::move(clock)) {
  for (const auto& [name, e] : config_.topics) expectations_[name] = e;
  build(registry);
}

Pipeline::~Pipeline() {
  if (started_) stop();
  // A step left behind (hung) still runs inside these objects on some thread: freeing
  // them would pull memory from under it. Wait a grace period, then end the process
  // rather than crash it later (onestack run never gets here: it exits first).
  const auto until = std::chrono::steady_clock::now() + config_.watchdog.exit_grace;
  for (const auto& s : slots_)
    while (s->busy()) {
      if (std::chrono::steady_clock::now() > until) {
        s->log().critical("still inside step() as its pipeline is destroyed: ending the process (exit 3)");
        spdlog::shutdown();
        std::_Exit(3);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  slots_.clear();  // components die before the topics they point into
  topics_.clear();
}

void Pipeline::build(PluginRegistry& registry) {
  const std::string file = config_.file.string();
  // 1. Every factory exists and every parameter block is valid: nothing is created before.
  std::vector<Params> params;
  std::vector<const ComponentFactory*> factories;
  for (const auto& c : config_.components) {
    const ComponentFactory* f = registry.try_find(c.component);
    if (!f) {
      try {
        registry.find(c.component);
      } catch (const PluginError& e) {
        throw ConfigError(c.component_where, "component '" + c.name + "': " + e.what());
      }
    }
    factories.push_back(f);
    ParamSchema schema;
    try {
      schema = f->schema();
    } catch (const std::exception& e) {
      throw ConfigError(c.component_where, "component '" + c.name + "' (" + c.component +
                                               "): its parameter schema is invalid: " + e.what());
    }
    params.push_back(Params::from_yaml(schema, c.params, file));
  }
  // 2. Create and configure.
  auto make_slot = [&](const ComponentConfig& c, const ComponentFactory* f, Params p,
                       std::unique_ptr<Component> comp) {
    auto slot = std::make_unique<ComponentSlot>();
    slot->pipeline_ = this;
    slot->config_ = c;
    slot->stage_ = f->stage;
    slot->factory_ = f;
    slot->params_ = std::move(p);
    slot->logger_ = std::make_shared<spdlog::logger>(c.name, shared_sink());
    slot->logger_->set_level(spdlog::level::from_str(c.log_level.empty() ? config_.log_level : c.log_level));
    slot->status_.set_name(c.name);
    slot->component_ = std::move(comp);
    slot->context_impl_ = std::make_unique<ContextImpl>(this, slot.get());
    slots_.push_back(std::move(slot));
    ComponentSlot& s = *slots_.back();
    s.context_ = std::make_unique<Context>(s.context_impl_.get());
    try {
      s.component_->configure(*s.context_);
    } catch (const std::exception& e) {
      throw ConfigError(c.where, "component '" + c.name + "' (" + c.component + ") failed to configure: " + e.what());
    }
    s.context_impl_->configuring = false;
    s.trigger_ = c.has_trigger ? c.trigger : s.default_trigger_;
    if (c.has_deadline) s.deadline_ = c.deadline;
    else if (s.trigger_.kind == Trigger::Kind::kPeriodic) s.deadline_ = period_from_hz(s.trigger_.rate_hz);
    s.hung_after_ = c.has_hung ? c.hung : config_.watchdog.hung;
    s.simulated_ = clock_->is_simulated();
    if (c.inject.mode != FaultInjection::Mode::kNone && !s.simulated_)
      throw ConfigError(c.where, "component '" + c.name + "': inject_fault is for simulated runs only (clock: simulated)");
    if (s.hung_after_.count() > 0 && s.deadline_ > s.hung_after_) {
      // A deadline given is never changed behind the user's back; one taken from a slow
      // trigger's period is capped there (a step that long is declared hung first anyway).
      if (c.has_deadline)
        throw ConfigError(c.where, "component '" + c.name + "': deadline_ms (" +
                                       std::to_string(to_seconds(s.deadline_) * 1e3) + ") exceeds hung_ms (" +
                                       std::to_string(to_seconds(s.hung_after_) * 1e3) + "): an overrun comes before a hang");
      s.deadline_ = s.hung_after_;
    }
  };
  for (std::size_t i = 0; i < config_.components.size(); ++i) {
    const auto& c = config_.components[i];
    std::unique_ptr<Component> comp;
    try {
      comp.reset(factories[i]->create());
    } catch (const std::exception& e) {
      throw ConfigError(c.where, "component '" + c.name + "': factory threw: " + e.what());
    }
    if (!comp) throw ConfigError(c.where, "component '" + c.name + "': factory returned null");
    make_slot(c, factories[i], std::move(params[i]), std::move(comp));
  }
  // The runtime's diagnostics aggregator, as an ordinary periodic component.
  ComponentConfig dc;
  dc.name = "runtime/diagnostics";
  dc.component = kDiagnosticsFactory.name;
  dc.has_trigger = true;
  dc.trigger = Trigger::periodic(config_.diagnostics_rate_hz);
  dc.priority = -100;
  dc.fault.policy = FaultPolicy::kRestart;
  make_slot(dc, &kDiagnosticsFactory, Params{}, std::make_unique<DiagnosticsComponent>(this));
  check_wiring();
}

TopicBase* Pipeline::resolve_topic(ComponentSlot& slot, const std::string& port, const TypeId& type,
                                   bool as_writer, bool latched, Context::TopicMaker make) {
  const std::string name = Context(slot.context_impl_.get()).topic_for(port);
  auto it = topics_.find(name);
  if (it == topics_.end()) it = topics_.emplace(name, make(name)).first;
  TopicBase* t = it->second.get();
  if (!(t->type() == type)) {
    std::string other = t->has_writer() ? "written by '" + t->writer() + "'" : "read by others";
    throw WiringError("topic '" + name + "': component '" + slot.name() + "' port '" + port + "' uses " +
                      type.str() + ", but the topic (" + other + ") carries " + t->type().str());
  }
  if (as_writer) {
    if (t->has_writer() && t->writer() != slot.name())
      throw WiringError("topic '" + name + "' has two writers: '" + t->writer() + "' and '" + slot.name() +
                        "' (each topic has exactly one writer)");
    t->set_writer(slot.name());
    if (latched) t->set_latched(true);
    slot.ports_out_.push_back(port);
    slot.outputs_.push_back(name);
  } else {
    slot.ports_in_.push_back(port);
    slot.inputs_.push_back(name);
  }
  return t;
}

void Pipeline::check_wiring() {
  const std::string file = config_.file.string();
  for (const auto& s : slots_) {
    for (const auto& [port, topic] : s->config_.remap) {
      const bool known = std::count(s->ports_in_.begin(), s->ports_in_.end(), port) +
                         std::count(s->ports_out_.begin(), s->ports_out_.end(), port);
      if (!known) {
        std::string ports;
        for (const auto& p : s->ports_in_) ports += (ports.empty() ? "" : ", ") + p;
        for (const auto& p : s->ports_out_) ports += (ports.empty() ? "" : ", ") + p;
        throw ConfigError(s->config_.where, "component '" + s->name() + "': remap names port '" + port +
                                                "', which it does not have (ports: " + ports + ")");
      }
    }
    const Trigger& t = s->trigger_;
    if (t.kind == Trigger::Kind::kNone)
      throw ConfigError(s->config_.where, "component '" + s->name() + "' has no trigger: add trigger: {periodic_hz: N} or {on_message: PORT}");
    if (t.kind == Trigger::Kind::kOnMessage &&
        std::find(s->ports_in_.begin(), s->ports_in_.end(), t.port) == s->ports_in_.end()) {
      std::string ports;
      for (const auto& p : s->ports_in_) ports += (ports.empty() ? "" : ", ") + p;
      throw ConfigError(s->config_.where, "component '" + s->name() + "': trigger on_message '" + t.port +
                                              "' is not one of its inputs (" + (ports.empty() ? "none" : ports) + ")");
    }
  }
  for (const auto& [name, t] : topics_)
    if (!t->has_writer()) {
      std::string readers;
      bool all_optional = true;
      for (const auto* r : t->readers()) {
        readers += (readers.empty() ? "" : ", ") + r->owner();
        all_optional = all_optional && r->options().optional;
      }
      if (all_optional) continue;
      report_.warnings.push_back("topic '" + name + "' has no writer in this pipeline (read by " + readers +
                                 "); it must come from outside (e.g. the DDS bridge)");
    }
  for (const auto& [name, e] : expectations_)
    if (!topics_.count(name))
      report_.warnings.push_back("topic expectation for '" + name + "', but no component uses that topic");
}

ComponentSlot* Pipeline::slot(const std::string& name) const {
  for (const auto& s : slots_)
    if (s->name() == name) return s.get();
  return nullptr;
}

TopicBase* Pipeline::topic(const std::string& name) const {
  auto it = topics_.find(name);
  return it == topics_.end() ? nullptr : it->second.get();
}

std::vector<TopicBase*> Pipeline::topics() const {
  std::vector<TopicBase*> out;
  for (const auto& [n, t] : topics_) out.push_back(t.get());
  return out;
}

void Pipeline::expect_topic(const std::string& topic, TopicExpectation e) {
  // The pipeline file wins over defaults (e.g. the interfaces' topic table).
  if (!config_.topics.count(topic)) expectations_[topic] = e;
}

void Pipeline::set_publish_observer(PublishObserver observer) {
  for (auto& [n, t] : topics_) t->set_observer(observer);
}

namespace {
thread_local const ComponentSlot* tl_current_component = nullptr;

// Marks a slot busy while a thread is in its component (a step, a restart, the pipeline's
// start or stop of it), and makes it this thread's current component meanwhile.
struct BusyScope {
  std::atomic<bool>& flag;
  const ComponentSlot* previous;
  BusyScope(std::atomic<bool>& f, const ComponentSlot* slot) : flag(f), previous(tl_current_component) {
    flag.store(true, std::memory_order_relaxed);
    tl_current_component = slot;
  }
  ~BusyScope() {
    tl_current_component = previous;
    flag.store(false, std::memory_order_release);
  }
  BusyScope(const BusyScope&) = delete;
  BusyScope& operator=(const BusyScope&) = delete;
};
}  // namespace

const ComponentSlot* current_component() noexcept { return tl_current_component; }

void Pipeline::start() {
  if (started_) return;
  // The watchdog first: a start() that hangs must not keep Ctrl-C from ending the run.
  watchdog_quit_ = false;
  watchdog_ = std::thread([this] { watchdog_loop(); });
  started_at_ = clock_->now();
  for (auto& s : slots_) {
    BusyScope busy(s->busy_, s.get());
    try {
      s->component_->start();
      s->healthy_since_ = clock_->now();
      s->state_ = ComponentState::kRunning;
      s->status_.ok("running");
    } catch (const std::exception& e) {
      s->handle_fault(std::string("start() threw: ") + e.what());
    } catch (...) {
      s->handle_fault("start() threw a non-standard exception");
    }
  }
  started_ = true;
}

void Pipeline::stop() {
  if (!started_) return;
  for (auto it = slots_.rbegin(); it != slots_.rend(); ++it) {
    auto& s = *it;
    if (s->busy()) {  // left behind in a hung step on another thread
      s->log().error("still inside step(): not stopped");
      continue;
    }
    BusyScope busy(s->busy_, s.get());
    try {
      if (s->state_ != ComponentState::kDisabled) s->component_->stop();
    } catch (const std::exception& e) {
      s->log().error("stop() threw: {}", e.what());
    } catch (...) {
      s->log().error("stop() threw a non-standard exception");
    }
    if (s->state_ == ComponentState::kRunning) s->state_ = ComponentState::kStopped;
  }
  // The watchdog last: a stop() that hangs is watched too.
  {
    std::lock_guard lock(watchdog_mutex_);
    watchdog_quit_ = true;
  }
  watchdog_cv_.notify_all();
  if (watchdog_.joinable()) watchdog_.join();
  started_ = false;
}

void Pipeline::request_stop(int exit_code) {
  if (exit_code != 0) exit_code_.store(exit_code);
  stop_requested_.store(true, std::memory_order_release);
}

std::string ComponentSlot::input_topic(const std::string& port) const {
  for (std::size_t i = 0; i < ports_in_.size(); ++i)
    if (ports_in_[i] == port) return inputs_[i];
  return "";
}

std::string ComponentSlot::last_error() const {
  std::lock_guard lock(fault_mutex_);
  return last_error_;
}

void ComponentSlot::execute() {
  BusyScope busy(busy_, this);  // cleared as the very last thing execute() does
  const ComponentState st = state_.load();
  if (st == ComponentState::kDisabled || st == ComponentState::kStopped) return;
  if (st == ComponentState::kError) {
    // Only `restart` brings a component back; after `stop` it waits for the end of the run.
    if (config_.fault.policy != FaultPolicy::kRestart) return;
    const Time now = pipeline_->clock().now();
    std::string last;
    {
      std::lock_guard lock(fault_mutex_);
      if (now < restart_at_) return;  // still backing off
      last = last_error_;
    }
    try {
      component_->stop();
    } catch (...) {
    }
    try {
      component_->start();
      restarts_.fetch_add(1);
      int in_row = 0;
      {
        std::lock_guard lock(fault_mutex_);
        healthy_since_ = now;
        ok_steps_since_restart_.store(0, std::memory_order_relaxed);
        in_row = restarts_in_row_;
        state_ = ComponentState::kRunning;
      }
      status_.warn("restarted after a fault", {{"restarts", std::to_string(restarts_.load())}, {"last_error", last}});
      logger_->warn("restarted (restart {} in a row, at most {})", in_row, config_.fault.max_restarts);
    } catch (const std::exception& e) {
      handle_fault(std::string("start() threw during restart: ") + e.what());
      return;
    } catch (...) {
      handle_fault("start() threw a non-standard exception during restart");
      return;
    }
  }
  // Overruns are wall time against the deadline, so never measured in simulated time
  // (where they would also make the published diagnostics differ between runs).
  const bool timed = deadline_.count() > 0 && !simulated_;
  const auto t0 = timed ? std::chrono::steady_clock::now() : std::chrono::steady_clock::time_point{};
  // Only this thread writes step_seq_: plain stores, no read-modify-write on the hot path.
  const std::uint64_t seq = step_seq_.load(std::memory_order_relaxed) + 1;
  step_seq_.store(seq, std::memory_order_release);  // odd: inside
  bool ok = false;
  const bool injected = config_.inject.mode != FaultInjection::Mode::kNone &&
                        pipeline_->clock().now() - pipeline_->started_at_ >= config_.inject.after;
  if (injected && config_.inject.mode == FaultInjection::Mode::kSilence) {
    step_seq_.store(seq + 1, std::memory_order_release);
    return;  // running, but doing nothing: its outputs go silent
  }
  try {
    if (injected) throw std::runtime_error("injected fault (inject_fault, mode throw)");
    component_->step();
    steps_.fetch_add(1, std::memory_order_relaxed);
    ok = true;
  } catch (const std::exception& e) {
    handle_fault(std::string("step() threw: ") + e.what());
  } catch (...) {
    handle_fault("step() threw a non-standard exception");
  }
  step_seq_.store(seq + 1, std::memory_order_release);  // even: outside
  if (hung_seq_.load(std::memory_order_acquire) == seq) {
    logger_->warn("step() returned after the watchdog declared it hung");
    ok = false;  // a hung step is no proof of health
  }
  if (ok)  // only this thread writes it: no read-modify-write
    ok_steps_since_restart_.store(ok_steps_since_restart_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
  if (timed) {
    const Duration took = std::chrono::steady_clock::now() - t0;
    if (took > deadline_) {
      overruns_.fetch_add(1, std::memory_order_relaxed);
      last_overrun_ns_.store(took.count(), std::memory_order_relaxed);
    }
  }
}

void ComponentSlot::declare_hung(std::uint64_t seq, Duration for_how_long) {
  std::lock_guard lock(fault_mutex_);
  if (step_seq_.load(std::memory_order_acquire) != seq) return;  // returned meanwhile
  char what[160];
  std::snprintf(what, sizeof what, "step() has not returned for %.0f ms (hung_ms %.0f): hung",
                to_seconds(for_how_long) * 1e3, to_seconds(hung_after_) * 1e3);
  if (simulated_) {
    // Wall time says nothing about a simulated run: a fault (or a STALE in the published
    // diagnostics) would make its outputs depend on the machine. Only say so; the exit
    // path still ends a run that cannot go on.
    logger_->error("{} (simulated time: no fault raised)", what);
    return;
  }
  handle_fault_locked(what);
  hung_seq_.store(seq, std::memory_order_release);  // after the state: whoever sees hung() sees the fault
}

void ComponentSlot::handle_fault(const std::string& what) {
  std::lock_guard lock(fault_mutex_);
  handle_fault_locked(what);
}

void ComponentSlot::handle_fault_locked(const std::string& what) {
  faults_.fetch_add(1);
  last_error_ = what;
  logger_->error("{} -> policy {}", what, to_string(config_.fault.policy));
  status_.error(what);  // the summary adds the fault count beside the runtime's other values
  const FaultConfig& f = config_.fault;
  const Time now = pipeline_->clock().now();
  switch (f.policy) {
    case FaultPolicy::kRestart:
      // A component that ran long enough since its last (re)start, with steps that
      // completed, begins a new row (time spent in one long or hung step does not count).
      if (f.reset_after.count() > 0 && now - healthy_since_ >= f.reset_after &&
          ok_steps_since_restart_.load(std::memory_order_relaxed) > 0) {
        restarts_in_row_ = 0;
        backoff_ = Duration{0};
      }
      if (restarts_in_row_ >= f.max_restarts) {
        state_ = ComponentState::kDisabled;
        logger_->error("disabled after {} restarts in a row", restarts_in_row_);
        status_.error("disabled after " + std::to_string(restarts_in_row_) + " restarts in a row: " + what);
        return;
      }
      ++restarts_in_row_;
      backoff_ = backoff_.count() == 0 ? f.backoff : std::min(backoff_ * 2, f.max_backoff);
      restart_at_ = now + backoff_;
      state_ = ComponentState::kError;
      return;
    case FaultPolicy::kDisable:
      state_ = ComponentState::kDisabled;
      return;
    case FaultPolicy::kStop:
      state_ = ComponentState::kError;
      pipeline_->request_stop(3);
      return;
  }
}

void Pipeline::watchdog_loop() {
  using Steady = std::chrono::steady_clock;
  // Above the scheduler's threads (and on any CPU), so a spinning hung step cannot
  // starve the thread that is to notice it.
  if (const std::string e = internal::set_fifo_priority(pthread_self(), config_.scheduler.fifo_priority, 2); !e.empty())
    spdlog::warn("watchdog: {}", e);
  struct Seen {
    std::uint64_t seq = 0;
    Steady::time_point since;
    bool declared = false;
  };
  std::vector<Seen> seen(slots_.size());
  Steady::time_point stop_seen{};
  bool handled = false;
  std::unique_lock lock(watchdog_mutex_);
  while (!watchdog_quit_) {
    watchdog_cv_.wait_for(lock, config_.watchdog.check);
    if (watchdog_quit_) break;
    const auto now = Steady::now();
    for (std::size_t i = 0; i < slots_.size(); ++i) {
      ComponentSlot& s = *slots_[i];
      const std::uint64_t seq = s.step_seq_.load(std::memory_order_acquire);
      if ((seq & 1) == 0) {
        seen[i].seq = 0;
        continue;
      }
      if (seen[i].seq != seq) {
        seen[i] = {seq, now, false};
        continue;
      }
      if (s.hung_after_.count() > 0 && !seen[i].declared && now - seen[i].since >= s.hung_after_) {
        seen[i].declared = true;
        s.declare_hung(seq, now - seen[i].since);
      }
    }
    if (!stop_requested() || handled) continue;
    if (stop_seen == Steady::time_point{}) stop_seen = now;
    // The last resort, after the scheduler's own grace (realtime: it leaves a hung worker
    // behind at exit_grace) and a margin for it to finish.
    if (now - stop_seen < config_.watchdog.exit_grace + kExitMargin) continue;
    std::string inside;
    for (const auto& s : slots_)
      if (s->busy()) inside += (inside.empty() ? "" : ", ") + s->name();
    if (!inside.empty()) {
      handled = true;
      const std::string why = "stop requested, but still inside a component after " +
                              std::to_string(to_seconds(config_.watchdog.exit_grace + kExitMargin)) + " s: " + inside;
      if (hang_handler_) hang_handler_(why);
      else spdlog::error("{}", why);
    }
  }
}

DiagnosticSummary Pipeline::diagnostics(Time now) {
  DiagnosticSummary sum;
  diagnostics_into(now, sum);
  return sum;
}

void Pipeline::diagnostics_into(Time now, DiagnosticSummary& sum) {
  std::lock_guard lock(diag_mutex_);
  // `sum` is refilled in place (strings assigned, not rebuilt): a summary from the
  // diagnostics' loan pool allocates nothing while every topic and component is healthy.
  sum.stamp = now;
  sum.overall = Level::kOk;
  const double dt = last_diag_.count() < 0 ? 0.0 : to_seconds(now - last_diag_);
  std::map<std::string, Level> stale_writers;
  std::map<std::string, std::string> stale_why;
  std::size_t nt = 0;
  for (const auto& [name, t] : topics_) {
    if (name == kDiagnosticsTopic) continue;
    const TopicStats st = t->stats();
    if (nt == sum.topics.size()) sum.topics.emplace_back().message.reserve(StatusReporter::kMessageReserve);
    TopicHealth& h = sum.topics[nt++];
    h.topic.assign(name);
    h.writer.assign(t->writer());
    h.published = st.published;
    h.level = Level::kOk;
    h.message.clear();
    auto counted = last_counts_.find(name);
    if (counted == last_counts_.end()) counted = last_counts_.emplace(name, 0).first;
    h.rate_hz = dt > 0 ? static_cast<double>(st.published - counted->second) / dt : 0.0;
    counted->second = st.published;
    h.delay_ms = st.last_delay.count() >= 0 ? to_seconds(st.last_delay) * 1e3 : -1.0;
    h.silent_s = st.last_publish.count() >= 0 ? to_seconds(now - st.last_publish) : -1.0;
    auto e = expectations_.find(name);
    if (e != expectations_.end()) {
      const TopicExpectation& x = e->second;
      const Duration silent = st.last_publish.count() >= 0 ? now - st.last_publish : now;
      if (x.timeout.count() > 0 && silent > x.timeout) {
        h.level = Level::kStale;
        h.message = st.published == 0 ? "never published" : "silent for " + std::to_string(h.silent_s) + " s";
      } else if (x.min_rate_hz > 0 && dt > 0 && h.rate_hz < x.min_rate_hz) {
        h.level = Level::kWarn;
        h.message = "rate " + std::to_string(h.rate_hz) + " Hz below " + std::to_string(x.min_rate_hz) + " Hz";
      } else if (x.max_delay.count() > 0 && st.last_delay > x.max_delay) {
        h.level = Level::kWarn;
        h.message = "delay " + std::to_string(h.delay_ms) + " ms above " + std::to_string(to_seconds(x.max_delay) * 1e3) + " ms";
      }
      if (h.level == Level::kStale && t->has_writer()) {
        stale_writers[t->writer()] = Level::kStale;
        stale_why[t->writer()] += (stale_why[t->writer()].empty() ? "" : "; ") + name + ": " + h.message;
      }
    }
    if (t->has_writer()) {
      const ComponentSlot* w = slot(t->writer());
      if (w && w->hung()) {
        h.level = Level::kStale;
        h.message = "writer '" + w->name() + "' is hung in step()";
      }
    }
    sum.overall = worse(sum.overall, h.level);
  }
  sum.topics.resize(nt);
  std::size_t nc = 0;
  char num[32];
  const auto put = [](std::vector<KeyValue>& values, std::size_t at, const char* key, std::string_view value) {
    if (at == values.size()) values.emplace_back();
    values[at].key.assign(key);
    values[at].value.assign(value);
  };
  const auto count_text = [&num](std::uint64_t v) {
    const int n = std::snprintf(num, sizeof num, "%llu", static_cast<unsigned long long>(v));
    return std::string_view(num, static_cast<std::size_t>(n));
  };
  for (const auto& s : slots_) {
    if (nc == sum.components.size()) sum.components.emplace_back().message.reserve(StatusReporter::kMessageReserve);
    DiagnosticStatus& d = sum.components[nc++];
    s->status_.snapshot_into(d);
    d.name.assign(s->name());
    const std::uint64_t overruns = s->overruns_.load();
    if (overruns > s->overruns_reported_) {
      d.level = worse(d.level, Level::kWarn);
      d.message += (d.message.empty() ? "" : "; ") + std::string("step overran its deadline: ") +
                   std::to_string(to_seconds(Duration(s->last_overrun_ns_.load())) * 1e3) + " ms > " +
                   std::to_string(to_seconds(s->deadline_) * 1e3) + " ms (" +
                   std::to_string(overruns - s->overruns_reported_) + " since the last report)";
    }
    s->overruns_reported_ = overruns;
    if (s->state_ == ComponentState::kError || s->state_ == ComponentState::kDisabled) {
      d.level = Level::kError;
      d.message = std::string(to_string(s->state_.load())) + ": " + s->last_error();
    }
    auto st = stale_writers.find(s->name());
    if (st != stale_writers.end() && d.level != Level::kError) {
      d.level = Level::kStale;
      d.message = "output stale: " + stale_why[s->name()];
    }
    std::size_t k = d.values.size();
    put(d.values, k++, "state", to_string(s->state_.load()));
    put(d.values, k++, "steps", count_text(s->steps_.load()));
    put(d.values, k++, "faults", count_text(s->faults_.load()));
    put(d.values, k++, "overruns", count_text(overruns));
    put(d.values, k++, "stage", s->stage());  // the plugin's declared stage: an operator view groups by it
    sum.overall = worse(sum.overall, d.level);
  }
  sum.components.resize(nc);
  last_diag_ = now;
}

}  // namespace onestack::runtime
