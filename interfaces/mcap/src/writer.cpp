#include "onestack/mcap/writer.hpp"

#include <algorithm>
#include <array>
#include <cstring>
#include <cerrno>
#include <stdexcept>
#include <tuple>

#include <lz4frame.h>
#include <zstd.h>

namespace onestack::mcap {

namespace {

constexpr char kMagic[] = "\x89MCAP0\r\n";  // 8 bytes
enum Op : std::uint8_t {
  kHeader = 0x01, kFooter = 0x02, kSchema = 0x03, kChannel = 0x04, kMessage = 0x05, kChunk = 0x06,
  kMessageIndex = 0x07, kChunkIndex = 0x08, kStatistics = 0x0B, kMetadata = 0x0C, kMetadataIndex = 0x0D,
  kSummaryOffset = 0x0E, kDataEnd = 0x0F
};

// Little-endian encoders onto a byte string.
void u8(std::string& b, std::uint8_t v) { b.push_back(static_cast<char>(v)); }
template <class T>
void le(std::string& b, T v) {
  for (std::size_t i = 0; i < sizeof(T); ++i) b.push_back(static_cast<char>((static_cast<std::uint64_t>(v) >> (8 * i)) & 0xff));
}
void str(std::string& b, std::string_view s) {
  le<std::uint32_t>(b, static_cast<std::uint32_t>(s.size()));
  b.append(s);
}
void string_map(std::string& b, const std::map<std::string, std::string>& m) {
  std::string body;
  for (const auto& [k, v] : m) str(body, k), str(body, v);
  le<std::uint32_t>(b, static_cast<std::uint32_t>(body.size()));
  b += body;
}
std::string record(Op op, const std::string& content) {
  std::string r;
  u8(r, op);
  le<std::uint64_t>(r, content.size());
  return r + content;
}

const std::array<std::uint32_t, 256>& crc_table() {
  static const auto table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  return table;
}

}  // namespace

std::uint32_t crc32(const void* data, std::size_t size, std::uint32_t crc) {
  const auto& t = crc_table();
  crc = ~crc;
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < size; ++i) crc = t[(crc ^ p[i]) & 0xff] ^ (crc >> 8);
  return ~crc;
}

Writer::Writer(const std::filesystem::path& file, WriterOptions options) : path_(file.string()), opt_(std::move(options)) {
  if (opt_.chunk_size == 0) throw std::invalid_argument("MCAP chunk size must be > 0");
  f_.reset(std::fopen(path_.c_str(), "wb"));
  if (!f_) throw std::runtime_error("cannot open " + path_ + " for writing: " + std::strerror(errno));
  out(std::string(kMagic, 8));
  std::string h;
  str(h, opt_.profile);
  str(h, opt_.library);
  out(record(kHeader, h));
}

Writer::~Writer() {
  try {
    close();
  } catch (...) {
  }
}

std::uint16_t Writer::add_schema(std::string name, std::string encoding, std::string data) {
  if (schemas_.size() >= 65535) throw std::invalid_argument("MCAP: too many schemas");
  const auto id = static_cast<std::uint16_t>(schemas_.size() + 1);
  schemas_.push_back({id, std::move(name), std::move(encoding), std::move(data)});
  schema_in_chunk_.push_back(false);
  return id;
}

std::uint16_t Writer::add_channel(std::uint16_t schema_id, std::string topic, std::string message_encoding,
                                  std::map<std::string, std::string> metadata) {
  if (schema_id > schemas_.size()) throw std::invalid_argument("MCAP: channel '" + topic + "' names an unknown schema");
  if (channels_.size() >= 65535) throw std::invalid_argument("MCAP: too many channels");
  const auto id = static_cast<std::uint16_t>(channels_.size() + 1);
  channels_.push_back({id, schema_id, std::move(topic), std::move(message_encoding), std::move(metadata)});
  channel_in_chunk_.push_back(false);
  return id;
}

namespace {
std::string schema_record(std::uint16_t id, const std::string& name, const std::string& encoding, const std::string& data) {
  std::string c;
  le<std::uint16_t>(c, id);
  str(c, name);
  str(c, encoding);
  str(c, data);  // u32 length + bytes
  return record(kSchema, c);
}
std::string channel_record(std::uint16_t id, std::uint16_t schema, const std::string& topic, const std::string& encoding,
                           const std::map<std::string, std::string>& metadata) {
  std::string c;
  le<std::uint16_t>(c, id);
  le<std::uint16_t>(c, schema);
  str(c, topic);
  str(c, encoding);
  string_map(c, metadata);
  return record(kChannel, c);
}
}  // namespace

