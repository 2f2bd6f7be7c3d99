// The DDS edge (docs/dds.md): exports selected in-process topics over Fast DDS in ROS 2
// layouts and names, and brings mission requests and operator commands in. The pipeline
// side only moves shared pointers into bounded drop-oldest queues; conversion and DDS
// writes run on the bridge's own thread, so a slow or stalled external reader never
// touches a step's timing.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "onestack/dds/convert.hpp"
#include "onestack/dds/edge.hpp"
#include "onestack/dds/guarded_type.hpp"
#include "onestack/dds/participant.hpp"
#include "onestack/runtime/drop_oldest_ring.hpp"
#include "onestack/runtime/plugin.hpp"
#include "onestack/topics.hpp"
#include "onestack/vehicles/vehicle.hpp"
#include "authority.hpp"
#include "topic_spec.hpp"

namespace onestack::plugins::dds_bridge {
namespace rt = onestack::runtime;
namespace fdds = eprosima::fastdds::dds;

namespace {

fdds::DataWriterQos writer_qos(const BridgedTopic& t) {
  fdds::DataWriterQos q = fdds::DATAWRITER_QOS_DEFAULT;
  q.reliability().kind = t.reliable ? fdds::RELIABLE_RELIABILITY_QOS : fdds::BEST_EFFORT_RELIABILITY_QOS;
  q.reliability().max_blocking_time = eprosima::fastrtps::Duration_t(0, 10'000'000);
  q.durability().kind = t.transient_local ? fdds::TRANSIENT_LOCAL_DURABILITY_QOS : fdds::VOLATILE_DURABILITY_QOS;
  q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;  // a stalled reader never blocks the writer
  q.history().depth = t.depth;
  q.endpoint().history_memory_policy = eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
  q.publish_mode().kind = fdds::ASYNCHRONOUS_PUBLISH_MODE;  // large samples are fragmented off-thread
  return q;
}

// The bridge's publisher and subscriber on its participant.
class DdsSide {
 public:
  DdsSide(fdds::DomainParticipant* p) : participant_(p) {
    publisher_ = p->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
    subscriber_ = p->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
    if (!publisher_ || !subscriber_) throw std::runtime_error("cannot create the DDS publisher/subscriber");
  }
  fdds::Topic* topic(const std::string& name, fdds::TopicDataType* type) {
    return dds::find_or_create_topic(participant_, name, std::unique_ptr<fdds::TopicDataType>(type));
  }
  fdds::DataWriter* writer(const std::string& name, fdds::TopicDataType* type, const BridgedTopic& spec) {
    auto* w = publisher_->create_datawriter(topic(name, type), writer_qos(spec));
    if (!w) throw std::runtime_error("cannot create a DDS writer on '" + name + "'");
    return w;
  }
  fdds::DataReader* reader(const std::string& name, fdds::TopicDataType* type, const BridgedTopic& spec,
                           fdds::DataReaderListener* listener) {
    auto* r = subscriber_->create_datareader(topic(name, type), dds::reader_qos(spec.reliable, spec.transient_local, spec.depth), listener,
                                             fdds::StatusMask::data_available());
    if (!r) throw std::runtime_error("cannot create a DDS reader on '" + name + "'");
    return r;
  }

 private:
  fdds::DomainParticipant* participant_;
  fdds::Publisher* publisher_ = nullptr;
  fdds::Subscriber* subscriber_ = nullptr;
};

struct Counters {
  std::atomic<std::uint64_t> dropped{0}, written{0}, failed{0};
};

class Outbound {
 public:
  virtual ~Outbound() = default;
  virtual void poll() = 0;        // pipeline strand: reader -> queue (pointer moves only)
  virtual bool flush_one() = 0;   // bridge thread: queue -> convert -> DDS
  virtual std::size_t matched() const = 0;
  virtual std::uint64_t dropped() const = 0;
  const BridgedTopic& spec() const { return spec_; }
  Counters counters;

