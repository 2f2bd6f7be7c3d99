#pragma once
// Per-topic pool of large messages. loan() hands out a writable slot; publishing
// freezes it into a shared_ptr<const T>; when the last reader lets go, the slot is free
// again. Slots are created once (or when the pool must grow), so steady-state
// publish/receive does no heap allocation.
//
// How a slot comes back: a loan is a shared_ptr whose control block lives in the slot's
// own storage (a custom allocator) and whose deleter does nothing (the message stays in
// the slot with its buffers). When the last copy dies, the control block is deallocated
// into the slot, and that deallocation marks the slot free with a release store; loan()
// takes a slot only after an acquire load sees it free. So every reader's last access
// happens before the next writer's first one (guessing from use_count(), a relaxed load,
// gave no such order). The slots live in a state counted by the pool and by every slot
// on loan (one increment per loan, one decrement when it comes back), so a message may
// outlive its pool.
#include <atomic>
#include <cstddef>
#include <memory>
#include <mutex>
#include <new>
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
  // Room for the shared_ptr control block (vtable, two counts, pointer, allocator);
  // checked when the block is allocated.
  static constexpr std::size_t kBlockBytes = 96;

  struct Slot {
    T value{};
    std::atomic<bool> out{false};  // on loan or still read by someone
    alignas(std::max_align_t) std::byte block[kBlockBytes];
  };
  struct State {
    std::mutex mutex;
    std::vector<std::unique_ptr<Slot>> slots;
    std::atomic<std::size_t> refs{1};  // the pool + every slot on loan
    static void release(State* st) {
      if (st->refs.fetch_sub(1, std::memory_order_acq_rel) == 1) delete st;
    }
  };

  // Allocates the control block in the slot and frees the slot when it is deallocated.
  // Plain pointers: copies of it (the control block keeps one) cost nothing.
  template <class U>
  struct BlockAllocator {
    using value_type = U;
    Slot* slot;
    State* state;
    BlockAllocator(Slot* s, State* st) : slot(s), state(st) {}
    template <class V>
    BlockAllocator(const BlockAllocator<V>& o) : slot(o.slot), state(o.state) {}
    U* allocate(std::size_t n) {
      static_assert(alignof(U) <= alignof(std::max_align_t));
      if (n * sizeof(U) > kBlockBytes) throw std::bad_alloc();  // a layout this pool was not sized for
      return reinterpret_cast<U*>(slot->block);
    }
    void deallocate(U*, std::size_t) {  // the last thing that touches the block
      slot->out.store(false, std::memory_order_release);
      State::release(state);
    }
    template <class V>
    bool operator==(const BlockAllocator<V>& o) const { return slot == o.slot; }
  };
  struct KeepValue {
    void operator()(T*) const {}
  };

 public:
  explicit LoanPool(std::size_t initial_slots = 4, std::size_t max_slots = 64)
      : state_(new State()), max_slots_(max_slots) {
    state_->slots.reserve(max_slots);
    for (std::size_t i = 0; i < initial_slots && i < max_slots; ++i) state_->slots.push_back(std::make_unique<Slot>());
  }

  ~LoanPool() { State::release(state_); }
  LoanPool(const LoanPool&) = delete;
  LoanPool& operator=(const LoanPool&) = delete;

  // A free slot, or a new one while below max_slots; an empty Loan when exhausted.
  Loan<T> loan() {
    std::lock_guard lock(state_->mutex);
    auto& slots = state_->slots;
    const std::size_t n = slots.size();
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t i = (next_ + k) % n;
      if (!slots[i]->out.load(std::memory_order_acquire)) {
        next_ = (i + 1) % n;
        return take(*slots[i]);
      }
    }
    if (slots.size() >= max_slots_) {
      ++exhausted_;
      return Loan<T>();
    }
    ++grown_;
    slots.push_back(std::make_unique<Slot>());
    return take(*slots.back());
  }

  // Calls init(T&) on every slot no loan holds, e.g. to reserve a message's buffers before
  // the first publication (so that even a slot's first use allocates nothing).
  template <class Init>
  void prepare(Init init) {
    std::lock_guard lock(state_->mutex);
    for (auto& s : state_->slots)
      if (!s->out.load(std::memory_order_acquire)) init(s->value);
  }

  std::size_t size() const {
    std::lock_guard lock(state_->mutex);
    return state_->slots.size();
  }
  std::size_t in_use() const {
    std::lock_guard lock(state_->mutex);
    std::size_t used = 0;
    for (const auto& s : state_->slots) used += s->out.load(std::memory_order_acquire) ? 1 : 0;
    return used;
  }
  std::size_t times_grown() const {
    std::lock_guard lock(state_->mutex);
    return grown_;
  }
  std::size_t times_exhausted() const {
    std::lock_guard lock(state_->mutex);
    return exhausted_;
  }

 private:
  Loan<T> take(Slot& s) {  // state mutex held, slot free
    s.out.store(true, std::memory_order_relaxed);
    state_->refs.fetch_add(1, std::memory_order_relaxed);
    try {
      return Loan<T>(std::shared_ptr<T>(&s.value, KeepValue{}, BlockAllocator<T>(&s, state_)));
    } catch (...) {  // the block did not fit: nothing was constructed
      s.out.store(false, std::memory_order_relaxed);
      state_->refs.fetch_sub(1, std::memory_order_relaxed);
      throw;
    }
  }

  State* state_;
  std::size_t max_slots_;
  std::size_t next_ = 0;
  std::size_t grown_ = 0;
  std::size_t exhausted_ = 0;
};

}  // namespace onestack::runtime