void Writer::write(std::uint16_t channel_id, std::uint64_t log_time, std::uint64_t publish_time, const void* data,
                   std::size_t size, std::optional<std::uint32_t> sequence) {
  if (failed_) throw std::runtime_error("MCAP writer for " + path_ + " failed earlier");
  if (closed_) throw std::logic_error("MCAP writer for " + path_ + " is closed");
  if (channel_id == 0 || channel_id > channels_.size())
    throw std::invalid_argument("MCAP: unknown channel " + std::to_string(channel_id));
  const Channel& ch = channels_[channel_id - 1];
  // A chunk holds the schema and channel records its messages need, before them.
  if (ch.schema_id != 0 && !schema_in_chunk_[ch.schema_id - 1]) {
    const Schema& s = schemas_[ch.schema_id - 1];
    chunk_ += schema_record(s.id, s.name, s.encoding, s.data);
    schema_in_chunk_[ch.schema_id - 1] = true;
  }
  if (!channel_in_chunk_[channel_id - 1]) {
    chunk_ += channel_record(ch.id, ch.schema_id, ch.topic, ch.encoding, ch.metadata);
    channel_in_chunk_[channel_id - 1] = true;
  }
  const bool first_in_chunk = chunk_index_.empty();
  chunk_index_[channel_id].push_back({log_time, chunk_.size()});
  std::string c;
  le<std::uint16_t>(c, channel_id);
  const std::uint32_t counted = sequence_[channel_id]++;
  le<std::uint32_t>(c, sequence ? *sequence : counted);
  le<std::uint64_t>(c, log_time);
  le<std::uint64_t>(c, publish_time);
  c.append(static_cast<const char*>(data), size);
  chunk_ += record(kMessage, c);
  chunk_start_ = first_in_chunk ? log_time : std::min(chunk_start_, log_time);
  chunk_end_ = first_in_chunk ? log_time : std::max(chunk_end_, log_time);
  first_time_ = message_count_ == 0 ? log_time : std::min(first_time_, log_time);
  last_time_ = message_count_ == 0 ? log_time : std::max(last_time_, log_time);
  ++message_count_;
  ++per_channel_[channel_id];
  if (chunk_.size() >= opt_.chunk_size ||
      (opt_.chunk_duration_ns > 0 && chunk_end_ - chunk_start_ >= opt_.chunk_duration_ns))
    flush_chunk();
}

void Writer::add_metadata(const std::string& name, const std::map<std::string, std::string>& values) {
  if (failed_) throw std::runtime_error("MCAP writer for " + path_ + " failed earlier");
  if (closed_) throw std::logic_error("MCAP writer for " + path_ + " is closed");
  flush_chunk();  // Metadata records live outside chunks
  std::string c;
  str(c, name);
  string_map(c, values);
  const std::string r = record(kMetadata, c);
  metadata_indexes_.push_back({offset_, r.size(), name});
  out(r);
}

void Writer::flush() {
  if (failed_) throw std::runtime_error("MCAP writer for " + path_ + " failed earlier");
  if (!closed_) flush_chunk();
}

void Writer::flush_chunk() {
  if (chunk_.empty()) return;
  std::string compressed;
  const char* name = "";
  if (opt_.compression == Compression::kZstd) {
    compressed.resize(ZSTD_compressBound(chunk_.size()));
    const std::size_t n = ZSTD_compress(compressed.data(), compressed.size(), chunk_.data(), chunk_.size(), 3);
    if (ZSTD_isError(n)) throw std::runtime_error(std::string("zstd: ") + ZSTD_getErrorName(n));
    compressed.resize(n);
    name = "zstd";
  } else if (opt_.compression == Compression::kLz4) {
    compressed.resize(LZ4F_compressFrameBound(chunk_.size(), nullptr));
    const std::size_t n = LZ4F_compressFrame(compressed.data(), compressed.size(), chunk_.data(), chunk_.size(), nullptr);
    if (LZ4F_isError(n)) throw std::runtime_error(std::string("lz4: ") + LZ4F_getErrorName(n));
    compressed.resize(n);
    name = "lz4";
  } else {
    compressed = chunk_;
  }
  std::string c;
  le<std::uint64_t>(c, chunk_start_);
  le<std::uint64_t>(c, chunk_end_);
  le<std::uint64_t>(c, chunk_.size());
  le<std::uint32_t>(c, crc32(chunk_.data(), chunk_.size()));
  str(c, name);
  le<std::uint64_t>(c, compressed.size());
  c += compressed;
  ChunkIndex idx{chunk_start_, chunk_end_, offset_, 0, 0, compressed.size(), chunk_.size(), {}};
  const std::string chunk_record = record(kChunk, c);
  idx.length = chunk_record.size();
  out(chunk_record);
  const std::uint64_t index_start = offset_;
  for (const auto& [channel, entries] : chunk_index_) {
    std::string m;
    le<std::uint16_t>(m, channel);
    le<std::uint32_t>(m, static_cast<std::uint32_t>(entries.size() * 16));
    for (const auto& [t, off] : entries) le<std::uint64_t>(m, t), le<std::uint64_t>(m, off);
    idx.index_offsets[channel] = offset_;
    out(record(kMessageIndex, m));
  }
  idx.index_length = offset_ - index_start;
  chunk_indexes_.push_back(std::move(idx));
  if (std::fflush(f_.get()) != 0) fail("flushing");  // a cut after this keeps the whole chunk
  chunk_.clear();
  chunk_index_.clear();
  std::fill(schema_in_chunk_.begin(), schema_in_chunk_.end(), false);
  std::fill(channel_in_chunk_.begin(), channel_in_chunk_.end(), false);
}

