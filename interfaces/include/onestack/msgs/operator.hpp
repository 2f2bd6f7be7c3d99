#pragma once
// An operator's command to the running stack (from `onestack send` over DDS, or a
// partner's console): pause = comfortable stop and hold, stop = brake at once and hold,
// resume = release either. The guard stage acts on it.
#include <cstdint>
#include <string>

#include "onestack/runtime/time.hpp"

namespace onestack::msgs {

struct OperatorCommand {
  static constexpr std::string_view kTypeName = "onestack.msgs.OperatorCommand";
  // Pause / resume / stop drive the guards; record_start / record_stop only the trip
  // recorder (docs/recording.md).
  enum class Kind : std::uint8_t { kPause = 0, kResume = 1, kStop = 2, kRecordStart = 3, kRecordStop = 4 };
  runtime::Time stamp{0};
  Kind command = Kind::kPause;
  std::string source;  // who sent it
  std::string reason;
};

inline const char* to_string(OperatorCommand::Kind k) {
  switch (k) {
    case OperatorCommand::Kind::kPause: return "pause";
    case OperatorCommand::Kind::kResume: return "resume";
    case OperatorCommand::Kind::kStop: return "stop";
    case OperatorCommand::Kind::kRecordStart: return "record_start";
    case OperatorCommand::Kind::kRecordStop: return "record_stop";
  }
  return "?";
}

}  // namespace onestack::msgs
