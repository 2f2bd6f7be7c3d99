// Writes MCAP files for an independent reader to check (tests/mcap/read_mcap.js):
//   <dir>/<name>.mcap   zstd, lz4 and stored chunks, small chunks so there are several
//   <dir>/<name>.json   every message written: topic, schema, log/publish time, data (hex)
//   <dir>/cut.mcap      the stored file cut in the middle of its last chunk (as a crash leaves it)
//   <dir>/cut.json      the messages of the chunks before the cut
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "onestack/mcap/writer.hpp"

namespace fs = std::filesystem;
using nlohmann::json;
namespace mcap = onestack::mcap;

namespace {

std::string hex(const std::string& b) {
  static const char* d = "0123456789abcdef";
  std::string s;
  for (unsigned char c : b) s += d[c >> 4], s += d[c & 15];
  return s;
}

struct Written {
  json messages = json::array();
  std::vector<std::uint64_t> chunk_ends;     // file size after each flushed chunk
  std::vector<std::size_t> chunk_last;       // index of the last message in that chunk
  json stats;
};

Written write(const fs::path& file, mcap::Compression compression) {
  mcap::WriterOptions o;
  o.chunk_size = 2000;
  o.compression = compression;
  mcap::Writer w(file, o);
  const auto pose = w.add_schema("geometry_msgs/msg/Point", "ros2msg", "float64 x\nfloat64 y\nfloat64 z\n");
  const auto text = w.add_schema("std_msgs/msg/String", "ros2msg", "string data\n");
  const auto c1 = w.add_channel(pose, "/point", "cdr", {{"offered_qos_profiles", ""}});
  const auto c2 = w.add_channel(text, "/text", "cdr");
  Written out;
  std::uint32_t sequence[2] = {0, 0};
  for (int i = 0; i < 60; ++i) {
    const bool point = i % 3 != 0;
    std::string data(4, '\0');
    data[1] = 1;  // CDR little-endian encapsulation
    if (point) {
      for (int k = 0; k < 3; ++k) {
        const double v = i * 1.5 + k;
        data.append(reinterpret_cast<const char*>(&v), 8);
      }
    } else {
      const std::string s = "message " + std::to_string(i) + std::string(static_cast<std::size_t>(i) * 7, 'x');
      const auto n = static_cast<std::uint32_t>(s.size() + 1);
      data.append(reinterpret_cast<const char*>(&n), 4);
      data += s;
      data.push_back('\0');
    }
    const std::uint64_t t = 1'000'000'000ULL + static_cast<std::uint64_t>(i) * 10'000'000ULL;
    const auto before = w.bytes();
    w.write(point ? c1 : c2, t, t + 7, data.data(), data.size());
    if (w.bytes() != before) out.chunk_ends.push_back(w.bytes()), out.chunk_last.push_back(static_cast<std::size_t>(i));
    out.messages.push_back({{"topic", point ? "/point" : "/text"},
                            {"schema", point ? "geometry_msgs/msg/Point" : "std_msgs/msg/String"},
                            {"log_time", t},
                            {"sequence", sequence[point ? 0 : 1]++},
                            {"publish_time", t + 7},
                            {"data", hex(data)}});
  }
  w.close();
  out.stats = {{"schemas", 2}, {"channels", 2}, {"chunks", out.chunk_ends.size() + (out.chunk_last.empty() || out.chunk_last.back() != 59 ? 1 : 0)},
               {"first", 1'000'000'000ULL}, {"last", 1'000'000'000ULL + 59 * 10'000'000ULL},
               {"per_channel", {{"/point", 40}, {"/text", 20}}}};
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: mcap_samples OUTDIR\n";
    return 2;
  }
  const fs::path dir = argv[1];
  fs::create_directories(dir);
  try {
    for (auto [name, c] : {std::pair{"zstd", mcap::Compression::kZstd}, std::pair{"lz4", mcap::Compression::kLz4},
                           std::pair{"none", mcap::Compression::kNone}}) {
      const Written wr = write(dir / (std::string(name) + ".mcap"), c);
      std::ofstream(dir / (std::string(name) + ".json")) << json{{"messages", wr.messages}, {"stats", wr.stats}}.dump(1);
      if (c != mcap::Compression::kNone) continue;
      // Cut in the middle of the last chunk: the messages of the earlier chunks survive.
      if (wr.chunk_ends.size() < 3) throw std::runtime_error("expected several chunks");
      const auto keep_until = wr.chunk_ends[wr.chunk_ends.size() - 2];  // end of the second-last chunk
      const auto cut_at = keep_until + (wr.chunk_ends.back() - keep_until) / 2;
      std::ifstream in(dir / "none.mcap", std::ios::binary);
      std::string bytes((std::istreambuf_iterator<char>(in)), {});
      std::ofstream(dir / "cut.mcap", std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(cut_at));
      // The messages of the chunks that ended at or before keep_until.
      const std::size_t last = wr.chunk_last[wr.chunk_last.size() - 2];
      json kept = json::array();
      for (std::size_t i = 0; i <= last; ++i) kept.push_back(wr.messages[i]);
      std::ofstream(dir / "cut.json") << json{{"messages", kept}}.dump(1);
    }
  } catch (const std::exception& e) {
    std::cerr << "mcap_samples: " << e.what() << "\n";
    return 1;
  }
  std::cout << "wrote MCAP samples to " << dir << "\n";
  return 0;
}