 protected:
  BridgedTopic spec_;
};

// Messages the bridge thread has not written yet: the runtime's drop-oldest ring under a
// lock (the step and the bridge thread). No allocation after construction.
template <class T>
class DropOldestQueue {
 public:
  explicit DropOldestQueue(std::size_t capacity) : ring_(capacity) {}
  bool push(std::shared_ptr<const T> m) {  // false: the oldest was dropped
    std::lock_guard l(m_);
    return ring_.push(std::move(m));
  }
  std::shared_ptr<const T> pop() {
    std::lock_guard l(m_);
    std::shared_ptr<const T> m;
    ring_.pop(m);
    return m;
  }

 private:
  std::mutex m_;
  rt::DropOldestRing<std::shared_ptr<const T>> ring_;
};

template <rt::Message T>
class OutboundTopic final : public Outbound {
 public:
  using Write = std::function<bool(fdds::DataWriter*, const T&)>;
  OutboundTopic(rt::Context& ctx, const BridgedTopic& spec, std::size_t queue_depth) : queue_(queue_depth) {
    spec_ = spec;
    // Event topics keep every message (their table depth); streams keep two between steps,
    // so the bridge holds few of a writer's loan-pool slots.
    const auto table = topics::reader_options(spec.topic);
    const std::size_t depth = table.kind == rt::ReaderKind::kQueue ? std::max<std::size_t>(table.depth, 2) : 2;
    reader_ = ctx.reader<T>(spec.topic, rt::ReaderOptions::queue(depth).as_optional());
  }
  template <class PubSub, class Convert>
  void add_output(DdsSide& dds, const std::string& name, Convert convert) {
    fdds::DataWriter* w = dds.writer(name, new PubSub(), spec_);
    outputs_.push_back({w, [convert](fdds::DataWriter* writer, const T& m) {
                          auto sample = convert(m);
                          return writer->write(&sample);
                        }});
  }
  void poll() override {
    while (auto m = reader_->take()) {
      if (!queue_.push(std::move(m))) counters.dropped.fetch_add(1, std::memory_order_relaxed);
    }
  }
  bool flush_one() override {
    const auto m = queue_.pop();
    if (!m) return false;
    bool ok = true;
    for (auto& [writer, write] : outputs_) ok = write(writer, *m) && ok;
    (ok ? counters.written : counters.failed).fetch_add(1, std::memory_order_relaxed);  // per message
    return true;
  }
  // Drops in the bridge's queue plus those of its in-process reader between two steps.
  std::uint64_t dropped() const override { return counters.dropped.load() + reader_->dropped(); }
  std::size_t matched() const override {  // readers of the first (main) DDS topic
    fdds::PublicationMatchedStatus s;
    outputs_.front().first->get_publication_matched_status(s);
    return static_cast<std::size_t>(s.current_count);
  }

 private:
  rt::Reader<T>* reader_ = nullptr;
  std::vector<std::pair<fdds::DataWriter*, Write>> outputs_;
  DropOldestQueue<T> queue_;
};

class Inbound {
 public:
  virtual ~Inbound() = default;
  virtual void publish_pending(rt::Time now) = 0;  // pipeline strand
  const BridgedTopic& spec() const { return spec_; }
  std::atomic<std::uint64_t> accepted{0}, rejected{0}, overflow{0};
  std::string last_reason() const {
    std::lock_guard l(reason_m_);
    return last_reason_;
  }
  dds::DecodeFailures decode_failures;

 protected:
  void reject(std::string why) {
    rejected.fetch_add(1, std::memory_order_relaxed);
    std::lock_guard l(reason_m_);
    last_reason_ = std::move(why);
  }
  BridgedTopic spec_;
  mutable std::mutex reason_m_;
  std::string last_reason_;
};

// The bridge's decisions on inbound commands, written to rt/operator/status by the bridge
// thread (from the listener for refusals, from the step for accepted commands).
// This host's wall clock in ns since the epoch: what senders stamp and number commands by.
std::uint64_t wall_ns() {
  return static_cast<std::uint64_t>(
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count());
}

class StatusOut {
 public:
  explicit StatusOut(fdds::DataWriter* writer) : writer_(writer) {}
  void post(const std::string& topic, const std::string& source, std::uint64_t sequence, bool accepted,
            std::string reason) {
    dds::ros::CommandStatus s;
    s.header().stamp(dds::to_ros_time(rt::Time(static_cast<std::int64_t>(wall_ns()))));  // for the sender to compare
    s.topic(topic);
    s.source(source);
    s.sequence_number(sequence);
    s.accepted(accepted);
    s.reason(std::move(reason));
    std::lock_guard l(m_);
    if (pending_.size() < kMaxPending) pending_.push_back(std::move(s));
  }
  void flush() {
    {
      std::lock_guard l(m_);
      if (pending_.empty()) return;
      writing_.swap(pending_);
    }
    for (auto& s : writing_) writer_->write(&s);
    writing_.clear();
  }

