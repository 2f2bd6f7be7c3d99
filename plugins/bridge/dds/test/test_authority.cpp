#include <catch2/catch.hpp>

#include "../src/authority.hpp"

using onestack::plugins::dds_bridge::CommandAuthority;

TEST_CASE("command authority: allow-list, increasing sequence numbers per source, age") {
  CommandAuthority a({"console", "supervisor"}, 2.0);
  CHECK(a.admit("console", 10, 0.1) == "");
  CHECK_THAT(a.admit("intruder", 11, 0.1), Catch::Contains("'intruder' is not in command_sources"));
  CHECK_THAT(a.admit("console", 10, 0.1), Catch::Contains("stale: sequence_number 10 is not newer than 10"));
  CHECK_THAT(a.admit("console", 9, 0.1), Catch::Contains("not newer"));
  CHECK(a.admit("console", 11, std::nullopt) == "");
  // Per source: the supervisor's numbers are its own.
  CHECK(a.admit("supervisor", 3, 0.0) == "");
  CHECK(a.admit("console", 12, 1.99) == "");
  CHECK_THAT(a.admit("console", 13, 2.5), Catch::Contains("sent 2.5 s ago"));
  CHECK_THAT(a.admit("console", 13, -2.5), Catch::Contains("in the future"));
  // A refused command is not remembered: the same number is accepted once it is current.
  CHECK(a.admit("console", 13, 0.2) == "");
  CHECK_THAT(a.admit("console", 0, 0.0), Catch::Contains("from 1"));
  // Names match exactly.
  CHECK_THAT(a.admit("Console", 100, 0.0), Catch::Contains("not in command_sources"));
  CHECK_THAT(a.admit("console ", 100, 0.0), Catch::Contains("not in command_sources"));
}

TEST_CASE("command authority: an empty allow-list refuses everyone, and says why") {
  CommandAuthority a({}, 1.0);
  CHECK_THAT(a.admit("console", 1, 0.0), Catch::Contains("command_sources is empty"));
  CHECK_THROWS(CommandAuthority({"a"}, 0.0));
}
