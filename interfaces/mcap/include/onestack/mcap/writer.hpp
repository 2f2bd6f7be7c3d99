#pragma once
// A small MCAP writer of our own (no C++ MCAP package is in Debian): chunked, indexed,
// with a summary (schemas, channels, statistics, chunk indexes, summary offsets), CRC-32
// on chunks, the data section and the summary, chunks compressed with zstd or lz4 (frame
// format) or stored. docs/recording.md. Not thread-safe: one writer thread owns it.
// After an I/O error the writer is failed: the file is closed at once (keeping the chunks
// written before) and every later call throws.
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace onestack::mcap {

enum class Compression { kNone, kZstd, kLz4 };

struct WriterOptions {
  std::string profile = "ros2";
  std::string library = "onestack";
  std::size_t chunk_size = 1 << 20;  // uncompressed bytes of records per chunk
  // A chunk also closes once it spans this much log time (0: by size only), so a cut file
  // loses at most that much.
  std::uint64_t chunk_duration_ns = 0;
  Compression compression = Compression::kZstd;
};

// CRC-32 as zlib computes it (reflected 0xEDB88320, init and final xor 0xFFFFFFFF);
// `crc` continues an earlier value.
std::uint32_t crc32(const void* data, std::size_t size, std::uint32_t crc = 0);

class Writer {
 public:
  // Opens (truncates) `file`; throws std::runtime_error naming it on failure.
  Writer(const std::filesystem::path& file, WriterOptions options = {});
  ~Writer();  // close(), errors swallowed
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  // Ids from 1. A schema's data is written as given (ros2msg text, say).
  std::uint16_t add_schema(std::string name, std::string encoding, std::string data);
  std::uint16_t add_channel(std::uint16_t schema_id, std::string topic, std::string message_encoding,
                            std::map<std::string, std::string> metadata = {});
  // One message; throws std::invalid_argument for an unknown channel, runtime_error on I/O.
  // `sequence`: the message's own sequence number (a topic's, so gaps show drops); without
  // one the writer counts per channel.
  void write(std::uint16_t channel_id, std::uint64_t log_time_ns, std::uint64_t publish_time_ns,
             const void* data, std::size_t size, std::optional<std::uint32_t> sequence = std::nullopt);
  // A Metadata record (name, key-value pairs) in the data section, indexed in the summary.
  // The open chunk is written first.
  void add_metadata(const std::string& name, const std::map<std::string, std::string>& values);
  // Writes the open chunk (if any) to the file now.
  void flush();
  // Flushes the open chunk, writes DataEnd, the summary and the footer; idempotent. Throws
  // on an I/O error (the file is closed either way). The destructor closes too but cannot
  // report errors: call close() to see them.
  void close();
  bool failed() const { return failed_; }

  std::uint64_t messages() const { return message_count_; }
  std::uint64_t bytes() const { return offset_; }

 private:
  struct Schema {
    std::uint16_t id;
    std::string name, encoding, data;
  };
  struct Channel {
    std::uint16_t id, schema_id;
    std::string topic, encoding;
    std::map<std::string, std::string> metadata;
  };
  struct ChunkIndex {
    std::uint64_t start_time, end_time, offset, length, index_length, compressed, uncompressed;
    std::map<std::uint16_t, std::uint64_t> index_offsets;
  };
  void flush_chunk();
  void out(const std::string& bytes);  // to the file, counting offset and the data CRC
  [[noreturn]] void fail(const std::string& what);  // closes the file, marks the writer failed, throws

  struct FileCloser {
    void operator()(std::FILE* f) const { std::fclose(f); }
  };
  std::unique_ptr<std::FILE, FileCloser> f_;
  std::string path_;
  WriterOptions opt_;
  std::vector<Schema> schemas_;
  std::vector<Channel> channels_;
  std::vector<bool> schema_in_chunk_, channel_in_chunk_;  // by id - 1
  std::string chunk_;                                     // uncompressed records of the open chunk
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_index_;
  std::uint64_t chunk_start_ = 0, chunk_end_ = 0;
  std::vector<ChunkIndex> chunk_indexes_;
  struct MetadataIndex {
    std::uint64_t offset, length;
    std::string name;
  };
  std::vector<MetadataIndex> metadata_indexes_;
  std::map<std::uint16_t, std::uint64_t> per_channel_;
  std::map<std::uint16_t, std::uint32_t> sequence_;
  std::uint64_t message_count_ = 0, first_time_ = 0, last_time_ = 0;
  std::uint64_t offset_ = 0;
  std::uint32_t data_crc_ = 0;
  bool closed_ = false, failed_ = false;
};

}  // namespace onestack::mcap
