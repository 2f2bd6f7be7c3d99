#include "onestack/mcap/reader.hpp"

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>
#include <stdexcept>

#include <lz4frame.h>
#include <zstd.h>

#include "onestack/mcap/writer.hpp"  // crc32

namespace onestack::mcap {

namespace {

constexpr char kMagic[] = "\x89MCAP0\r\n";
constexpr std::uint64_t kMaxChunk = 1ull << 30;

// A bounds-checked little-endian cursor; every read throws Short when past the end.
struct Short {
  const char* what;
};
class Cursor {
 public:
  explicit Cursor(std::span<const std::uint8_t> b) : b_(b) {}
  template <class T>
  T le(const char* what) {
    need(sizeof(T), what);
    std::uint64_t v = 0;
    for (std::size_t i = 0; i < sizeof(T); ++i) v |= static_cast<std::uint64_t>(b_[pos_ + i]) << (8 * i);
    pos_ += sizeof(T);
    return static_cast<T>(v);
  }
  std::string str(const char* what) {
    const auto n = le<std::uint32_t>(what);
    need(n, what);
    std::string s(reinterpret_cast<const char*>(b_.data() + pos_), n);
    pos_ += n;
    return s;
  }
  std::map<std::string, std::string> string_map(const char* what) {
    const auto n = le<std::uint32_t>(what);
    need(n, what);
    Cursor inner(b_.subspan(pos_, n));
    pos_ += n;
    std::map<std::string, std::string> m;
    while (!inner.done()) {
      auto k = inner.str(what);
      m[k] = inner.str(what);
    }
    return m;
  }
  std::span<const std::uint8_t> bytes(std::uint64_t n, const char* what) {
    need(n, what);
    auto s = b_.subspan(pos_, n);
    pos_ += n;
    return s;
  }
  std::span<const std::uint8_t> rest() { return bytes(b_.size() - pos_, ""); }
  bool done() const { return pos_ >= b_.size(); }
  std::size_t pos() const { return pos_; }