 private:
  static constexpr std::size_t kMaxPending = 256;  // a flood of refusals is not all answered
  fdds::DataWriter* writer_;
  std::mutex m_;
  std::vector<dds::ros::CommandStatus> pending_, writing_;
};

// Seconds from the sender's write (its DDS source timestamp, the sender's wall clock) to
// `now_ns`; nullopt when the sample carries none.
std::optional<double> age_of(const fdds::SampleInfo& info, std::uint64_t now_ns) {
  const auto& t = info.source_timestamp;
  if (t == eprosima::fastrtps::c_TimeInvalid || (t.seconds() == 0 && t.nanosec() == 0)) return std::nullopt;
  return static_cast<double>(now_ns) * 1e-9 - (t.seconds() + t.nanosec() * 1e-9);
}

// A stop is obeyed from an allowed source even when stale (CommandAuthority).
bool is_stop(const dds::ros::OperatorCommand& c) {
  return c.command() == static_cast<std::uint8_t>(msgs::OperatorCommand::Kind::kStop);
}
bool is_stop(const dds::ros::MissionRequest&) { return false; }

template <class Dds, class PubSub, rt::Message Msg>
class InboundTopic final : public Inbound, public fdds::DataReaderListener {
 public:
  InboundTopic(rt::Context& ctx, DdsSide& dds, const BridgedTopic& spec, dds::InboundLimits limits,
               dds::Precheck precheck, std::size_t inbox, CommandAuthority authority, StatusOut* status)
      : ctx_(ctx), limits_(limits), authority_(std::move(authority)), status_(status), inbox_(inbox) {
    spec_ = spec;
    writer_ = ctx.writer<Msg>(spec.topic);
    reader_ = dds.reader(spec.dds_name, new dds::GuardedType<PubSub>(&decode_failures, precheck), spec, this);
  }
  void on_data_available(fdds::DataReader* reader) override {
    Dds sample;
    fdds::SampleInfo info;
    while (reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      Pending p;
      std::string why = dds::from_dds(sample, p.msg, limits_);
      if (why.empty()) {
        const std::uint64_t now = wall_ns();  // one reading for the age and the sequence bound
        why = authority_.admit(sample.source(), sample.sequence_number(), age_of(info, now), is_stop(sample), now);
      }
      if (!why.empty()) {
        reject(why);
        // At most one line per second: a flood of refused samples must not flood the log.
        const auto t = std::chrono::steady_clock::now();
        if (t - last_log_ >= std::chrono::seconds(1)) {
          ctx_.log().warn("{}: rejected a sample{}: {}", spec_.dds_name,
                          unlogged_ ? " (and " + std::to_string(unlogged_) + " more since the last line)" : "", why);
          last_log_ = t;
          unlogged_ = 0;
        } else {
          ++unlogged_;
        }
        status_->post(spec_.topic, sample.source(), sample.sequence_number(), false, std::move(why));
        continue;
      }
      p.source = sample.source();
      p.sequence = sample.sequence_number();
      std::lock_guard l(m_);
      if (inbox_.size() == inbox_.capacity()) {  // the oldest goes, and its sender hears so
        Pending old;
        inbox_.pop(old);
        overflow.fetch_add(1, std::memory_order_relaxed);
        status_->post(spec_.topic, old.source, old.sequence, false,
                      "dropped: " + std::to_string(inbox_.capacity()) + " newer commands arrived before the next step");
      }
      inbox_.push(std::move(p));
    }
  }
  void publish_pending(rt::Time now) override {
    if (const auto n = decode_failures.count(); n > logged_failures_) {
      ctx_.log().warn("{}: refused {} undecodable sample(s): {}", spec_.dds_name, n - logged_failures_,
                      decode_failures.last());
      logged_failures_ = n;
    }
    ready_.clear();  // keeps its capacity: no allocation once warm
    {
      std::lock_guard l(m_);
      inbox_.drain([this](Pending p) { ready_.push_back(std::move(p)); });
    }
    for (auto& p : ready_) {
      p.msg.stamp = now;  // the pipeline's clock, not the sender's
      writer_.publish(std::move(p.msg));
      accepted.fetch_add(1, std::memory_order_relaxed);
      status_->post(spec_.topic, p.source, p.sequence, true, "");
    }
  }
  fdds::DataReader* reader() const { return reader_; }

