#pragma once
// Per-topic pool of large messages. loan() hands out a writable slot; publishing
// freezes it into a shared_ptr<const T>; when the last reader lets go, the slot is free
// again. Slots are created once (or when the pool must grow), so steady-state
// publish/receive does no heap allocation: every published pointer is a copy of the
// slot's own shared_ptr, and a slot is free exactly when the pool holds the only copy.
#include <cstddef>
#include <memory>
#include <mutex>
#include <vector>

namespace onestack::runtime {

template <class T>
class LoanPool;

// A writable message on loan from a pool; publish it with Writer::publish(std::move(loan)).
template <class T>
class Loan {
 public:
  Loan() = default;
  T& operator*() const { return *slot_; }
  T* operator->() const { return slot_.get(); }
  T* get() const { return slot_.get(); }
  explicit operator bool() const { return static_cast<bool>(slot_); }
  // Freezes the message: from here on it is shared and read-only.
  std::shared_ptr<const T> freeze() && { return std::shared_ptr<const T>(std::move(slot_)); }

 private:
  friend class LoanPool<T>;
  explicit Loan(std::shared_ptr<T> slot) : slot_(std::move(slot)) {}
  std::shared_ptr<T> slot_;
};

template <class T>
class LoanPool {
 public:
  explicit LoanPool(std::size_t initial_slots = 4, std::size_t max_slots = 64)
      : max_slots_(max_slots) {
    slots_.reserve(max_slots);
    for (std::size_t i = 0; i < initial_slots; ++i) slots_.push_back(std::make_shared<T>());
  }

  // A free slot, or a new one while below max_slots; an empty Loan when exhausted.
  Loan<T> loan() {
    std::lock_guard lock(mutex_);
    const std::size_t n = slots_.size();
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t i = (next_ + k) % n;
      if (slots_[i].use_count() == 1) {
        next_ = (i + 1) % n;
        return Loan<T>(slots_[i]);
      }
    }
    if (slots_.size() >= max_slots_) {
      ++exhausted_;
      return Loan<T>();
    }
    ++grown_;
    slots_.push_back(std::make_shared<T>());
    return Loan<T>(slots_.back());
  }

  std::size_t size() const { std::lock_guard lock(mutex_); return slots_.size(); }
  std::size_t in_use() const {
    std::lock_guard lock(mutex_);
    std::size_t used = 0;
    for (const auto& s : slots_) used += s.use_count() > 1 ? 1 : 0;
    return used;
  }
  std::size_t times_grown() const { std::lock_guard lock(mutex_); return grown_; }
  std::size_t times_exhausted() const { std::lock_guard lock(mutex_); return exhausted_; }

 private:
  mutable std::mutex mutex_;
  std::vector<std::shared_ptr<T>> slots_;
  std::size_t max_slots_;
  std::size_t next_ = 0;
  std::size_t grown_ = 0;
  std::size_t exhausted_ = 0;
};

}  // namespace onestack::runtime
