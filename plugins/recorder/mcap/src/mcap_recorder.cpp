// The trip recorder (docs/recording.md): chosen in-process topics to MCAP in the DDS edge's
// ROS 2 forms (CDR payloads, ros2msg schemas). The step only moves shared pointers into one
// bounded queue; conversion, CDR, compression and writes run on the recorder's thread.
#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include <sys/resource.h>
#include <unistd.h>

#include "onestack/dds/encoded_topic.hpp"
#include "onestack/dds/schema.hpp"
#include "onestack/msgs/operator.hpp"
#include "onestack/mcap/writer.hpp"
#include "onestack/runtime/drop_oldest_ring.hpp"
#include "onestack/runtime/plugin.hpp"
#include "onestack/topics.hpp"

namespace onestack::plugins::mcap_recorder {
namespace rt = onestack::runtime;
namespace fs = std::filesystem;

namespace {

// The open file and the ids its schemas and channels have in it.
class Sink {
 public:
  Sink(fs::path base, mcap::WriterOptions opt, std::uint64_t max_bytes, rt::Duration max_span,
       std::map<std::string, std::string> metadata)
      : base_(std::move(base)), opt_(opt), max_bytes_(max_bytes), max_span_(max_span), metadata_(std::move(metadata)) {}
  // The file for the next message at `t`: opened on the first, rotated when over a limit.
  // Names: `base`, then <stem>_001.mcap, <stem>_002.mcap, ... (rotation, a start after a
  // stop), each the first that does not exist yet: an earlier trip is never overwritten.
  mcap::Writer& at(rt::Time t) {
    if (w_ && ((max_bytes_ > 0 && w_->bytes() >= max_bytes_) || (max_span_.count() > 0 && t - first_ >= max_span_)))
      close();
    if (!w_) {
      fs::path file;
      do {
        file = base_;
        if (index_ > 0) {
          char n[16];
          std::snprintf(n, sizeof n, "_%03u", index_);
          file = base_.parent_path() / (base_.stem().string() + n + base_.extension().string());
        }
        ++index_;
      } while (fs::exists(file) && index_ < 100000);
      w_ = std::make_unique<mcap::Writer>(file, opt_);
      auto meta = metadata_;
      meta["file_index"] = std::to_string(files_.size());
      w_->add_metadata("onestack", meta);
      files_.push_back(file.string());
      first_ = t;
      ++generation_;
      schemas_.clear();
      tf_static_ = 0;
    }
    return *w_;
  }
  // The /tf_static channel of the open file (one for every cloud's mount).
  std::uint16_t tf_static() {
    if (tf_static_ == 0) {
      const dds::TypeInfo* type = dds::find_type("tf2_msgs/msg/TFMessage");
      tf_static_ = w_->add_channel(schema(*type), "/tf_static", "cdr", {{"writer", "mcap_recorder"}});
    }
    return tf_static_;
  }
  std::uint16_t schema(const dds::TypeInfo& type) {
    const std::string name(type.ros_name);
    auto it = schemas_.find(name);
    if (it == schemas_.end()) it = schemas_.emplace(name, w_->add_schema(name, "ros2msg", dds::ros2msg_schema(name))).first;
    return it->second;
  }
  void flush() {
    if (w_) w_->flush();
  }
  void close() {
    if (!w_) return;
    auto w = std::move(w_);
    w->close();
  }
  std::uint64_t generation() const { return generation_; }
  std::uint64_t bytes() const { return w_ ? w_->bytes() : 0; }
  const std::vector<std::string>& files() const { return files_; }

 private:
  fs::path base_;
  mcap::WriterOptions opt_;
  std::uint64_t max_bytes_;
  rt::Duration max_span_;
  std::unique_ptr<mcap::Writer> w_;
  std::map<std::string, std::string> metadata_;
  std::map<std::string, std::uint16_t> schemas_;
  std::uint16_t tf_static_ = 0;
  std::vector<std::string> files_;
  rt::Time first_{0};
  unsigned index_ = 0;
  std::uint64_t generation_ = 0;
};

struct Item {
  std::size_t topic = 0;
  std::shared_ptr<const void> msg;
  rt::Time published{0};
  std::uint64_t sequence = 0;  // the topic's: gaps in the file show drops
};

// One recorded topic: the edge's encoder (reader + forms) and its channels in the open file.
struct RecordedTopic {
  std::unique_ptr<dds::EncodedTopic> enc;
  std::atomic<std::uint64_t> recorded{0}, failed{0};
  std::size_t held = 0;          // under the recorder's lock: taken, not yet written
  std::uint64_t held_drops = 0;  // under the recorder's lock
  std::string writer;            // from start()
  std::vector<std::uint16_t> channel;     // per form, in the open file
  std::vector<std::uint64_t> generation;  // per form: the file its channel belongs to
  std::vector<std::uint8_t> buffer;

