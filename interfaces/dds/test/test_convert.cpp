#include <catch2/catch.hpp>

#include "onestack/dds/convert.hpp"

using namespace onestack;

TEST_CASE("placeholder builds") { CHECK(dds::find_type("geometry_msgs/msg/PoseStamped") != nullptr); }
