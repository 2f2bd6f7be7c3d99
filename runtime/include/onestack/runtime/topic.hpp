#pragma once
// Named, typed channels with exactly one writer and any number of readers.
// Readers are `latest` (a mailbox holding the newest message) or `queue(N)` (bounded
// FIFO that drops the oldest message when full and counts the drops). Delivery copies
// a shared_ptr per reader, never the payload, and allocates nothing.
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "onestack/runtime/drop_oldest_ring.hpp"
#include "onestack/runtime/loan_pool.hpp"
#include "onestack/runtime/message.hpp"
#include "onestack/runtime/time.hpp"

namespace onestack::runtime {

enum class ReaderKind { kLatest, kQueue };

struct ReaderOptions {
  ReaderKind kind = ReaderKind::kLatest;
  std::size_t depth = 1;  // queue capacity (kQueue)
  bool optional = false;  // the reader copes without a writer (no wiring warning)
  static ReaderOptions latest() { return {ReaderKind::kLatest, 1, false}; }
  static ReaderOptions queue(std::size_t n) { return {ReaderKind::kQueue, n, false}; }
  ReaderOptions as_optional() const {
    ReaderOptions o = *this;
    o.optional = true;
    return o;
  }
};

// Called on publish for components triggered by a topic. Implemented by the scheduler.
class TriggerSink {
 public:
  virtual ~TriggerSink() = default;
  virtual void on_message() = 0;
};

// Observes every publication (recorder, determinism check, DDS bridge tap).
using PublishObserver =
    std::function<void(const std::string& topic, Time stamp, std::uint64_t sequence,
                       const std::vector<std::byte>* bytes)>;

class TopicBase;

class ReaderBase {
 public:
  ReaderBase(TopicBase* topic, std::string owner, ReaderOptions options)
      : topic_(topic), owner_(std::move(owner)), options_(options) {}
  virtual ~ReaderBase() = default;
  const std::string& owner() const { return owner_; }
  const ReaderOptions& options() const { return options_; }
  TopicBase& topic() const { return *topic_; }
  std::uint64_t dropped() const { return dropped_.load(std::memory_order_relaxed); }
  std::uint64_t received() const { return received_.load(std::memory_order_relaxed); }

 protected:
  TopicBase* topic_;
  std::string owner_;
  ReaderOptions options_;
  std::atomic<std::uint64_t> dropped_{0};
  std::atomic<std::uint64_t> received_{0};
};

struct TopicStats {
  std::uint64_t published = 0;
  Time last_publish{-1};       // clock time of the last publication, -1 = never
  Duration last_delay{-1};     // publish time minus message stamp, -1 = not stamped
  Duration max_delay{-1};
};

class TopicBase {
 public:
  TopicBase(std::string name, TypeId type) : name_(std::move(name)), type_(std::move(type)) {}
  virtual ~TopicBase() = default;
  const std::string& name() const { return name_; }
  const TypeId& type() const { return type_; }
  const std::string& writer() const { return writer_; }
  bool has_writer() const { return !writer_.empty(); }
  void set_writer(const std::string& owner) { writer_ = owner; }
  void set_latched(bool latched) { latched_ = latched; }
  bool latched() const { return latched_; }
  void add_trigger(TriggerSink* sink) { triggers_.push_back(sink); }
  void clear_triggers() { triggers_.clear(); }
  void set_observer(PublishObserver observer) { observer_ = std::move(observer); }
  std::vector<const ReaderBase*> readers() const;
  TopicStats stats() const;

 protected:
  void note_publish(Time now, Duration delay);
  void fire_triggers() {
    for (auto* t : triggers_) t->on_message();
  }

  std::string name_;
  TypeId type_;
  std::string writer_;
  bool latched_ = false;
  std::vector<TriggerSink*> triggers_;
  std::vector<std::unique_ptr<ReaderBase>> readers_;
  PublishObserver observer_;
  std::vector<std::byte> observer_buffer_;
  std::uint64_t sequence_ = 0;
  mutable std::mutex stats_mutex_;
  TopicStats stats_;
};

template <Message T>
class Topic;

// A message as a reader received it: with the clock time of its publication and the
// topic's sequence number (0 for the first message on the topic).
template <class Ptr>
struct Delivery {
  Ptr msg;
  Time published{0};
  std::uint64_t sequence = 0;
  explicit operator bool() const { return static_cast<bool>(msg); }
};

template <Message T>
class Reader final : public ReaderBase {
 public:
  using Ptr = std::shared_ptr<const T>;
  Reader(TopicBase* topic, std::string owner, ReaderOptions options)
      : ReaderBase(topic, std::move(owner), options),
        ring_(options.kind == ReaderKind::kQueue ? std::max<std::size_t>(options.depth, 1) : 1) {}

