#pragma once
// The malformed inbound DDS sample corpus (tests/dds/malformed/*.hex, made by its
// make_corpus.py): raw CDR payloads with the topic they go to and a word of the reason
// they must be refused for. Shared by the unit test and the two-process test.
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace onestack::test {

struct CorpusSample {
  std::string name, topic, expect;
  std::vector<std::uint8_t> bytes;
};

inline std::vector<CorpusSample> dds_malformed_corpus(const std::filesystem::path& source_dir) {
  std::vector<CorpusSample> out;
  for (const auto& f : std::filesystem::directory_iterator(source_dir / "tests/dds/malformed")) {
    if (f.path().extension() != ".hex") continue;
    CorpusSample s;
    s.name = f.path().stem().string();
    std::ifstream in(f.path());
    std::string line;
    while (std::getline(in, line)) {
      if (line.rfind("# topic: ", 0) == 0) s.topic = line.substr(9);
      else if (line.rfind("# expect: ", 0) == 0) s.expect = line.substr(10);
      else if (line.rfind("#", 0) != 0) {
        std::istringstream hex(line);
        std::string byte;
        while (hex >> byte) s.bytes.push_back(static_cast<std::uint8_t>(std::stoul(byte, nullptr, 16)));
      }
    }
    out.push_back(std::move(s));
  }
  return out;
}

}  // namespace onestack::test
