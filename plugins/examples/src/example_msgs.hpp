#pragma once
// Message types of the example plugins used by the runtime tests.
#include <cstdint>
#include <cstring>
#include <vector>

#include "onestack/runtime/time.hpp"

namespace onestack::examples {

struct Counter {
  static constexpr std::string_view kTypeName = "onestack.examples.Counter";
  runtime::Time stamp{0};
  std::int64_t value = 0;
  double noise = 0;
  std::uint64_t seq = 0;
};

// A different type, used to provoke a wiring type clash.
struct Label {
  static constexpr std::string_view kTypeName = "onestack.examples.Label";
  runtime::Time stamp{0};
  char text[16] = {};
};

// A large message published from the topic's loan pool.
struct Blob {
  static constexpr std::string_view kTypeName = "onestack.examples.Blob";
  runtime::Time stamp{0};
  std::uint64_t seq = 0;
  std::vector<std::uint8_t> data;
  void append_bytes(std::vector<std::byte>& out) const {
    const auto* s = reinterpret_cast<const std::byte*>(&stamp);
    out.insert(out.end(), s, s + sizeof(stamp));
    const auto* q = reinterpret_cast<const std::byte*>(&seq);
    out.insert(out.end(), q, q + sizeof(seq));
    const auto* d = reinterpret_cast<const std::byte*>(data.data());
    out.insert(out.end(), d, d + data.size());
  }
};

}  // namespace onestack::examples
