#pragma once
// Diagnostic status of components and topics (paper Sec. II-F). Components report
// OK / WARN / ERROR / STALE with a message and key-values; the runtime watches every
// topic for absence, rate and delay and publishes an aggregated summary.
#include <cstdint>
#include <mutex>
#include <initializer_list>
#include <string>
#include <string_view>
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

// A key-value as reported: viewed, copied into the reporter's own storage.
struct KeyValueView {
  std::string_view key;
  std::string_view value;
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

// Thread-safe slot a component writes its own status into. A report is copied into
// storage the reporter keeps, so reporting every step allocates nothing once its strings
// have grown to their size (a message or value longer than any before may allocate).
class StatusReporter {
 public:
  static constexpr std::size_t kMessageReserve = 160;  // room for a message without growing
  StatusReporter() { status_.message.reserve(kMessageReserve); }
  void report(Level level, std::string_view message, std::initializer_list<KeyValueView> values = {});
  void report(Level level, std::string_view message, const std::vector<KeyValue>& values);
  void ok(std::string_view message = "") { report(Level::kOk, message); }
  void warn(std::string_view message, std::initializer_list<KeyValueView> values = {}) { report(Level::kWarn, message, values); }
  void warn(std::string_view message, const std::vector<KeyValue>& values) { report(Level::kWarn, message, values); }
  void error(std::string_view message, std::initializer_list<KeyValueView> values = {}) { report(Level::kError, message, values); }
  void error(std::string_view message, const std::vector<KeyValue>& values) { report(Level::kError, message, values); }
  DiagnosticStatus snapshot() const;
  // The same into `out`, reusing its storage (the diagnostics summary, every period).
  void snapshot_into(DiagnosticStatus& out) const;
  void set_name(std::string n) { std::lock_guard l(m_); status_.name = std::move(n); }

 private:
  mutable std::mutex m_;
  DiagnosticStatus status_;
};

// Copies `from` into `to` element by element, so that `to` keeps its strings' storage.
template <class KV>
void assign_values(std::vector<KeyValue>& to, const KV* from, std::size_t n) {
  if (to.size() > n) to.resize(n);  // the vector keeps its capacity (the dropped strings go)
  for (std::size_t i = 0; i < n; ++i) {
    if (i == to.size()) to.emplace_back();
    to[i].key.assign(from[i].key);
    to[i].value.assign(from[i].value);
  }
}

}  // namespace onestack::runtime
