// The one number parser (numbers.hpp): std::from_chars on the whole text.
#include "onestack/runtime/numbers.hpp"

#include <charconv>
#include <cmath>

namespace onestack::runtime {

namespace {
std::string_view without_plus(std::string_view t) {
  if (t.size() > 1 && t[0] == '+' && t[1] != '-' && t[1] != '+') t.remove_prefix(1);
  return t;
}
}  // namespace

std::optional<double> parse_double(std::string_view text) {
  const std::string_view t = without_plus(text);
  if (t.empty()) return std::nullopt;
  double v = 0;
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v, std::chars_format::general);
  if (ec != std::errc() || end != t.data() + t.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::optional<std::int64_t> parse_int(std::string_view text, IntError* error) {
  const std::string_view t = without_plus(text);
  std::int64_t v = 0;
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v, 10);
  IntError e = IntError::kNone;
  if (t.empty() || (ec != std::errc() && ec != std::errc::result_out_of_range) || end != t.data() + t.size())
    e = IntError::kNotAnInteger;
  else if (ec == std::errc::result_out_of_range)
    e = IntError::kOutOfRange;
  if (error) *error = e;
  if (e != IntError::kNone) return std::nullopt;
  return v;
}

}  // namespace onestack::runtime