void Writer::fail(const std::string& what) {
  const std::string why = std::strerror(errno);
  failed_ = true;
  f_.reset();  // closed now: what was flushed (the complete chunks) stays
  throw std::runtime_error(what + " " + path_ + " failed: " + why);
}

void Writer::out(const std::string& bytes) {
  if (failed_) throw std::runtime_error("MCAP writer for " + path_ + " failed earlier");
  if (std::fwrite(bytes.data(), 1, bytes.size(), f_.get()) != bytes.size()) fail("writing");
  data_crc_ = crc32(bytes.data(), bytes.size(), data_crc_);
  offset_ += bytes.size();
}

void Writer::close() {
  if (closed_ || failed_ || !f_) return;
  closed_ = true;
  flush_chunk();
  {
    std::string d;
    le<std::uint32_t>(d, data_crc_);
    out(record(kDataEnd, d));
  }
  // Summary: schemas, channels, statistics, chunk indexes, then one offset per group;
  // built whole so that the footer's CRC covers exactly what is written.
  const std::uint64_t summary_start = offset_;
  std::string summary;
  std::vector<std::tuple<Op, std::uint64_t, std::uint64_t>> groups;
  auto group = [&](Op op, const std::string& records) {
    if (records.empty()) return;
    groups.emplace_back(op, summary_start + summary.size(), records.size());
    summary += records;
  };
  std::string g;
  for (const auto& sc : schemas_) g += schema_record(sc.id, sc.name, sc.encoding, sc.data);
  group(kSchema, g);
  g.clear();
  for (const auto& c : channels_) g += channel_record(c.id, c.schema_id, c.topic, c.encoding, c.metadata);
  group(kChannel, g);
  {
    std::string st;
    le<std::uint64_t>(st, message_count_);
    le<std::uint16_t>(st, static_cast<std::uint16_t>(schemas_.size()));
    le<std::uint32_t>(st, static_cast<std::uint32_t>(channels_.size()));
    le<std::uint32_t>(st, 0);  // attachments
    le<std::uint32_t>(st, static_cast<std::uint32_t>(metadata_indexes_.size()));
    le<std::uint32_t>(st, static_cast<std::uint32_t>(chunk_indexes_.size()));
    le<std::uint64_t>(st, first_time_);
    le<std::uint64_t>(st, last_time_);
    std::string counts;
    for (const auto& [ch, n] : per_channel_) le<std::uint16_t>(counts, ch), le<std::uint64_t>(counts, n);
    le<std::uint32_t>(st, static_cast<std::uint32_t>(counts.size()));
    st += counts;
    group(kStatistics, record(kStatistics, st));
  }
  g.clear();
  for (const auto& ci : chunk_indexes_) {
    std::string c;
    le<std::uint64_t>(c, ci.start_time);
    le<std::uint64_t>(c, ci.end_time);
    le<std::uint64_t>(c, ci.offset);
    le<std::uint64_t>(c, ci.length);
    std::string offsets;
    for (const auto& [ch, off] : ci.index_offsets) le<std::uint16_t>(offsets, ch), le<std::uint64_t>(offsets, off);
    le<std::uint32_t>(c, static_cast<std::uint32_t>(offsets.size()));
    c += offsets;
    le<std::uint64_t>(c, ci.index_length);
    str(c, opt_.compression == Compression::kZstd ? "zstd" : opt_.compression == Compression::kLz4 ? "lz4" : "");
    le<std::uint64_t>(c, ci.compressed);
    le<std::uint64_t>(c, ci.uncompressed);
    g += record(kChunkIndex, c);
  }
  group(kChunkIndex, g);
  g.clear();
  for (const auto& mi : metadata_indexes_) {
    std::string c;
    le<std::uint64_t>(c, mi.offset);
    le<std::uint64_t>(c, mi.length);
    str(c, mi.name);
    g += record(kMetadataIndex, c);
  }
  group(kMetadataIndex, g);
  const std::uint64_t summary_offset_start = summary_start + summary.size();
  for (const auto& [op, start, length] : groups) {
    std::string c;
    u8(c, op);
    le<std::uint64_t>(c, start);
    le<std::uint64_t>(c, length);
    summary += record(kSummaryOffset, c);
  }
  // Footer: its CRC covers the summary through the footer's fields before the CRC.
  std::string footer;
  u8(footer, kFooter);
  le<std::uint64_t>(footer, 8 + 8 + 4);
  le<std::uint64_t>(footer, summary_start);
  le<std::uint64_t>(footer, summary_offset_start);  // Statistics is always there: never empty
  const std::uint32_t crc = crc32(footer.data(), footer.size(), crc32(summary.data(), summary.size()));
  le<std::uint32_t>(footer, crc);
  out(summary);
  out(footer);
  out(std::string(kMagic, 8));
  if (std::fflush(f_.get()) != 0) fail("flushing");
  if (std::fclose(f_.release()) != 0) {
    failed_ = true;
    throw std::runtime_error("closing " + path_ + " failed: " + std::strerror(errno));
  }
}

}  // namespace onestack::mcap
