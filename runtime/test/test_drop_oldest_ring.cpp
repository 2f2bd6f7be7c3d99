// The project's one bounded FIFO (readers, the DDS bridge, the tools).
#include <catch2/catch.hpp>

#include <memory>
#include <string>
#include <vector>

#include "onestack/runtime/drop_oldest_ring.hpp"

using onestack::runtime::DropOldestRing;

TEST_CASE("drop-oldest ring: FIFO order, the oldest goes when full, each drop reported") {
  DropOldestRing<int> r(3);
  CHECK(r.capacity() == 3);
  CHECK(r.push(1));
  CHECK(r.push(2));
  CHECK(r.push(3));
  CHECK_FALSE(r.push(4));  // 1 dropped
  CHECK_FALSE(r.push(5));  // 2 dropped
  CHECK(r.size() == 3);
  std::vector<int> got;
  r.drain([&](int v) { got.push_back(v); });
  CHECK(got == std::vector<int>{3, 4, 5});
  CHECK(r.empty());
  int v = 0;
  CHECK_FALSE(r.pop(v));
  // wraps around many times without losing order
  for (int i = 0; i < 100; ++i) r.push(i);
  got.clear();
  while (r.pop(v)) got.push_back(v);
  CHECK(got == std::vector<int>{97, 98, 99});
}

TEST_CASE("drop-oldest ring: capacity 0 means 1, a dropped or popped element is released at once") {
  DropOldestRing<std::shared_ptr<std::string>> r(0);
  CHECK(r.capacity() == 1);
  auto a = std::make_shared<std::string>("a"), b = std::make_shared<std::string>("b");
  r.push(a);
  CHECK(a.use_count() == 2);
  CHECK_FALSE(r.push(b));
  CHECK(a.use_count() == 1);  // not kept alive by the ring
  std::shared_ptr<std::string> out;
  CHECK(r.pop(out));
  CHECK(*out == "b");
  out.reset();
  CHECK(b.use_count() == 1);
  r.push(a);
  r.clear();
  CHECK(a.use_count() == 1);
  CHECK(r.empty());
}