 private:
  struct Pending {
    Msg msg;
    std::string source;
    std::uint64_t sequence = 0;
  };
  rt::Context& ctx_;
  dds::InboundLimits limits_;
  CommandAuthority authority_;  // the listener's only
  std::chrono::steady_clock::time_point last_log_{};  // listener thread only
  std::uint64_t unlogged_ = 0;
  StatusOut* status_;
  rt::Writer<Msg> writer_;
  fdds::DataReader* reader_ = nullptr;
  std::mutex m_;
  rt::DropOldestRing<Pending> inbox_;  // inbox_depth samples
  std::vector<Pending> ready_;
  std::uint64_t logged_failures_ = 0;
};

}  // namespace

class DdsBridge final : public rt::Component {
 public:
  static rt::ParamSchema schema() {
    rt::ParamSchema s;
    s.add_int("domain", -1, "", "DDS domain id; -1: $ROS_DOMAIN_ID, else 0", -1, dds::kMaxDomain)
        .add_string_list("outbound", {},
                         "topics exported, each '<topic> [reliable|best_effort] [transient_local|volatile] "
                         "[depth=N] [as=<dds name>]'")
        .add_string_list("inbound", {}, "topics taken in (mission/request, operator/command), same options")
        .add_int("queue_depth", 3, "", "per exported topic: messages held for the bridge thread (oldest dropped)",
                 1, 1024)
        .add_int("inbox_depth", 32, "", "per inbound topic: samples held until the next step", 1, 1024)
        .add_double("rate_hz", 100, "Hz", "how often the pipeline side hands messages over", 1, 2000)
        .add_bool("shared_memory", true, "use the shared-memory transport")
        .add_string_list("interfaces", {},
                         "IPv4 addresses of network interfaces to use besides 127.0.0.1 (empty: this host only)")
        .add_string_list("peers", {}, "IPv4 addresses of other hosts whose participants discovery announces to")
        .add_bool("multicast", false,
                  "discovery multicast (ROS 2's group) on 127.0.0.1 and the interfaces, besides the unicast "
                  "announcements")
        .add_int("discovery_range", dds::kMaxParticipantsPerHost, "",
                 "participants per host and domain announced to (their well-known ports)", 1,
                 dds::kMaxParticipantsPerHost)
        .add_int("max_goals", 64, "", "mission requests with more goals are rejected", 1, 10000)
        .add_string_list("command_sources", {},
                         "sources whose operator commands and mission requests are obeyed (empty: none)")
        .add_double("max_command_age", 2.0, "s", "inbound commands sent longer ago than this are stale", 0.01, 3600)
        .add_string("participant", "onestack", "DDS participant name")
        .add_string("security", "",
                    "a bundle of tools/dds-security (relative to the pipeline file): DDS Security; empty: none")
        .add_string("identity", "",
                    "with security: the identity (<security>/<identity>.pem, .key); empty: the bundle's folder name")
        .add_string("vehicle", "",
                    "vehicle file: its LiDAR mounts go out on rt/tf_static (base_link -> lidar_<i>); empty: none");
    return s;
  }

