#include <catch2/catch.hpp>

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