 private:
  void need(std::uint64_t n, const char* what) const {
    if (n > b_.size() - pos_) throw Short{what};
  }
  std::span<const std::uint8_t> b_;
  std::size_t pos_ = 0;
};

}  // namespace

Reader::Reader(const std::filesystem::path& file) : path_(file.string()) {
  const int fd = ::open(path_.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw std::runtime_error("cannot open " + path_ + ": " + std::strerror(errno));
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    throw std::runtime_error(path_ + ": not a regular file");
  }
  const auto size = static_cast<std::size_t>(st.st_size);
  if (size < 8) {
    ::close(fd);
    throw std::runtime_error(path_ + ": not an MCAP file (no leading magic)");
  }
  void* p = ::mmap(nullptr, size, PROT_READ, MAP_PRIVATE, fd, 0);
  ::close(fd);
  if (p == MAP_FAILED) throw std::runtime_error("cannot map " + path_ + ": " + std::strerror(errno));
  ::madvise(p, size, MADV_SEQUENTIAL);
  file_ = {static_cast<const std::uint8_t*>(p), size};
  if (std::memcmp(file_.data(), kMagic, 8) != 0) {
    ::munmap(p, size);
    file_ = {};
    throw std::runtime_error(path_ + ": not an MCAP file (no leading magic)");
  }
}

Reader::~Reader() {
  if (!file_.empty()) ::munmap(const_cast<std::uint8_t*>(file_.data()), file_.size());
}

bool Reader::records(std::span<const std::uint8_t> bytes, bool in_chunk, ScanResult& r,
                     const std::function<void(const MessageView&)>& on_message, std::uint64_t base) {
  Cursor c(bytes);
  while (!c.done()) {
    const std::size_t at = c.pos();
    std::uint8_t op = 0;
    std::span<const std::uint8_t> body;
    try {
      op = c.le<std::uint8_t>("record opcode");
      const auto len = c.le<std::uint64_t>("record length");
      body = c.bytes(len, "record");
    } catch (const Short& s) {
      r.stopped = std::string("the file ends inside a ") + s.what + " at byte " + std::to_string(base + at);
      return false;
    }
    try {
      Cursor b(body);
      switch (op) {
        case 0x01:  // Header
          profile_ = b.str("header");
          break;
        case 0x02:  // Footer: the end of the records
          if (in_chunk) throw Short{"footer inside a chunk"};
          r.complete = true;
          return true;
        case 0x03: {  // Schema
          SchemaInfo s;
          s.id = b.le<std::uint16_t>("schema");
          s.name = b.str("schema");
          s.encoding = b.str("schema");
          s.data = b.str("schema");
          schemas_[s.id] = std::move(s);
          break;
        }
        case 0x04: {  // Channel
          ChannelInfo ch;
          ch.id = b.le<std::uint16_t>("channel");
          ch.schema_id = b.le<std::uint16_t>("channel");
          ch.topic = b.str("channel");
          ch.message_encoding = b.str("channel");
          ch.metadata = b.string_map("channel");
          channels_[ch.id] = std::move(ch);
          break;
        }
        case 0x05: {  // Message
          MessageView m;
          const auto id = b.le<std::uint16_t>("message");
          const auto it = channels_.find(id);
          if (it == channels_.end()) {
            r.stopped = "a message at byte " + std::to_string(base + at) + " names channel " + std::to_string(id) +
                        ", which no channel record defined before it";
            return false;
          }
          m.channel = &it->second;
          m.sequence = b.le<std::uint32_t>("message");
          m.log_time = b.le<std::uint64_t>("message");
          m.publish_time = b.le<std::uint64_t>("message");
          m.data = b.rest();
          ++r.messages;
          on_message(m);
          break;
        }
        case 0x06: {  // Chunk
          if (in_chunk) throw Short{"chunk inside a chunk"};
          b.le<std::uint64_t>("chunk");  // start, end time
          b.le<std::uint64_t>("chunk");
          const auto size = b.le<std::uint64_t>("chunk");
          const auto crc = b.le<std::uint32_t>("chunk");
          const std::string compression = b.str("chunk");
          const auto clen = b.le<std::uint64_t>("chunk");
          const auto data = b.bytes(clen, "chunk");
          std::vector<std::uint8_t> plain;
          // Bound the size before allocating it: a few bytes must not claim gigabytes.
          if (size > kMaxChunk) throw Short{"chunk larger than 1 GiB"};
          if (compression.empty()) {
            if (size != data.size()) throw Short{"stored chunk whose size differs from its data"};
            plain.assign(data.begin(), data.end());
          } else if (compression == "zstd") {
            const unsigned long long framed = ZSTD_getFrameContentSize(data.data(), data.size());
            if (framed != size) throw Short{"zstd chunk whose frame does not give its size"};
            plain.resize(size);
            const std::size_t n = ZSTD_decompress(plain.data(), plain.size(), data.data(), data.size());
            if (ZSTD_isError(n) || n != size) throw Short{"zstd chunk that does not decompress"};
          } else if (compression == "lz4") {
            if (size > 256 * data.size() + 65536) throw Short{"lz4 chunk claiming more than lz4 can expand to"};
            plain.resize(size);
            LZ4F_dctx* ctx = nullptr;
            if (LZ4F_isError(LZ4F_createDecompressionContext(&ctx, LZ4F_VERSION))) throw Short{"lz4 context"};
            std::size_t out = plain.size(), in = data.size();
            const std::size_t rc = LZ4F_decompress(ctx, plain.data(), &out, data.data(), &in, nullptr);
            LZ4F_freeDecompressionContext(ctx);
            if (LZ4F_isError(rc) || out != size) throw Short{"lz4 chunk that does not decompress"};
          } else {
            r.stopped = "chunk at byte " + std::to_string(base + at) + " uses compression '" + compression +
                        "' (zstd, lz4 and none are read)";
            return false;
          }
          if (plain.size() != size) throw Short{"chunk whose size differs from its header"};
          if (crc != 0 && crc32(plain.data(), plain.size()) != crc) {
            r.stopped = "chunk at byte " + std::to_string(base + at) + ": CRC mismatch";
            return false;
          }
          ++r.chunks;
          if (!records(plain, true, r, on_message, base + at)) return false;
          break;
        }
        case 0x0C: {  // Metadata
          if (in_chunk) throw Short{"metadata inside a chunk"};
          std::string name = b.str("metadata");
          metadata_[name] = b.string_map("metadata");
          break;
        }
        case 0x0F:  // DataEnd: the summary follows
          r.summary = true;
          break;
        default:  // indexes, statistics, attachments, metadata: not needed to read messages
          break;
      }
    } catch (const Short& s) {
      r.stopped = std::string("malformed ") + s.what + " record at byte " + std::to_string(base + at);
      return false;
    }
  }
  if (!in_chunk) r.stopped = "the file ends without a footer (cut while being written?)";
  return true;
}

ScanResult Reader::scan(const std::function<void(const MessageView&)>& on_message) {
  ScanResult r;
  schemas_.clear();
  channels_.clear();
  metadata_.clear();
  std::span<const std::uint8_t> all(file_);
  records(all.subspan(8), false, r, on_message, 8);
  if (r.complete && (file_.size() < 16 || std::memcmp(file_.data() + file_.size() - 8, kMagic, 8) != 0)) {
    r.complete = false;
    r.stopped = "no trailing magic after the footer";
  }
  if (r.complete) r.stopped.clear();
  return r;
}

}  // namespace onestack::mcap
