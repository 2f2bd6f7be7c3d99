#pragma once
// The component contract. A component is configured once (declares its ports, reads
// its parameters), then started, stepped on its trigger, and stopped. The runtime never
// runs two steps of one component at once, so component code needs no locks.
#include <memory>
#include <string>

#include <spdlog/logger.h>

#include "onestack/runtime/clock.hpp"
#include "onestack/runtime/diagnostics.hpp"
#include "onestack/runtime/params.hpp"
#include "onestack/runtime/topic.hpp"

namespace onestack::runtime {

struct Trigger {
  enum class Kind { kNone, kPeriodic, kOnMessage };
  Kind kind = Kind::kNone;
  double rate_hz = 0.0;  // kPeriodic
  std::string port;      // kOnMessage: an input port of the component
  // kOnMessage: also step once no step has run for this long (0: never), and again every
  // `timeout` while the port stays silent, so a component notices an input that stopped.
  Duration timeout{0};
  static Trigger periodic(double hz) { return {Kind::kPeriodic, hz, {}, Duration{0}}; }
  static Trigger on_message(std::string port, Duration timeout = Duration{0}) {
    return {Kind::kOnMessage, 0.0, std::move(port), timeout};
  }
  std::string str() const;
};

struct WriterOptions {
  bool latched = false;       // late readers get the last message (maps, routes)
  std::size_t pool_slots = 4;  // initial loan-pool size (made at the first publish or loan)
  std::size_t pool_max = 64;
};

template <Message T>
class Writer {
 public:
  Writer() = default;
  Writer(Topic<T>* topic, const Clock* clock, WriterOptions opts)
      : topic_(topic), clock_(clock), opts_(opts) {}
  void publish(const std::shared_ptr<const T>& msg) { topic_->publish(msg, clock_->now()); }
  // A value goes into a slot of the topic's pool, so publishing allocates nothing once the
  // pool has as many slots as readers hold; only when every slot is held (pool_max) does
  // it get a block of its own. A message's own buffers (vectors) move with it.
  void publish(T value) {
    if (Loan<T> l = loan()) {
      *l = std::move(value);
      publish(std::move(l));
    } else {
      publish(std::make_shared<const T>(std::move(value)));
    }
  }
  // A writable message from the topic's pool: fill it, then publish(std::move(loan)).
  // Empty when the pool is exhausted (all slots still held by readers).
  Loan<T> loan() { return topic_->pool(opts_.pool_slots, opts_.pool_max).loan(); }
  void publish(Loan<T>&& loan) { publish(std::move(loan).freeze()); }
  // Sets up every free slot of the pool (pool_slots of them at first), e.g. reserves its
  // buffers, so that no publication allocates even the first time it fills a slot.
  template <class Init>
  void prepare(Init init) {
    topic_->pool(opts_.pool_slots, opts_.pool_max).prepare(init);
  }
  const std::string& topic_name() const { return topic_->name(); }
  explicit operator bool() const { return topic_ != nullptr; }

 private:
  Topic<T>* topic_ = nullptr;
  const Clock* clock_ = nullptr;
  WriterOptions opts_;
};

class ContextImpl;

// What a component sees of the runtime during configure() and afterwards.
class Context {
 public:
  using TopicMaker = std::unique_ptr<TopicBase> (*)(const std::string&);
  explicit Context(ContextImpl* impl) : impl_(impl) {}
  const std::string& name() const;
  const Params& params() const;
  const Clock& clock() const;
  Time now() const { return clock().now(); }
  spdlog::logger& log() const;
  StatusReporter& status() const;
  // Topic name a port is wired to (the port name unless the YAML remaps it).
  std::string topic_for(const std::string& port) const;
  // How long the topic a port is wired to may stay silent before the diagnostics call it
  // stale (the pipeline file's `topics:` expectation, else the defaults the higher layers
  // added, e.g. the interfaces' topic table); 0 when nothing is expected. From start() on.
  Duration silence_timeout(const std::string& port) const;
  // A path from a parameter, resolved relative to the pipeline file's directory.
  std::string resolve_path(const std::string& path) const;
  // The trigger used when the YAML names none.
  void set_default_trigger(Trigger t);

  template <Message T>
  Writer<T> writer(const std::string& port, WriterOptions opts = {}) {
    auto* topic = static_cast<Topic<T>*>(resolve(port, type_id_of<T>(), true, opts.latched,
                                                 [](const std::string& n) -> std::unique_ptr<TopicBase> {
                                                   return std::make_unique<Topic<T>>(n);
                                                 }));
    return Writer<T>(topic, &clock(), opts);
  }

  template <Message T>
  Reader<T>* reader(const std::string& port, ReaderOptions opts = ReaderOptions::latest()) {
    auto* topic = static_cast<Topic<T>*>(resolve(port, type_id_of<T>(), false, false,
                                                 [](const std::string& n) -> std::unique_ptr<TopicBase> {
                                                   return std::make_unique<Topic<T>>(n);
                                                 }));
    return topic->add_reader(name(), opts);
  }

 private:
  TopicBase* resolve(const std::string& port, const TypeId& type, bool as_writer, bool latched,
                     TopicMaker make);
  ContextImpl* impl_;
};

class Component {
 public:
  virtual ~Component() = default;
  virtual void configure(Context& ctx) = 0;
  virtual void start() {}
  virtual void step() = 0;
  virtual void stop() {}
};

}  // namespace onestack::runtime