  // Recorder thread: every form of the message into the file for its time.
  void write(const void* msg, rt::Time published, std::uint64_t sequence, Sink& sink) {
    const auto t = static_cast<std::uint64_t>(std::max<std::int64_t>(published.count(), 0));
    mcap::Writer& w = sink.at(published);
    const auto& forms = enc->forms();
    channel.resize(forms.size());
    generation.resize(forms.size(), 0);
    bool ok = true;
    for (std::size_t i = 0; i < forms.size(); ++i) {
      if (generation[i] != sink.generation()) {  // a new file: the channel again
        auto meta = enc->metadata(msg);
        meta["onestack_topic"] = enc->topic();
        meta["writer"] = writer;
        channel[i] = w.add_channel(sink.schema(*forms[i].type), forms[i].channel, "cdr", std::move(meta));
        generation[i] = sink.generation();
        // A cloud's mount on /tf_static, so that viewers can place it (as the bridge does).
        if (i == 0 && enc->static_transform(msg, buffer)) w.write(sink.tf_static(), t, t, buffer.data(), buffer.size());
      }
      if (!enc->encode(msg, i, buffer)) {
        ok = false;
        continue;
      }
      w.write(channel[i], t, t, buffer.data(), buffer.size(), static_cast<std::uint32_t>(sequence));
    }
    (ok ? recorded : failed).fetch_add(1, std::memory_order_relaxed);
  }
};

mcap::Compression compression(const std::string& c) {
  if (c == "zstd") return mcap::Compression::kZstd;
  if (c == "lz4") return mcap::Compression::kLz4;
  return mcap::Compression::kNone;
}

}  // namespace

class McapRecorder final : public rt::Component {
 public:
  static rt::ParamSchema schema() {
    rt::ParamSchema s;
    s.add_string("file", "trip.mcap",
                 "the recording, relative to the pipeline file; later files (rotation, a start after a stop) <stem>_NNN.mcap")
        .add_string_list("topics", {}, "in-process topics recorded; sensors/lidar/* stands for the lidar_count scans")
        .add_int("lidar_count", 1, "", "how many scans sensors/lidar/* stands for", 0, 64)
        .add_string("compression", "zstd", "chunk compression", {"zstd", "lz4", "none"})
        .add_int("chunk_size", 1024, "KiB", "a chunk closes at this much uncompressed data", 1, 1 << 20)
        .add_double("chunk_duration", 1.0, "s", "... or once it spans this much log time (0: by size only)", 0, 3600)
        .add_int("max_file_size", 0, "MiB", "rotate to a new file at this size (0: never)", 0, 1 << 20)
        .add_double("max_file_duration", 0, "s", "rotate to a new file after this much log time (0: never)", 0, 1e6)
        .add_int("queue_depth", 256, "", "messages held for the recorder thread, all topics", 1, 1 << 20)
        .add_int("max_held", 2, "",
                 "per topic of messages with buffers or above 64 KiB (held, zero-copy: each holds a slot of its "
                 "writer's loan pool): messages waiting for the recorder thread, and its reader's queue; one more is "
                 "dropped, or waited for",
                 1, 4)
        .add_int("reader_depth", 16, "", "per topic of small fixed-size messages (copied): messages held between two steps",
                 1, 4096)
        .add_string("on_full", "drop",
                    "a full hand-over (max_held of a topic, or queue_depth) drops the new message, counted (drop), or "
                    "holds the step until there is room (wait: simulated clock only)",
                    {"drop", "wait"})
        .add_bool("recording", true, "record from the start; false: wait for a record_start operator command")
        .add_string_list("metadata", {}, "key=value pairs for each file's Metadata record 'onestack' (scenario, vehicle, ...)")
        .add_double("rate_hz", 100, "Hz", "how often the pipeline side hands messages over", 1, 2000);
    return s;
  }

