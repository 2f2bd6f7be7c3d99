// Maneuver traits (docs/maneuver.md).
#include <catch2/catch.hpp>

#include "traits.hpp"

TEST_CASE("placeholder") { CHECK(onestack::maneuver::trait_names().size() == 10); }