  ~DdsBridge() override {
    stop_thread();
    // Entities first: no listener runs on an inbound topic once its reader is gone.
    dds::delete_participant(participant_);
    inbound_.clear();
    outbound_.clear();
  }

  void configure(rt::Context& ctx) override {
    ctx_ = &ctx;
    const auto& p = ctx.params();
    const auto out = p.get<std::vector<std::string>>("outbound");
    const auto in = p.get<std::vector<std::string>>("inbound");
    if (out.empty() && in.empty()) throw std::runtime_error("nothing to bridge: 'outbound' and 'inbound' are empty");
    std::vector<BridgedTopic> out_specs, in_specs;
    for (std::size_t i = 0; i < out.size(); ++i) out_specs.push_back(parse_bridged_topic(out[i], "outbound", i));
    for (std::size_t i = 0; i < in.size(); ++i) in_specs.push_back(parse_bridged_topic(in[i], "inbound", i));

    dds::ParticipantOptions po;
    po.domain = static_cast<int>(p.get_int("domain"));
    if (po.domain < 0) po.domain = dds::domain_from_environment();
    po.name = p.get_string("participant");
    po.transport.shared_memory = p.get_bool("shared_memory");
    po.transport.interfaces = p.get<std::vector<std::string>>("interfaces");
    po.transport.peers = p.get<std::vector<std::string>>("peers");
    po.transport.multicast = p.get_bool("multicast");
    po.transport.participant_range = static_cast<int>(p.get_int("discovery_range"));
    if (const std::string dir = p.get_string("security"); !dir.empty())
      po.security = {ctx.resolve_path(dir), p.get_string("identity")};
    if (!po.transport.interfaces.empty() && po.transport.peers.empty() && !po.transport.multicast)
      ctx.log().warn("interfaces are named but neither peers nor multicast: no participant on another host is "
                     "announced to (name them in peers, or set multicast: true)");
    participant_ = dds::create_participant(po);
    dds_ = std::make_unique<DdsSide>(participant_);

    const auto qdepth = static_cast<std::size_t>(p.get_int("queue_depth"));
    for (const auto& spec : out_specs) outbound_.push_back(make_outbound(ctx, spec, qdepth));
    dds::InboundLimits limits;
    limits.max_goals = static_cast<std::size_t>(p.get_int("max_goals"));
    const auto inbox = static_cast<std::size_t>(p.get_int("inbox_depth"));
    if (!in_specs.empty()) {
      BridgedTopic status;
      status.topic = "operator/status";
      status.dds_name = "rt/operator/status";
      // Transient-local: a sender's reader that matched the bridge before the bridge matched
      // it still gets the decision on its command.
      status.transient_local = true;
      status.depth = 32;
      status_out_ = std::make_unique<StatusOut>(
          dds_->writer(status.dds_name, new onestack_msgs::msg::dds_::CommandStatus_PubSubType(), status));
      sources_ = p.get<std::vector<std::string>>("command_sources");
      for (std::size_t i = 0; i < sources_.size(); ++i)
        if (sources_[i].empty() || sources_[i].size() > limits.max_string)
          throw std::invalid_argument("command_sources[" + std::to_string(i) + "]: a source is 1.." +
                                      std::to_string(limits.max_string) + " bytes");
      if (sources_.empty())
        ctx.log().warn("command_sources is empty: every inbound command and mission request will be refused");
    }
    for (const auto& spec : in_specs)
      inbound_.push_back(make_inbound(ctx, spec, limits, inbox, CommandAuthority(sources_, p.get_double("max_command_age"))));
    if (const std::string v = p.get_string("vehicle"); !v.empty()) {
      // The frames of the clouds (lidar_<i>, the i-th LiDAR of the vehicle file) on the
      // vehicle, latched for late joiners as tf2's static broadcaster does.
      const auto vehicle = vehicles::VehicleDescription::load(ctx.resolve_path(v));
      const auto lidars = vehicle.lidars();
      for (std::size_t i = 0; i < lidars.size(); ++i) {
        const auto& m = *lidars[i];
        mounts_.push_back({"lidar_" + std::to_string(i), m.x, m.y, m.z, m.roll, m.pitch, m.yaw});
      }
      BridgedTopic latched;
      latched.topic = "tf_static";
      latched.dds_name = "rt/tf_static";
      latched.reliable = latched.transient_local = true;
      latched.depth = 1;
      tf_static_ = dds_->writer(latched.dds_name, new tf2_msgs::msg::dds_::TFMessage_PubSubType(), latched);
    }
    ctx.set_default_trigger(rt::Trigger::periodic(p.get_double("rate_hz")));
    ctx.log().info("DDS bridge on domain {} ({}{}): {} out, {} in", po.domain,
                   po.transport.interfaces.empty() && po.transport.peers.empty() ? "this host only"
                                                                                  : "with network interfaces or peers",
                   std::string(po.transport.multicast ? ", multicast discovery" : ", no multicast") +
                       (po.security.dir.empty() ? ", no DDS Security" : ", DDS Security from " + po.security.dir),
                   outbound_.size(),
                   inbound_.size());
  }

