#include <catch2/catch.hpp>

#include "test_components.hpp"

using namespace onestack::runtime;
using test::Tick;

TEST_CASE("latest reader keeps only the newest message and counts overwrites") {
  Topic<Tick> topic("t");
  auto* r = topic.add_reader("a", ReaderOptions::latest());
  CHECK(r->latest() == nullptr);
  CHECK(r->take() == nullptr);
  topic.publish(std::make_shared<const Tick>(Tick{Time{1}, 1}), Time{1});
  topic.publish(std::make_shared<const Tick>(Tick{Time{2}, 2}), Time{2});
  REQUIRE(r->latest());
  CHECK(r->latest()->n == 2);
  CHECK(r->dropped() == 1);
  auto t = r->take();
  REQUIRE(t);
  CHECK(t->n == 2);
  CHECK(r->take() == nullptr);   // consumed
  CHECK(r->latest()->n == 2);    // but still the newest
}

TEST_CASE("queue reader is FIFO, bounded, drops the oldest and counts drops") {
  Topic<Tick> topic("t");
  auto* q = topic.add_reader("q", ReaderOptions::queue(3));
  for (int i = 0; i < 5; ++i) topic.publish(std::make_shared<const Tick>(Tick{Time{i}, i}), Time{i});
  CHECK(q->pending() == 3);
  CHECK(q->dropped() == 2);
  CHECK(q->received() == 5);
  CHECK(q->take()->n == 2);
  CHECK(q->take()->n == 3);
  CHECK(q->take()->n == 4);
  CHECK(q->take() == nullptr);
}

TEST_CASE("a reader hands out each message's publication time and sequence number") {
  Topic<Tick> topic("t");
  auto* q = topic.add_reader("q", ReaderOptions::queue(2));
  auto* l = topic.add_reader("l", ReaderOptions::latest());
  // The stamp (1, 2, 3) is not the publication time (10, 20, 30).
  for (int i = 1; i <= 3; ++i) topic.publish(std::make_shared<const Tick>(Tick{Time{i}, i}), Time{10 * i});
  auto d = q->take_delivery();  // the first was dropped
  REQUIRE(d);
  CHECK(d.msg->n == 2);
  CHECK(d.published == Time{20});
  CHECK(d.sequence == 1);
  d = q->take_delivery();
  CHECK(d.published == Time{30});
  CHECK(d.sequence == 2);
  CHECK_FALSE(q->take_delivery());
  auto n = l->take_delivery();
  REQUIRE(n);
  CHECK(n.published == Time{30});
  CHECK(n.sequence == 2);
  CHECK_FALSE(l->take_delivery());

  Topic<Tick> latched("m");
  latched.set_latched(true);
  latched.publish(std::make_shared<const Tick>(Tick{Time{1}, 7}), Time{5});
  latched.publish(std::make_shared<const Tick>(Tick{Time{2}, 8}), Time{6});
  auto* late = latched.add_reader("late", ReaderOptions::queue(4));
  auto m = late->take_delivery();
  REQUIRE(m);
  CHECK(m.msg->n == 8);
  CHECK(m.published == Time{6});
  CHECK(m.sequence == 1);
}

TEST_CASE("fan-out to N readers shares one payload") {
  Topic<Tick> topic("t");
  std::vector<Reader<Tick>*> readers;
  for (int i = 0; i < 8; ++i) readers.push_back(topic.add_reader("r" + std::to_string(i), ReaderOptions::latest()));
  auto msg = std::make_shared<const Tick>(Tick{Time{5}, 7});
  const Tick* address = msg.get();
  topic.publish(msg, Time{5});
  for (auto* r : readers) CHECK(r->latest().get() == address);
  CHECK(msg.use_count() == 1 + 8);
}

TEST_CASE("latched topics hand the last message to late readers") {
  Topic<Tick> topic("map");
  topic.set_latched(true);
  topic.publish(std::make_shared<const Tick>(Tick{Time{1}, 99}), Time{1});
  auto* late = topic.add_reader("late", ReaderOptions::latest());
  REQUIRE(late->latest());
  CHECK(late->latest()->n == 99);
}

TEST_CASE("publish statistics include delay for stamped messages") {
  Topic<Tick> topic("t");
  topic.publish(std::make_shared<const Tick>(Tick{Time{100}, 0}), Time{350});
  auto st = topic.stats();
  CHECK(st.published == 1);
  CHECK(st.last_publish == Time{350});
  CHECK(st.last_delay == Duration{250});
}

TEST_CASE("type identity includes name, size and ABI") {
  auto a = type_id_of<Tick>();
  auto b = type_id_of<test::Big>();
  CHECK(a.name == "test.Tick");
  CHECK(a.size == sizeof(Tick));
  CHECK_FALSE(a == b);
  CHECK(a.str().find("test.Tick") != std::string::npos);
}
