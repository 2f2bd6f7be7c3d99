#pragma once
// Reusing a message's storage from one publication to the next, so that a stage writing
// into a loaned message allocates nothing in its steady state: elements a message no
// longer needs are kept (with their own buffers) and handed out again instead of being
// freed and rebuilt.
#include <utility>
#include <vector>

#include "onestack/msgs/environment.hpp"

namespace onestack::msgs {

template <class T>
class Recycler {
 public:
  // Empties `v`, keeping its elements for append(), at most limit() of them in all (a
  // caller that fills lists without append() must not make the spares grow for ever).
  void recycle(std::vector<T>& v) {
    for (auto& e : v) {
      if (spare_.size() >= limit_) break;
      spare_.push_back(std::move(e));
    }
    v.clear();
  }
  std::size_t limit() const { return limit_; }
  void set_limit(std::size_t n) { limit_ = n; }
  // Appends an element to `v`: a kept one when there is one (its old contents are still
  // there: the caller sets every field), else a new one.
  T& append(std::vector<T>& v) {
    if (spare_.empty()) return v.emplace_back();
    v.push_back(std::move(spare_.back()));
    spare_.pop_back();
    return v.back();
  }
  // Makes `n` elements ready up front, each set up by `init` (e.g. buffers reserved), and
  // keeps at least that many.
  template <class Init>
  void prepare(std::size_t n, Init init) {
    if (limit_ < spare_.size() + n) limit_ = spare_.size() + n;
    spare_.reserve(limit_);
    for (std::size_t i = 0; i < n; ++i) init(spare_.emplace_back());
  }
  std::size_t spare() const { return spare_.size(); }

 private:
  std::vector<T> spare_;
  std::size_t limit_ = 256;
};

// Sets `to` to `from` except its predictions, which keep their storage for the caller to
// fill. Allocation-free when `from` carries no predictions (perception's objects).
inline void assign_state(Object& to, const Object& from) {
  std::vector<PredictedTrajectory> keep = std::move(to.predictions);
  to = from;  // an empty vector into a moved-from one: nothing allocated
  to.predictions = std::move(keep);
}

}  // namespace onestack::msgs