  void start() override {
    if (tf_static_) {
      auto sample = dds::to_tf_static(mounts_, ctx_->now());
      if (!tf_static_->write(&sample)) ctx_->log().warn("rt/tf_static: the write failed");
    }
    running_ = true;
    thread_ = std::thread([this] { run(); });
  }

  void step() override {
    for (auto& o : outbound_) o->poll();
    {
      std::lock_guard l(wake_m_);
      pending_ = true;
    }
    wake_.notify_one();
    const rt::Time now = ctx_->now();
    for (auto& i : inbound_) i->publish_pending(now);
    // The status (strings, DDS match queries) at 10 Hz, not on every step.
    if (now - last_report_ >= kReportPeriod) report(now);
  }

  void stop() override {
    stop_thread();
    report(ctx_->now());  // final counts
  }

 private:
  std::unique_ptr<Outbound> make_outbound(rt::Context& ctx, const BridgedTopic& spec, std::size_t depth) {
    const auto* table = topics::find_topic(spec.topic);
    if (!table)
      throw std::invalid_argument("outbound '" + spec.topic + "': not a topic of the topic table (interfaces/topics.hpp)");
    if (!table->bridged)
      throw std::invalid_argument("outbound '" + spec.topic + "': the topic table does not export " +
                                  std::string(table->type) + " over DDS (no DDS type for it)");
    std::unique_ptr<Outbound> out;
    const bool known = dds::with_edge_message(table->type, [&]<class Msg>() {
      auto o = std::make_unique<OutboundTopic<Msg>>(ctx, spec, depth);
      dds::for_each_edge_form<Msg>(spec.dds_name, [&]<class PubSub>(const std::string& name, auto convert) {
        o->template add_output<PubSub>(*dds_, name, convert);
      });
      out = std::move(o);
    });
    if (!known)
      throw std::invalid_argument("outbound '" + spec.topic + "': no DDS mapping for " + std::string(table->type) +
                                  " (see plugins/bridge/dds/README.md)");
    return out;
  }

  std::unique_ptr<Inbound> make_inbound(rt::Context& ctx, const BridgedTopic& spec, dds::InboundLimits limits,
                                        std::size_t inbox, CommandAuthority authority) {
    const auto* table = topics::find_topic(spec.topic);
    const std::string_view type = table ? table->type : std::string_view{};
    if (type == msgs::MissionRequest::kTypeName)
      return std::make_unique<InboundTopic<dds::ros::MissionRequest, onestack_msgs::msg::dds_::MissionRequest_PubSubType,
                                           msgs::MissionRequest>>(ctx, *dds_, spec, limits,
                                                                  &dds::precheck_mission_request, inbox,
                                                                  std::move(authority), status_out_.get());
    if (type == msgs::OperatorCommand::kTypeName)
      return std::make_unique<InboundTopic<dds::ros::OperatorCommand,
                                           onestack_msgs::msg::dds_::OperatorCommand_PubSubType, msgs::OperatorCommand>>(
          ctx, *dds_, spec, limits, nullptr, inbox, std::move(authority), status_out_.get());
    throw std::invalid_argument("inbound '" + spec.topic +
                                "': only mission/request and operator/command are taken in from DDS");
  }

