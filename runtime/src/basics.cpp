// Small runtime pieces: clocks, errors, type ids, levels, trigger text.
#include <cstdio>
#include <ctime>
#include <string>

#include "onestack/runtime/clock.hpp"
#include "onestack/runtime/component.hpp"
#include "onestack/runtime/diagnostics.hpp"
#include "onestack/runtime/error.hpp"
#include "onestack/runtime/message.hpp"
#include "onestack/runtime/plugin.hpp"

namespace onestack::runtime {

Time SystemClock::now() const {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return Time{static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec};
}

std::unique_ptr<Clock> make_clock(const std::string& kind) {
  if (kind == "system") return std::make_unique<SystemClock>();
  if (kind == "simulated") return std::make_unique<SimulatedClock>();
  throw ConfigError({}, "unknown clock '" + kind + "' (expected system or simulated)");
}

std::string SourceLocation::str() const {
  std::string s = file.empty() ? std::string("<input>") : file;
  if (line > 0) s += ":" + std::to_string(line);
  if (column > 0) s += ":" + std::to_string(column);
  return s;
}

ConfigError::ConfigError(SourceLocation where, const std::string& what)
    : std::runtime_error(where.file.empty() && where.line == 0 ? what : where.str() + ": " + what),
      where_(std::move(where)),
      reason_(what) {}

const char* cxx_abi_tag() { return ONESTACK_CXX_ABI_TAG; }

std::string TypeId::str() const {
  return name + " (" + std::to_string(size) + " bytes, " + abi + ")";
}

const char* to_string(Level l) {
  switch (l) {
    case Level::kOk: return "OK";
    case Level::kWarn: return "WARN";
    case Level::kError: return "ERROR";
    case Level::kStale: return "STALE";
  }
  return "?";
}

Level worse(Level a, Level b) {
  auto rank = [](Level l) {
    switch (l) {
      case Level::kOk: return 0;
      case Level::kWarn: return 1;
      case Level::kStale: return 2;
      case Level::kError: return 3;
    }
    return 3;
  };
  return rank(a) >= rank(b) ? a : b;
}

void StatusReporter::report(Level level, std::string_view message, std::initializer_list<KeyValueView> values) {
  std::lock_guard l(m_);
  status_.level = level;
  status_.message.assign(message);
  assign_values(status_.values, values.begin(), values.size());
}

void StatusReporter::report(Level level, std::string_view message, const std::vector<KeyValue>& values) {
  std::lock_guard l(m_);
  status_.level = level;
  status_.message.assign(message);
  assign_values(status_.values, values.data(), values.size());
}

DiagnosticStatus StatusReporter::snapshot() const {
  DiagnosticStatus out;
  snapshot_into(out);
  return out;
}

void StatusReporter::snapshot_into(DiagnosticStatus& out) const {
  std::lock_guard l(m_);
  out.name.assign(status_.name);
  out.level = status_.level;
  out.message.assign(status_.message);
  assign_values(out.values, status_.values.data(), status_.values.size());
}

std::string Trigger::str() const {
  switch (kind) {
    case Kind::kNone: return "none";
    case Kind::kPeriodic: {
      char buf[32];
      std::snprintf(buf, sizeof buf, "%g", rate_hz);
      return std::string("periodic ") + buf + " Hz";
    }
    case Kind::kOnMessage: {
      if (timeout.count() <= 0) return "on message '" + port + "'";
      char buf[48];
      std::snprintf(buf, sizeof buf, "%g", to_seconds(timeout) * 1e3);
      return "on message '" + port + "' or after " + buf + " ms without";
    }
  }
  return "?";
}

std::vector<const ReaderBase*> TopicBase::readers() const {
  std::vector<const ReaderBase*> out;
  for (const auto& r : readers_) out.push_back(r.get());
  return out;
}

TopicStats TopicBase::stats() const {
  std::lock_guard l(stats_mutex_);
  return stats_;
}

void TopicBase::note_publish(Time now, Duration delay) {
  std::lock_guard l(stats_mutex_);
  ++stats_.published;
  stats_.last_publish = now;
  if (delay.count() >= 0 || stats_.last_delay.count() >= 0) {
    stats_.last_delay = delay;
    if (delay > stats_.max_delay) stats_.max_delay = delay;
  }
}

}  // namespace onestack::runtime