  ~McapRecorder() override { stop_thread(); }

  void configure(rt::Context& ctx) override {
    ctx_ = &ctx;
    const auto& p = ctx.params();
    const auto names = p.get<std::vector<std::string>>("topics");
    if (names.empty()) throw std::invalid_argument("topics: nothing to record");
    const auto expanded = dds::expand_topics(names, p.get_int("lidar_count"));
    const auto depth = static_cast<std::size_t>(p.get_int("reader_depth"));
    const auto max_held = static_cast<std::size_t>(p.get_int("max_held"));
    for (std::size_t i = 0; i < expanded.size(); ++i) {
      const std::string& n = expanded[i];
      auto t = std::make_unique<RecordedTopic>();
      try {
        t->enc = dds::make_encoded_topic(ctx, n, depth, max_held);
      } catch (const std::invalid_argument& e) {
        throw std::invalid_argument("topics[" + std::to_string(i) + "]: " + e.what() + ": nothing to record");
      }
      topics_.push_back(std::move(t));
    }
    mcap::WriterOptions opt;
    opt.compression = compression(p.get_string("compression"));
    opt.chunk_size = static_cast<std::size_t>(p.get_int("chunk_size")) * 1024;
    opt.chunk_duration_ns = static_cast<std::uint64_t>(p.get_double("chunk_duration") * 1e9);
    file_ = ctx.resolve_path(p.get_string("file"));
    if (fs::path(file_).extension() != ".mcap") throw std::invalid_argument("file: '" + file_ + "' does not end in .mcap");
    max_file_size_ = static_cast<std::uint64_t>(p.get_int("max_file_size")) << 20;
    max_file_duration_ = rt::from_seconds(p.get_double("max_file_duration"));
    writer_options_ = opt;
    queue_depth_ = static_cast<std::size_t>(p.get_int("queue_depth"));
    queue_ = std::make_unique<rt::DropOldestRing<Item>>(queue_depth_ + kMarkerRoom);
    wait_ = p.get_string("on_full") == "wait";
    max_held_ = static_cast<std::size_t>(p.get_int("max_held"));
    recording_ = p.get_bool("recording");
    commands_ = ctx.reader<msgs::OperatorCommand>(topics::kOperatorCommand, rt::ReaderOptions::queue(8).as_optional());
    for (const auto& kv : p.get<std::vector<std::string>>("metadata")) {
      const auto eq = kv.find('=');
      if (eq == std::string::npos || eq == 0) throw std::invalid_argument("metadata: '" + kv + "' is not key=value");
      metadata_[kv.substr(0, eq)] = kv.substr(eq + 1);
    }
    ctx.set_default_trigger(rt::Trigger::periodic(p.get_double("rate_hz")));
  }

  void start() override {
    if (wait_ && !ctx_->clock().is_simulated())
      throw std::runtime_error("on_full: wait holds the step and is for simulated time only; use drop");
    std::error_code ec;
    fs::create_directories(fs::path(file_).parent_path(), ec);
    for (auto& t : topics_) t->writer = t->enc->writer();
    // Each file's Metadata record "onestack": how it was recorded (replay reads it).
    auto meta = metadata_;
    meta["clock"] = ctx_->clock().is_simulated() ? "simulated" : "system";
    meta["start_ns"] = std::to_string(ctx_->now().count());
    meta["component"] = ctx_->name();
    sink_ = std::make_unique<Sink>(file_, writer_options_, max_file_size_, max_file_duration_, std::move(meta));
    running_ = true;
    thread_ = std::thread([this] { run(); });
  }

  void step() override { take_all(); }

  void stop() override {
    take_all();  // what was published after the last step
    stop_thread();
    report(ctx_->now());
  }

 private:
  struct Taken {
    rt::Time published;
    std::size_t topic;  // kCommand: an operator command
    rt::Delivery<std::shared_ptr<const void>> d;
    msgs::OperatorCommand::Kind command{};
  };

