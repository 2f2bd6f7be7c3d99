#include <catch2/catch.hpp>

#include <cstring>
#include <filesystem>
#include <fstream>

#include "onestack/mcap/writer.hpp"

namespace mcap = onestack::mcap;

TEST_CASE("CRC-32 is zlib's") {
  CHECK(mcap::crc32("123456789", 9) == 0xCBF43926u);
  CHECK(mcap::crc32("", 0) == 0u);
  // Continuing a CRC equals computing it in one go.
  CHECK(mcap::crc32("6789", 4, mcap::crc32("12345", 5)) == 0xCBF43926u);
}

TEST_CASE("an MCAP file starts and ends with the magic, bad use is refused") {
  const auto file = std::filesystem::temp_directory_path() / "onestack_test_empty.mcap";
  {
    mcap::Writer w(file, {});
    CHECK_THROWS_AS(w.add_channel(3, "/x", "cdr"), std::invalid_argument);
    const auto s = w.add_schema("std_msgs/msg/String", "ros2msg", "string data\n");
    const auto c = w.add_channel(s, "/x", "cdr");
    CHECK_THROWS_AS(w.write(static_cast<std::uint16_t>(c + 1), 1, 1, "x", 1), std::invalid_argument);
    w.close();
    CHECK_THROWS_AS(w.write(c, 1, 1, "x", 1), std::logic_error);
  }
  std::ifstream in(file, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), {});
  REQUIRE(bytes.size() > 16);
  CHECK(bytes.substr(0, 8) == std::string("\x89MCAP0\r\n", 8));
  CHECK(bytes.substr(bytes.size() - 8) == std::string("\x89MCAP0\r\n", 8));
  CHECK(static_cast<unsigned char>(bytes[bytes.size() - 37]) == 0x02);  // the footer's opcode
  std::filesystem::remove(file);
  CHECK_THROWS_WITH(mcap::Writer("/nonexistent-dir/x.mcap", {}), Catch::Contains("/nonexistent-dir/x.mcap"));
}
