// The maneuver resolver (onestack/maneuver/resolver.hpp, docs/maneuver.md).
#include <catch2/catch.hpp>

#include <algorithm>
#include <random>

#include "onestack/maneuver/resolver.hpp"

using onestack::maneuver::resolve;
using onestack::maneuver::Vote;

TEST_CASE("the paper's Fig. 3 example: two votes to extend the driving area, one limit, the result is 2 m") {
  // The figure's numbers are not in the paper's text; these intervals follow its caption:
  // blue votes for an extension (a parked vehicle in our lane; room in the next lane) and a
  // green interval that limits the extension (oncoming traffic).
  const std::vector<Vote> votes = {{0.0, 3.5, 1.0, "parked_vehicle"},
                                   {0.5, 3.0, 0.5, "free_next_lane"},
                                   {2.0, 4.0, -2.0, "oncoming_traffic"}};
  const auto r = resolve(votes, 0.0);
  CHECK(r.decided);
  CHECK(r.value == Approx(2.0));
  // Step 1 and 2: the disjoint intervals and their summed weights.
  REQUIRE(r.segments.size() == 5);
  const double lo[] = {0.0, 0.5, 2.0, 3.0, 3.5}, hi[] = {0.5, 2.0, 3.0, 3.5, 4.0}, w[] = {1.0, 1.5, -0.5, -1.0, -2.0};
  for (int i = 0; i < 5; ++i) {
    CHECK(r.segments[i].lo == lo[i]);
    CHECK(r.segments[i].hi == hi[i]);
    CHECK(r.segments[i].weight == Approx(w[i]));
  }
  // Without the limit, the extension goes as far as the votes ask.
  CHECK(resolve({votes[0], votes[1]}, 0.0).value == Approx(3.5));
  // A heavier vote for the extension moves the sign change up to the next boundary.
  CHECK(resolve({{0.0, 3.5, 1.8, "parked_vehicle"}, votes[1], votes[2]}, 0.0).value == Approx(3.0));  // [2, 3] sums to +0.3
}

TEST_CASE("the resolver's edge cases: no votes, only limits, gaps, order") {
  auto r = resolve({}, 1.25);
  CHECK_FALSE(r.decided);
  CHECK(r.value == 1.25);
  CHECK(r.segments.empty());
  // Weights that cancel out: undecided, the fallback.
  r = resolve({{0, 2, 1, "a"}, {0, 2, -1, "b"}}, 0.7);
  CHECK_FALSE(r.decided);
  CHECK(r.value == 0.7);
  // Only a limit: nothing votes for more than the lowest end.
  r = resolve({{-1.0, 2.0, -1, "narrow"}}, 0.0);
  CHECK(r.decided);
  CHECK(r.value == -1.0);
  // A gap where nothing votes does not stop the search; the result is the top of the last
  // interval with a positive sum before the negative one.
  CHECK(resolve({{0, 1, 1, "a"}, {2, 3, -1, "b"}}, 9).value == 1.0);
  CHECK(resolve({{0, 1, 1, "a"}, {2, 3, 1, "b"}}, 9).value == 3.0);
  // The result does not depend on the order of the votes.
  std::vector<Vote> votes = {{0, 3.5, 1, "a"}, {0.5, 3, 0.5, "b"}, {2, 4, -2, "c"}, {1, 5, 0.25, "d"}, {-1, 0.2, 0.1, "e"}};
  const double expected = resolve(votes, 0).value;
  std::mt19937 rng(7);
  for (int i = 0; i < 20; ++i) {
    std::shuffle(votes.begin(), votes.end(), rng);
    CHECK(resolve(votes, 0).value == expected);
  }
}

TEST_CASE("a vote that is not finite or not an interval is refused, naming its trait") {
  CHECK_THROWS_WITH(resolve({{2.0, 1.0, 1, "parked_vehicle"}}, 0),
                    Catch::Contains("trait 'parked_vehicle'") && Catch::Contains("is not below its max"));
  CHECK_THROWS_WITH(resolve({{1.0, 1.0, 1, "stop_line"}}, 0), Catch::Contains("trait 'stop_line'"));
  CHECK_THROWS_WITH(resolve({{0.0, 1.0, std::nan(""), "crosswalk"}}, 0), Catch::Contains("trait 'crosswalk': its vote is not finite"));
  CHECK_THROWS_WITH(resolve({{0.0, HUGE_VAL, 1, "speed_limit"}}, 0), Catch::Contains("trait 'speed_limit'"));
}
