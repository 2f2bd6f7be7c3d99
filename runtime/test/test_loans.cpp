#include <catch2/catch.hpp>

#include <thread>

#include "test_components.hpp"

using namespace onestack::runtime;
using test::Big;

TEST_CASE("a loaned slot returns to the pool when the last reader lets go") {
  Topic<Big> topic("big");
  auto* r1 = topic.add_reader("a", ReaderOptions::latest());
  auto* r2 = topic.add_reader("b", ReaderOptions::queue(2));
  auto& pool = topic.pool(2, 2);
  CHECK(pool.size() == 2);
  auto loan = pool.loan();
  REQUIRE(loan);
  loan->data.assign(1000, 7);
  const Big* slot = loan.get();
  topic.publish(std::move(loan).freeze(), Time{1});
  CHECK(pool.in_use() == 1);
  auto held = r2->take();
  CHECK(held.get() == slot);
  // r1 still holds it as latest; a second loan gets the other slot.
  auto l2 = pool.loan();
  REQUIRE(l2);
  CHECK(l2.get() != slot);
  // Both slots busy: the pool (max 2) is exhausted, not grown.
  auto l3 = pool.loan();
  CHECK_FALSE(l3);
  CHECK(pool.times_exhausted() == 1);
  l2 = Loan<Big>();
  held.reset();
  // r1's latest still refers to slot; publishing something else frees it.
  auto l4 = pool.loan();
  REQUIRE(l4);
  topic.publish(std::move(l4).freeze(), Time{2});
  (void)r2->take();
  (void)r2->take();
  auto l5 = pool.loan();
  REQUIRE(l5);
  CHECK(l5.get() == slot);
  CHECK(l5->data.capacity() >= 1000);  // the buffer's capacity is reused
  CHECK(pool.times_grown() == 0);
  (void)r1;
}

TEST_CASE("a pool grows up to its maximum when every slot is held") {
  LoanPool<Big> pool(1, 3);
  auto a = pool.loan();
  auto b = pool.loan();
  auto c = pool.loan();
  auto d = pool.loan();
  CHECK(a);
  CHECK(b);
  CHECK(c);
  CHECK_FALSE(d);
  CHECK(pool.size() == 3);
  CHECK(pool.times_grown() == 2);
}

// Word-sized elements: ThreadSanitizer did not report races on byte vectors here.
struct Words {
  static constexpr std::string_view kTypeName = "test.Words";
  Time stamp{0};
  std::vector<std::uint64_t> data;
};

TEST_CASE("a slot is reused only after the reader on another thread is done with it") {
  // The slot's release must order a reader's last access before the writer's reuse
  // (the pool once judged a slot free from a relaxed use_count(); libstdc++'s acq_rel
  // increment when the loan copied the slot's pointer happened to order it). Checks that
  // no message is torn; run it under the tsan preset for the ordering itself.
  // Two slots: the reader's newest holds one, the reader itself the other while it reads
  // it slowly, so the reader's copy is the last and dies on the reader's thread after
  // its last lock of the reader mutex: only the slot's release orders the two threads.
  Topic<Words> topic("words");
  auto* r = topic.add_reader("reader", ReaderOptions::latest());
  auto& pool = topic.pool(2, 2);
  std::atomic<bool> done{false};
  std::atomic<int> torn{0}, seen{0};
  auto intact = [](const Words& m) {
    for (std::uint64_t b : m.data)
      if (b != m.data.front()) return false;
    return true;
  };
  std::thread reader([&] {
    const Words* previous = nullptr;
    while (!done.load(std::memory_order_relaxed)) {
      auto m = r->latest();
      if (!m || m.get() == previous) continue;
      previous = m.get();
      bool ok = intact(*m);
      const auto until = std::chrono::steady_clock::now() + std::chrono::microseconds(200);
      while (std::chrono::steady_clock::now() < until) {
      }
      ok = ok && intact(*m);
      m.reset();
      if (!ok) torn.fetch_add(1, std::memory_order_relaxed);
      seen.fetch_add(1, std::memory_order_relaxed);
    }
  });
  int published = 0;
  for (int k = 0; k < 300; ++k) {
    Loan<Words> loan;
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(5);
    while (!(loan = pool.loan()) && std::chrono::steady_clock::now() < give_up) std::this_thread::yield();
    REQUIRE(loan);
    loan->data.assign(64, static_cast<std::uint64_t>(k));
    const int before = seen.load(std::memory_order_relaxed);
    topic.publish(std::move(loan).freeze(), Time{k});
    ++published;
    // Pace on the reader (relaxed: no order from this) so it holds most messages.
    const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(20);
    while (seen.load(std::memory_order_relaxed) == before && std::chrono::steady_clock::now() < until) {
    }
  }
  done.store(true);
  reader.join();
  CHECK(published == 300);
  CHECK(seen.load() > 50);
  CHECK(torn.load() == 0);
  CHECK(pool.size() == 2);
}

TEST_CASE("a message outlives its pool") {
  std::shared_ptr<const Big> kept;
  {
    LoanPool<Big> pool(1, 1);
    auto loan = pool.loan();
    REQUIRE(loan);
    loan->data.assign(10, 3);
    kept = std::move(loan).freeze();
  }
  REQUIRE(kept);
  CHECK(kept->data.size() == 10);
  CHECK(kept->data[9] == 3);
  kept.reset();  // returns the slot to the pool's state, which dies now
}

TEST_CASE("prepare() sets up every free slot before its first use") {
  LoanPool<test::Big> pool(3, 3);
  auto held = pool.loan();
  REQUIRE(held);
  std::size_t prepared = 0;
  pool.prepare([&](test::Big& b) {
    b.data.reserve(1000);
    ++prepared;
  });
  CHECK(prepared == 2);  // not the slot on loan
  auto a = pool.loan(), b = pool.loan();
  REQUIRE(a);
  REQUIRE(b);
  CHECK(a->data.capacity() >= 1000);
  CHECK(b->data.capacity() >= 1000);
}
