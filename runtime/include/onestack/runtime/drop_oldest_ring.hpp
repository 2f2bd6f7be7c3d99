#pragma once
// The one bounded FIFO of the project: a fixed ring that drops its oldest element when a
// new one arrives while it is full. No allocation after construction; not thread-safe
// (its users hold their own lock). Used by topic readers, the DDS bridge's outbound
// queues and inbound inboxes, and the command-line tools' receive buffers.
#include <cstddef>
#include <utility>
#include <vector>

namespace onestack::runtime {

template <class T>
class DropOldestRing {
 public:
  explicit DropOldestRing(std::size_t capacity) : slots_(capacity < 1 ? 1 : capacity) {}

  // Appends `v`; when full, the oldest element goes first. Returns false if one was dropped.
  bool push(T v) {
    const bool full = count_ == slots_.size();
    if (full) {
      slots_[head_] = T{};  // release it now, not when the slot comes round again
      head_ = next(head_);
      --count_;
    }
    slots_[index(count_)] = std::move(v);
    ++count_;
    return !full;
  }
  // Moves the oldest element into `out`; false when empty. The slot is reset to T{}.
  bool pop(T& out) {
    if (count_ == 0) return false;
    out = std::move(slots_[head_]);
    slots_[head_] = T{};
    head_ = next(head_);
    --count_;
    return true;
  }
  // Oldest first.
  template <class F>
  void drain(F&& f) {
    T v;
    while (pop(v)) f(std::move(v));
  }
  void clear() {
    T v;
    while (pop(v)) {
    }
  }
  std::size_t size() const { return count_; }
  bool empty() const { return count_ == 0; }
  std::size_t capacity() const { return slots_.size(); }

 private:
  std::size_t next(std::size_t i) const { return i + 1 == slots_.size() ? 0 : i + 1; }
  std::size_t index(std::size_t k) const { return (head_ + k) % slots_.size(); }
  std::vector<T> slots_;
  std::size_t head_ = 0, count_ = 0;
};

}  // namespace onestack::runtime