  void run() {
    while (true) {
      {
        std::unique_lock l(wake_m_);
        wake_.wait_for(l, std::chrono::milliseconds(100), [this] { return pending_ || !running_; });
        if (!running_) break;
        pending_ = false;
      }
      bool any = true;
      while (any && running_) {
        any = false;
        for (auto& o : outbound_) any |= o->flush_one();
      }
      if (status_out_) status_out_->flush();
    }
  }

  void stop_thread() {
    {
      std::lock_guard l(wake_m_);
      running_ = false;
    }
    wake_.notify_all();
    if (thread_.joinable()) thread_.join();
  }

  void report(rt::Time now) {
    last_report_ = now;
    std::vector<rt::KeyValue> values;
    std::uint64_t dropped = 0, failed = 0, rejected = 0;
    for (const auto& o : outbound_) {
      const auto& c = o->counters;
      values.push_back({o->spec().dds_name, "written " + std::to_string(c.written.load()) + ", dropped " +
                                               std::to_string(o->dropped()) + ", failed " +
                                               std::to_string(c.failed.load()) + ", readers " +
                                               std::to_string(o->matched())});
      dropped += o->dropped(), failed += c.failed.load();
    }
    std::string last;
    for (const auto& i : inbound_) {
      const std::uint64_t bad = i->rejected.load() + i->decode_failures.count();
      values.push_back({i->spec().dds_name, "accepted " + std::to_string(i->accepted.load()) + ", rejected " +
                                               std::to_string(bad) + ", overflow " +
                                               std::to_string(i->overflow.load())});
      if (bad > 0) {
        std::string why = i->last_reason();
        if (why.empty() || i->decode_failures.count() > 0) {
          const std::string dec = i->decode_failures.last();
          if (!dec.empty()) why = why.empty() ? dec : why + "; " + dec;
        }
        values.push_back({i->spec().dds_name + " last_rejection", why});
        last = i->spec().dds_name + ": " + why;
      }
      rejected += bad;
    }
    values.push_back({"rejected_total", std::to_string(rejected)});
    values.push_back({"dropped_total", std::to_string(dropped)});
    if (rejected > last_rejected_) {
      last_rejected_ = rejected;
      warn_until_ = now + std::chrono::seconds(5);
    }
    if (now < warn_until_) ctx_->status().warn("rejected inbound samples (" + last + ")", std::move(values));
    else if (failed > 0) ctx_->status().warn("DDS writes failed", std::move(values));
    else ctx_->status().report(rt::Level::kOk, "bridging", std::move(values));
  }

  rt::Context* ctx_ = nullptr;
  fdds::DomainParticipant* participant_ = nullptr;
  std::unique_ptr<DdsSide> dds_;
  std::vector<dds::FrameMount> mounts_;
  fdds::DataWriter* tf_static_ = nullptr;  // with `vehicle`: written once at start
  std::unique_ptr<StatusOut> status_out_;   // with inbound topics: rt/operator/status
  std::vector<std::string> sources_;
  std::vector<std::unique_ptr<Outbound>> outbound_;
  std::vector<std::unique_ptr<Inbound>> inbound_;
  std::thread thread_;
  std::mutex wake_m_;
  std::condition_variable wake_;
  bool pending_ = false;
  std::atomic<bool> running_{false};
  std::uint64_t last_rejected_ = 0;
  rt::Time warn_until_{0};
  static constexpr rt::Duration kReportPeriod = std::chrono::milliseconds(100);
  rt::Time last_report_{-kReportPeriod};  // clocks start at 0 or later: the first step reports
};

}  // namespace onestack::plugins::dds_bridge

ONESTACK_PLUGIN("dds_bridge", ONESTACK_COMPONENT(onestack::plugins::dds_bridge::DdsBridge, "dds_bridge", "generic",
                                                  "exports topics over Fast DDS (ROS 2 names and layouts) and takes in "
                                                  "mission requests and operator commands"))