  // Newest message, or null before the first one. Does not consume.
  Ptr latest() const {
    std::lock_guard lock(mutex_);
    return newest_.msg;
  }
  // True once per new message since the last take()/latest_if_new().
  Ptr latest_if_new() {
    std::lock_guard lock(mutex_);
    if (!fresh_) return nullptr;
    fresh_ = false;
    return newest_.msg;
  }
  // Queue: oldest unread message (null if empty). Latest: same as latest_if_new().
  Ptr take() { return take_delivery().msg; }
  // The same with the message's publication time and sequence number (recorders).
  Delivery<Ptr> take_delivery() {
    std::lock_guard lock(mutex_);
    if (options_.kind == ReaderKind::kLatest) {
      if (!fresh_) return {};
      fresh_ = false;
      return newest_;
    }
    Delivery<Ptr> out;
    ring_.pop(out);
    return out;
  }
  std::size_t pending() const {
    std::lock_guard lock(mutex_);
    return options_.kind == ReaderKind::kQueue ? ring_.size() : (fresh_ ? 1 : 0);
  }

 private:
  friend class Topic<T>;
  void deliver(const Ptr& msg, Time published, std::uint64_t sequence) {
    std::lock_guard lock(mutex_);
    received_.fetch_add(1, std::memory_order_relaxed);
    newest_ = {msg, published, sequence};
    if (options_.kind == ReaderKind::kLatest) {
      if (fresh_) dropped_.fetch_add(1, std::memory_order_relaxed);
      fresh_ = true;
      return;
    }
    if (!ring_.push(newest_)) dropped_.fetch_add(1, std::memory_order_relaxed);  // the oldest went
  }

  mutable std::mutex mutex_;
  Delivery<Ptr> newest_;
  bool fresh_ = false;
  DropOldestRing<Delivery<Ptr>> ring_;
};

template <Message T>
class Topic final : public TopicBase {
 public:
  using Ptr = std::shared_ptr<const T>;
  explicit Topic(std::string name) : TopicBase(std::move(name), type_id_of<T>()) {}

  Reader<T>* add_reader(const std::string& owner, ReaderOptions options) {
    auto reader = std::make_unique<Reader<T>>(this, owner, options);
    Reader<T>* raw = reader.get();
    readers_.push_back(std::move(reader));
    if (latched_ && last_) raw->deliver(last_, last_time_, sequence_ - 1);
    return raw;
  }

  void publish(const Ptr& msg, Time now) {
    if (!msg) return;
    Duration delay{-1};
    if constexpr (Stamped<T>) delay = now - Time(msg->stamp);
    note_publish(now, delay);
    if (latched_) {
      last_ = msg;
      last_time_ = now;
    }
    for (auto& r : readers_) static_cast<Reader<T>*>(r.get())->deliver(msg, now, sequence_);
    if (observer_) {
      observer_buffer_.clear();
      const bool has_bytes = append_message_bytes(*msg, observer_buffer_);
      Time stamp = now;
      if constexpr (Stamped<T>) stamp = Time(msg->stamp);
      observer_(name_, stamp, sequence_, has_bytes ? &observer_buffer_ : nullptr);
    }
    ++sequence_;
    fire_triggers();
  }

  LoanPool<T>& pool(std::size_t initial_slots = 4, std::size_t max_slots = 64) {
    if (!pool_) pool_ = std::make_unique<LoanPool<T>>(initial_slots, max_slots);
    return *pool_;
  }
  bool has_pool() const { return static_cast<bool>(pool_); }

 private:
  Ptr last_;
  Time last_time_{0};
  std::unique_ptr<LoanPool<T>> pool_;
};

}  // namespace onestack::runtime
