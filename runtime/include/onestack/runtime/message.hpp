#pragma once
// What a message type must provide, and its identity for wiring checks. A message is
// any copyable value type with `static constexpr std::string_view kTypeName`; it is
// published as std::shared_ptr<const T>, so fan-out copies a pointer, never the payload.
#include <concepts>
#include <cstddef>
#include <cstring>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "onestack/runtime/time.hpp"

namespace onestack::runtime {

template <class T>
concept Message = requires {
  { T::kTypeName } -> std::convertible_to<std::string_view>;
};

// A message with a `stamp` member (Time) lets the runtime measure delivery delay.
template <class T>
concept Stamped = requires(const T& m) {
  { m.stamp } -> std::convertible_to<Time>;
};

// A message that writes its own bytes (for recording and the determinism check).
template <class T>
concept SelfSerializing = requires(const T& m, std::vector<std::byte>& out) {
  { m.append_bytes(out) };
};

// Type identity across shared libraries: name, size and the C++ ABI tag.
struct TypeId {
  std::string name;
  std::size_t size = 0;
  std::string abi;
  bool operator==(const TypeId&) const = default;
  std::string str() const;
};

const char* cxx_abi_tag();  // of the runtime library itself

template <Message T>
TypeId type_id_of() {
  return TypeId{std::string(T::kTypeName), sizeof(T), cxx_abi_tag()};
}

// Appends the message's bytes; false if the type has no byte form.
template <Message T>
bool append_message_bytes(const T& m, std::vector<std::byte>& out) {
  if constexpr (SelfSerializing<T>) {
    m.append_bytes(out);
    return true;
  } else if constexpr (std::is_trivially_copyable_v<T>) {
    const std::size_t offset = out.size();
    out.resize(offset + sizeof(T));  // (resize + memcpy: GCC 12 misreads insert of a struct's bytes)
    std::memcpy(out.data() + offset, &m, sizeof(T));
    return true;
  } else {
    return false;
  }
}

}  // namespace onestack::runtime
