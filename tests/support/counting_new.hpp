#pragma once
// Replaces the global operator new / delete to count every heap allocation, for tests that
// show a hot path does not allocate. Include it in exactly one source file of a test
// executable (the replacements are definitions).
//
// Attribution: a test that sets g_attribute_to (e.g. to a function returning
// runtime::current_component()) also gets the count per returned key in g_by_key, so a
// closed loop's allocations can be told per component. Keys beyond the table's size, and
// allocations with a null key, go to g_unattributed.
#include <atomic>
#include <cstdint>
#include <cstdlib>
#include <new>

namespace onestack::test {
inline std::atomic<std::uint64_t> g_allocations{0};

using AttributionFn = const void* (*)() noexcept;
inline std::atomic<AttributionFn> g_attribute_to{nullptr};
struct KeyedCount {
  std::atomic<const void*> key{nullptr};
  std::atomic<std::uint64_t> count{0};
};
inline constexpr std::size_t kMaxKeys = 128;
inline KeyedCount g_by_key[kMaxKeys];
inline std::atomic<std::uint64_t> g_unattributed{0};

// The count for `key` so far (0 if it never allocated).
inline std::uint64_t allocations_of(const void* key) {
  for (auto& k : g_by_key)
    if (k.key.load(std::memory_order_acquire) == key) return k.count.load(std::memory_order_relaxed);
  return 0;
}

inline void count_allocation() noexcept {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  const AttributionFn f = g_attribute_to.load(std::memory_order_acquire);
  if (!f) return;
  const void* key = f();
  if (!key) {
    g_unattributed.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  for (auto& k : g_by_key) {
    const void* cur = k.key.load(std::memory_order_acquire);
    if (cur == nullptr) {
      // Claim the free entry; another thread may claim it first (for its own key or ours).
      if (k.key.compare_exchange_strong(cur, key, std::memory_order_acq_rel)) cur = key;
    }
    if (cur == key) {
      k.count.fetch_add(1, std::memory_order_relaxed);
      return;
    }
  }
  g_unattributed.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace onestack::test

// The replacements pair malloc with free; GCC's check sees only the standard pairs.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t n) {
  onestack::test::count_allocation();
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  onestack::test::count_allocation();
  return std::malloc(n ? n : 1);
}
void* operator new[](std::size_t n, const std::nothrow_t& t) noexcept { return operator new(n, t); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
// Over-aligned types (Eigen's fixed-size ones) come through the aligned forms.
void* operator new(std::size_t n, std::align_val_t a) {
  onestack::test::count_allocation();
  const std::size_t al = static_cast<std::size_t>(a);
  if (void* p = std::aligned_alloc(al, n ? (n + al - 1) / al * al : al)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n, std::align_val_t a) { return operator new(n, a); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop
