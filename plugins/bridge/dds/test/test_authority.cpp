#include <catch2/catch.hpp>

#include "../src/authority.hpp"

using onestack::plugins::dds_bridge::CommandAuthority;

namespace {
constexpr std::uint64_t kNow = 1'800'000'000'000'000'000ULL;  // ns since the epoch
}

TEST_CASE("command authority: allow-list, increasing sequence numbers per source, age") {
  CommandAuthority a({"console", "supervisor"}, 2.0);
  CHECK(a.admit("console", 10, 0.1, false, kNow) == "");
  CHECK_THAT(a.admit("intruder", 11, 0.1, false, kNow), Catch::Contains("'intruder' is not in command_sources"));
  CHECK_THAT(a.admit("console", 10, 0.1, false, kNow), Catch::Contains("stale: sequence_number 10 is not newer than 10"));
  CHECK_THAT(a.admit("console", 9, 0.1, false, kNow), Catch::Contains("not newer"));
  CHECK(a.admit("console", 11, 0.0, false, kNow) == "");
  // Per source: the supervisor's numbers are its own.
  CHECK(a.admit("supervisor", 3, 0.0, false, kNow) == "");
  CHECK(a.admit("console", 12, 1.99, false, kNow) == "");
  CHECK_THAT(a.admit("console", 13, 2.5, false, kNow), Catch::Contains("sent 2.5 s ago"));
  CHECK_THAT(a.admit("console", 13, -2.5, false, kNow), Catch::Contains("in the future"));
  CHECK_THAT(a.admit("console", 13, std::nullopt, false, kNow), Catch::Contains("no send time"));
  // A refused command is not remembered: the same number is accepted once it is current.
  CHECK(a.admit("console", 13, 0.2, false, kNow) == "");
  CHECK_THAT(a.admit("console", 0, 0.0, false, kNow), Catch::Contains("from 1"));
  // Names match exactly.
  CHECK_THAT(a.admit("Console", 100, 0.0, false, kNow), Catch::Contains("not in command_sources"));
  CHECK_THAT(a.admit("console ", 100, 0.0, false, kNow), Catch::Contains("not in command_sources"));
}

TEST_CASE("command authority: one absurd sequence number cannot lock a source out") {
  CommandAuthority a({"console"}, 2.0);
  CHECK_THAT(a.admit("console", 9'000'000'000'000'000'000ULL, 0.0, false, kNow), Catch::Contains("beyond the present"));
  CHECK(a.admit("console", kNow - 5, 0.0, false, kNow) == "");  // a send time in ns, as onestack send numbers
  CHECK(a.admit("console", kNow + 1'000'000'000ULL, 0.0, false, kNow) == "");  // a sender clock 1 s ahead
}

TEST_CASE("command authority: a stop from an allowed source is obeyed even stale or out of order") {
  CommandAuthority a({"console"}, 2.0);
  CHECK(a.admit("console", 50, 0.0, false, kNow) == "");
  CHECK(a.admit("console", 7, 30.0, true, kNow) == "");             // old number, sent 30 s ago: still a stop
  CHECK(a.admit("console", 9'000'000'000'000'000'000ULL, std::nullopt, true, kNow) == "");
  CHECK_THAT(a.admit("console", 50, 0.0, false, kNow), Catch::Contains("not newer than 50"));  // the count held
  CHECK(a.admit("console", 51, 0.0, false, kNow) == "");
  CHECK_THAT(a.admit("stranger", 52, 0.0, true, kNow), Catch::Contains("not in command_sources"));
}

TEST_CASE("command authority: an empty allow-list refuses everyone, and says why") {
  CommandAuthority a({}, 1.0);
  CHECK_THAT(a.admit("console", 1, 0.0, true, kNow), Catch::Contains("command_sources is empty"));
  CHECK_THROWS(CommandAuthority({"a"}, 0.0));
}
