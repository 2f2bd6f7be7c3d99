#include <catch2/catch.hpp>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>

#include "onestack/mcap/reader.hpp"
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

namespace {

struct Written {
  std::uint16_t channel;
  std::uint64_t t;
  std::string data;
};

// A file of three channels, messages of growing size, small chunks.
std::vector<Written> write_sample(const std::filesystem::path& file, mcap::WriterOptions o) {
  std::vector<Written> all;
  mcap::Writer w(file, o);
  const auto s = w.add_schema("std_msgs/msg/String", "ros2msg", "string data\n");
  std::uint16_t ch[3];
  for (int i = 0; i < 3; ++i) ch[i] = w.add_channel(s, "/t" + std::to_string(i), "cdr", {{"k", std::to_string(i)}});
  for (int i = 0; i < 300; ++i) {
    const std::uint16_t c = ch[i % 3];
    std::string d(static_cast<std::size_t>(1 + i % 50), static_cast<char>('a' + i % 26));
    w.write(c, 1000u * static_cast<std::uint64_t>(i), 0, d.data(), d.size());
    all.push_back({c, 1000u * static_cast<std::uint64_t>(i), d});
  }
  w.close();
  return all;
}

std::vector<Written> read_all(const std::filesystem::path& file, mcap::ScanResult& r) {
  mcap::Reader reader(file);
  std::vector<Written> got;
  r = reader.scan([&](const mcap::MessageView& m) {
    got.push_back({m.channel->id, m.log_time, std::string(m.data.begin(), m.data.end())});
  });
  return got;
}

}  // namespace

TEST_CASE("the reader gives back every message the writer wrote, in every compression") {
  const auto file = std::filesystem::temp_directory_path() / "onestack_test_read.mcap";
  for (const auto c : {mcap::Compression::kZstd, mcap::Compression::kLz4, mcap::Compression::kNone}) {
    mcap::WriterOptions o;
    o.chunk_size = 500;
    o.compression = c;
    const auto written = write_sample(file, o);
    mcap::ScanResult r;
    const auto got = read_all(file, r);
    CHECK(r.complete);
    CHECK(r.summary);
    CHECK(r.stopped.empty());
    CHECK(r.chunks > 5);
    REQUIRE(got.size() == written.size());
    for (std::size_t i = 0; i < got.size(); ++i) {
      CHECK(got[i].channel == written[i].channel);
      CHECK(got[i].t == written[i].t);
      CHECK(got[i].data == written[i].data);
    }
    mcap::Reader reader(file);
    reader.scan([](const mcap::MessageView&) {});
    REQUIRE(reader.channels().size() == 3);
    CHECK(reader.channels().at(2).metadata.at("k") == "1");
    CHECK(reader.schemas().at(1).data == "string data\n");
    CHECK(reader.profile() == "ros2");
  }
  std::filesystem::remove(file);
}

TEST_CASE("a cut file yields every complete chunk and says where it stopped, a bad CRC stops the read") {
  const auto file = std::filesystem::temp_directory_path() / "onestack_test_cut.mcap";
  mcap::WriterOptions o;
  o.chunk_size = 500;
  const auto written = write_sample(file, o);
  const auto size = std::filesystem::file_size(file);
  std::ifstream in(file, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), {});
  in.close();
  // Cut inside the data section: after some chunks, mid-record.
  std::filesystem::resize_file(file, size / 2);
  mcap::ScanResult r;
  auto got = read_all(file, r);
  CHECK_FALSE(r.complete);
  CHECK_THAT(r.stopped, Catch::Contains("ends inside"));
  CHECK(got.size() > 30);
  CHECK(got.size() < written.size());
  for (std::size_t i = 0; i < got.size(); ++i) CHECK(got[i].data == written[i].data);
  // A flipped byte in the first chunk's compressed data.
  std::string bad = bytes;
  bad[100] = static_cast<char>(bad[100] ^ 0x55);  // the first chunk: header 37 bytes, chunk fields 53
  std::ofstream(file, std::ios::binary) << bad;
  got = read_all(file, r);
  CHECK_FALSE(r.complete);
  CHECK_FALSE(r.stopped.empty());
  CHECK(got.empty());
  std::ofstream(file, std::ios::binary) << "not an mcap file";
  CHECK_THROWS_WITH(mcap::Reader(file), Catch::Contains("not an MCAP file"));
  std::filesystem::remove(file);
}

