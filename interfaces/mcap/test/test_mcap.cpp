#include <catch2/catch.hpp>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>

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

TEST_CASE("after an I/O error the writer is failed: it closes the file and refuses more") {
  if (!std::filesystem::exists("/dev/full")) return;  // Linux: every write fails with ENOSPC
  mcap::WriterOptions o;
  o.chunk_size = 100;
  o.compression = mcap::Compression::kNone;
  std::unique_ptr<mcap::Writer> w;
  try {
    w = std::make_unique<mcap::Writer>("/dev/full", o);
  } catch (const std::runtime_error&) {
    SUCCEED("the header could not be written");
    return;
  }
  const auto s = w->add_schema("std_msgs/msg/String", "ros2msg", "string data\n");
  const auto c = w->add_channel(s, "/x", "cdr");
  const std::string payload(64, 'x');
  bool threw = false;
  for (int i = 0; i < 10 && !threw; ++i) {
    try {
      w->write(c, static_cast<std::uint64_t>(i), static_cast<std::uint64_t>(i), payload.data(), payload.size());
    } catch (const std::runtime_error& e) {
      threw = true;
      CHECK_THAT(e.what(), Catch::Contains("/dev/full"));
    }
  }
  REQUIRE(threw);
  CHECK(w->failed());
  CHECK_THROWS_WITH(w->write(c, 99, 99, payload.data(), payload.size()), Catch::Contains("failed earlier"));
  CHECK_NOTHROW(w->close());
}
