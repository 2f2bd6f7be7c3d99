#pragma once
// The project's one number parser: pipeline files, component parameters, vehicle and
// scenario files and the command line all read numbers through it, so they accept and
// refuse the same texts. The whole text must be the number (no blanks, no trailing
// characters); decimal only; a leading '+' is allowed; doubles must be finite (no inf,
// nan, .inf); integers are read as integers (every int64 exactly, never via a double).
#include <cstdint>
#include <optional>
#include <string_view>

namespace onestack::runtime {

std::optional<double> parse_double(std::string_view text);

enum class IntError { kNone, kNotAnInteger, kOutOfRange };
// The value, or nullopt with the reason in `error` (if given).
std::optional<std::int64_t> parse_int(std::string_view text, IntError* error = nullptr);

}  // namespace onestack::runtime