  // Everything the readers hold, in publication order; a command applies to the messages
  // published after it (at the same time too), so a stop closes the file after exactly what
  // came before it.
  void take_all() {
    if (!thread_.joinable()) return;  // start() failed: nothing would write them
    taken_.clear();
    while (auto c = commands_->take_delivery())
      if (c.msg->command == msgs::OperatorCommand::Kind::kRecordStart || c.msg->command == msgs::OperatorCommand::Kind::kRecordStop)
        taken_.push_back({c.published, kCommand, {}, c.msg->command});
    for (std::size_t i = 0; i < topics_.size(); ++i)
      while (auto d = topics_[i]->enc->take()) taken_.push_back({d.published, i, std::move(d), {}});
    std::stable_sort(taken_.begin(), taken_.end(), [](const Taken& a, const Taken& b) {
      return a.published != b.published ? a.published < b.published : (a.topic == kCommand) > (b.topic == kCommand);
    });
    for (auto& t : taken_) {
      if (t.topic == kCommand) {
        const bool start = t.command == msgs::OperatorCommand::Kind::kRecordStart;
        if (start == recording_) continue;  // already so
        recording_ = start;
        // A marker in the queue behind the messages before it: the thread writes them, then
        // closes the file (stop) or clears a failure (start). Room is kept beyond queue_depth.
        std::lock_guard l(m_);
        if (queue_->size() < queue_->capacity()) queue_->push(Item{start ? kStartFile : kCloseFile, nullptr, rt::Time{0}, 0});
        wake_.notify_one();
        continue;
      }
      if (!recording_) continue;
      RecordedTopic& rt_ = *topics_[t.topic];
      const bool copies = rt_.enc->copies();
      std::unique_lock l(m_);
      auto room = [&] { return ((copies || rt_.held < max_held_) && queue_->size() < queue_depth_) || !running_; };
      if (wait_) space_.wait(l, room);
      if (!copies && rt_.held >= max_held_) {  // never hold more of a writer's slots than that
        ++rt_.held_drops;
        continue;
      }
      if (queue_->size() >= queue_depth_) {  // the new one goes: every held one is counted
        ++queue_dropped_;
        continue;
      }
      if (!copies) ++rt_.held;
      queue_->push(Item{t.topic, std::move(t.d.msg), t.published, t.d.sequence});
      wake_.notify_one();
    }
    taken_.clear();  // no message outlives the step here
    const rt::Time now = ctx_->now();
    if (now - last_report_ >= kReportPeriod) report(now);
  }

  void run() {
    // Below the pipeline's threads: compression must not preempt a step (Linux: per-thread nice).
    if (setpriority(PRIO_PROCESS, static_cast<id_t>(::gettid()), kThreadNice) != 0)
      ctx_->log().debug("recorder thread: nice {} not applied", kThreadNice);
    while (true) {
      Item item;
      {
        std::unique_lock l(m_);
        wake_.wait(l, [this] { return !queue_->empty() || !running_; });
        if (!queue_->pop(item)) break;  // stopped, and everything written
        space_.notify_one();
      }
      try {
        if (item.topic == kCloseFile) {
          sink_->close();
          continue;
        }
        if (item.topic == kStartFile) {
          failed_ = false;  // a start after an error tries a new file
          continue;
        }
        if (!item.msg) continue;
        if (failed_) topics_[item.topic]->failed.fetch_add(1, std::memory_order_relaxed);
        else topics_[item.topic]->write(item.msg.get(), item.published, item.sequence, *sink_);
        if (sink_->generation() != generation_seen_) {
          generation_seen_ = sink_->generation();
          std::lock_guard l(error_m_);
          file_now_ = sink_->files().back();
        }
      } catch (const std::exception& e) {
        std::lock_guard l(error_m_);
        error_ = e.what();
        failed_ = true;
        try {
          sink_->close();  // keeps what was written; the next message after a start opens a new file
        } catch (const std::exception&) {
        }
      }
      if (item.msg) release(item);
    }
    try {
      sink_->close();
    } catch (const std::exception& e) {
      std::lock_guard l(error_m_);
      error_ = e.what();
      failed_ = true;
    }
  }