TEST_CASE("a chunk closes once it spans chunk_duration of log time") {
  const auto file = std::filesystem::temp_directory_path() / "onestack_test_span.mcap";
  mcap::WriterOptions o;
  o.chunk_size = 1 << 30;  // never by size
  o.chunk_duration_ns = 10'000;
  const auto written = write_sample(file, o);  // 300 messages 1 us apart: 299 us
  mcap::ScanResult r;
  const auto got = read_all(file, r);
  CHECK(got.size() == written.size());
  CHECK(r.chunks == 28);  // each chunk spans 10 us: 11 messages, the last 3 in their own
  o.chunk_duration_ns = 0;
  write_sample(file, o);
  read_all(file, r);
  CHECK(r.chunks == 1);
  std::filesystem::remove(file);
}

namespace {

// Raw MCAP records for hostile files.
std::string le64(std::uint64_t v) {
  std::string b;
  for (int i = 0; i < 8; ++i) b.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
  return b;
}
std::string le32(std::uint32_t v) { return le64(v).substr(0, 4); }
std::string le16(std::uint16_t v) { return le64(v).substr(0, 2); }
std::string rec(std::uint8_t op, const std::string& body) { return std::string(1, static_cast<char>(op)) + le64(body.size()) + body; }
std::string str(const std::string& s) { return le32(static_cast<std::uint32_t>(s.size())) + s; }
std::string chunk(std::uint64_t size, const std::string& compression, const std::string& data) {
  return rec(0x06, le64(0) + le64(0) + le64(size) + le32(0) + str(compression) + le64(data.size()) + data);
}
mcap::ScanResult scan_bytes(const std::string& bytes) {
  const auto file = std::filesystem::temp_directory_path() / "onestack_test_hostile.mcap";
  std::ofstream(file, std::ios::binary) << bytes;
  mcap::Reader r(file);
  std::size_t n = 0;
  auto result = r.scan([&](const mcap::MessageView&) { ++n; });
  std::filesystem::remove(file);
  CHECK(n == result.messages);
  return result;
}

}  // namespace

TEST_CASE("hostile MCAP files stop the scan with the reason, allocating nothing they claim") {
  const std::string head = std::string("\x89MCAP0\r\n", 8) + rec(0x01, str("ros2") + str("x"));
  // A few bytes claiming a 900 MiB zstd chunk, a 1 TiB one, an lz4 one far beyond its ratio.
  auto r = scan_bytes(head + chunk(900ull << 20, "zstd", "\x28\xb5\x2f\xfd\x00\x00"));
  CHECK_FALSE(r.complete);
  CHECK_THAT(r.stopped, Catch::Contains("zstd chunk whose frame does not give its size"));
  r = scan_bytes(head + chunk(1ull << 40, "zstd", "xx"));
  CHECK_THAT(r.stopped, Catch::Contains("larger than 1 GiB"));
  r = scan_bytes(head + chunk(100ull << 20, "lz4", "xxxx"));
  CHECK_THAT(r.stopped, Catch::Contains("lz4 can expand to"));
  r = scan_bytes(head + chunk(10, "", "abc"));
  CHECK_THAT(r.stopped, Catch::Contains("stored chunk"));
  r = scan_bytes(head + chunk(3, "brotli", "abc"));
  CHECK_THAT(r.stopped, Catch::Contains("'brotli'"));
  // A chunk inside a chunk; a message before its channel; a record longer than the file.
  const std::string inner = chunk(0, "", "");
  r = scan_bytes(head + chunk(inner.size(), "", inner));
  CHECK_THAT(r.stopped, Catch::Contains("chunk inside a chunk"));
  r = scan_bytes(head + rec(0x05, le16(7) + le32(0) + le64(0) + le64(0) + "payload"));
  CHECK_THAT(r.stopped, Catch::Contains("channel 7"));
  r = scan_bytes(head + std::string(1, '\x05') + le64(1ull << 50));
  CHECK_THAT(r.stopped, Catch::Contains("ends inside"));
  // A string longer than its record.
  r = scan_bytes(head + rec(0x03, le16(1) + le32(1000) + "x"));
  CHECK_THAT(r.stopped, Catch::Contains("malformed schema"));
}
