#pragma once
// Diagnostic status of components and topics (paper Sec. II-F). Components report
// OK / WARN / ERROR / STALE with a message and key-values; the runtime watches every
// topic for absence, rate and delay and publishes an aggregated summary.
#include <cstdint>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "onestack/runtime/time.hpp"

namespace onestack::runtime {

enum class Level : std::uint8_t { kOk = 0, kWarn = 1, kError = 2, kStale = 3 };
const char* to_string(Level l);
// The worse of two levels for aggregation: ERROR > STALE > WARN > OK.
Level worse(Level a, Level b);

struct KeyValue {
  std::string key;
  std::string value;
};

struct DiagnosticStatus {
  std::string name;  // component or topic
  Level level = Level::kOk;
  std::string message;
  std::vector<KeyValue> values;
};

// What the runtime expects of a topic; zero means "not checked".
struct TopicExpectation {
  double min_rate_hz = 0.0;
  Duration timeout{0};    // longer silence than this marks the writer STALE
  Duration max_delay{0};  // publish time minus message stamp
};

struct TopicHealth {
  std::string topic;
  std::string writer;
  std::uint64_t published = 0;
  double rate_hz = 0.0;          // over the last summary period
  double delay_ms = -1.0;        // last measured delay, -1 = not stamped
  double silent_s = -1.0;        // time since the last message, -1 = never published
  Level level = Level::kOk;
  std::string message;
};

struct DiagnosticSummary {
  static constexpr std::string_view kTypeName = "onestack.runtime.DiagnosticSummary";
  Time stamp{0};
  Level overall = Level::kOk;
  std::vector<DiagnosticStatus> components;
  std::vector<TopicHealth> topics;
};

// Thread-safe slot a component writes its own status into.
class StatusReporter {
 public:
  void report(Level level, std::string message, std::vector<KeyValue> values = {});
  void ok(std::string message = "") { report(Level::kOk, std::move(message)); }
  void warn(std::string message, std::vector<KeyValue> values = {}) {
    report(Level::kWarn, std::move(message), std::move(values));
  }
  void error(std::string message, std::vector<KeyValue> values = {}) {
    report(Level::kError, std::move(message), std::move(values));
  }
  DiagnosticStatus snapshot() const;
  void set_name(std::string n) { std::lock_guard l(m_); status_.name = std::move(n); }

 private:
  mutable std::mutex m_;
  DiagnosticStatus status_;
};

}  // namespace onestack::runtime