  void release(Item& item) {
    item.msg.reset();  // the writer's slot goes back before the step may take another
    std::lock_guard l(m_);
    if (!topics_[item.topic]->enc->copies()) --topics_[item.topic]->held;  // it held its writer's slot
    space_.notify_one();
  }

  void stop_thread() {
    {
      std::lock_guard l(m_);
      running_ = false;
    }
    wake_.notify_all();
    space_.notify_all();
    if (thread_.joinable()) thread_.join();
  }

  void report(rt::Time now) {
    last_report_ = now;
    std::vector<rt::KeyValue> values;
    std::uint64_t recorded = 0, dropped = 0;
    std::vector<std::uint64_t> held_drops;
    {
      std::lock_guard l(m_);
      for (const auto& t : topics_) held_drops.push_back(t->held_drops);
    }
    for (std::size_t i = 0; i < topics_.size(); ++i) {
      const auto& t = topics_[i];
      const std::uint64_t d = t->enc->reader_dropped() + held_drops[i];
      values.push_back({t->enc->topic(), "recorded " + std::to_string(t->recorded.load()) + ", dropped " + std::to_string(d) +
                                      ", failed " + std::to_string(t->failed.load())});
      recorded += t->recorded.load(), dropped += d;
    }
    std::uint64_t queue_dropped = 0;
    {
      std::lock_guard l(m_);
      queue_dropped = queue_dropped_;
    }
    dropped += queue_dropped;
    values.push_back({"queue_dropped", std::to_string(queue_dropped)});
    {
      std::lock_guard l(error_m_);
      values.push_back({"file", file_now_.empty() ? file_ : file_now_});
    }
    values.push_back({"recorded_total", std::to_string(recorded)});
    values.push_back({"dropped_total", std::to_string(dropped)});
    std::string error;
    {
      std::lock_guard l(error_m_);
      error = error_;
    }
    if (failed_) ctx_->status().error("recording stopped: " + error, std::move(values));
    else if (dropped > 0) ctx_->status().warn("recording, messages dropped", std::move(values));
    else ctx_->status().report(rt::Level::kOk, recording_ ? "recording" : "waiting for record_start", std::move(values));
  }

  rt::Context* ctx_ = nullptr;
  std::vector<std::unique_ptr<RecordedTopic>> topics_;
  rt::Reader<msgs::OperatorCommand>* commands_ = nullptr;
  std::string file_;
  std::unique_ptr<Sink> sink_;  // the recorder thread's
  std::map<std::string, std::string> metadata_;
  mcap::WriterOptions writer_options_;
  std::uint64_t max_file_size_ = 0;
  rt::Duration max_file_duration_{0};
  std::unique_ptr<rt::DropOldestRing<Item>> queue_;
  std::uint64_t queue_dropped_ = 0;  // under m_
  std::string file_now_;             // under error_m_: the file being written
  std::mutex m_, error_m_;
  std::condition_variable wake_, space_;
  std::thread thread_;
  bool running_ = false, wait_ = false;
  std::size_t queue_depth_ = 256;
  static constexpr std::size_t kMarkerRoom = 16;
  // Markers in place of an Item's topic.
  static constexpr std::size_t kCloseFile = static_cast<std::size_t>(-1);  // close the file
  static constexpr std::size_t kStartFile = static_cast<std::size_t>(-2);  // recording again
  static constexpr std::size_t kCommand = static_cast<std::size_t>(-3);    // Taken: a command
  std::vector<Taken> taken_;
  std::size_t max_held_ = 2;
  std::uint64_t generation_seen_ = 0;  // the recorder thread's
  std::atomic<bool> failed_{false}, recording_{true};
  std::string error_;
  static constexpr int kThreadNice = 10;
  static constexpr rt::Duration kReportPeriod = std::chrono::milliseconds(100);
  rt::Time last_report_{-kReportPeriod};
};

rt::ComponentFactory player_factory();  // mcap_player.cpp

}  // namespace onestack::plugins::mcap_recorder

ONESTACK_PLUGIN("mcap_recorder",
                ONESTACK_COMPONENT(onestack::plugins::mcap_recorder::McapRecorder, "mcap_recorder", "generic",
                                   "records chosen topics to MCAP in the DDS edge's ROS 2 forms (Foxglove, replay)"),
                onestack::plugins::mcap_recorder::player_factory())
