#pragma once
// Reads MCAP files front to back (docs/recording.md): the records of the data section,
// chunks decompressed (zstd, lz4, stored) and their CRCs checked. The file is mapped, not
// read into memory; one chunk is decompressed at a time, its size bounded before allocating. A file that ends early
// (cut mid-write) yields every complete record and then says where it stopped.
// Our writer's files and any other MCAP file with chunked or plain messages.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace onestack::mcap {

struct SchemaInfo {
  std::uint16_t id = 0;
  std::string name, encoding, data;
};
struct ChannelInfo {
  std::uint16_t id = 0, schema_id = 0;
  std::string topic, message_encoding;
  std::map<std::string, std::string> metadata;
};
struct MessageView {
  const ChannelInfo* channel = nullptr;
  std::uint32_t sequence = 0;
  std::uint64_t log_time = 0, publish_time = 0;  // ns
  std::span<const std::uint8_t> data;             // valid during the callback only
};
struct ScanResult {
  bool complete = false;   // the footer and trailing magic were reached
  std::string stopped;     // why the scan stopped early ("" when complete)
  std::uint64_t messages = 0, chunks = 0;
  bool summary = false;    // a summary section was present
};

class Reader {
 public:
  // Opens (maps) the file and checks the leading magic; throws std::runtime_error naming it.
  explicit Reader(const std::filesystem::path& file);
  ~Reader();
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;
  // Every message in file order. Schemas and channels are known from their first record on.
  // Never throws for bad contents: the result says where and why it stopped.
  ScanResult scan(const std::function<void(const MessageView&)>& on_message);
  const std::map<std::uint16_t, SchemaInfo>& schemas() const { return schemas_; }
  const std::map<std::uint16_t, ChannelInfo>& channels() const { return channels_; }
  const std::string& profile() const { return profile_; }
  // Metadata records by name (the last of a name wins), known once scanned past them.
  const std::map<std::string, std::map<std::string, std::string>>& metadata() const { return metadata_; }
  const std::string& path() const { return path_; }

 private:
  bool records(std::span<const std::uint8_t> bytes, bool in_chunk, ScanResult& r,
               const std::function<void(const MessageView&)>& on_message, std::uint64_t base);
  std::string path_;
  std::span<const std::uint8_t> file_;  // mapped read-only
  std::map<std::string, std::map<std::string, std::string>> metadata_;
  std::string profile_;
  std::map<std::uint16_t, SchemaInfo> schemas_;
  std::map<std::uint16_t, ChannelInfo> channels_;
};

}  // namespace onestack::mcap
