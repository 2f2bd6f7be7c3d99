// The replay source (docs/recording.md): publishes recorded topics of an MCAP file at their
// recorded publication times. `onestack replay` puts one in the place of each component
// whose outputs are fed from the recording, with that component's name and trigger, so the
// deterministic scheduler orders every step as in the recorded run.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <deque>
#include <limits>
#include <map>
#include <memory>
#include <sstream>
#include <type_traits>

#include "onestack/dds/convert.hpp"
#include "onestack/dds/edge.hpp"
#include "onestack/dds/schema.hpp"
#include "onestack/mcap/reader.hpp"
#include "onestack/runtime/numbers.hpp"
#include "onestack/runtime/plugin.hpp"
#include "onestack/topics.hpp"

namespace onestack::plugins::mcap_recorder {
namespace rt = onestack::runtime;

namespace {

// The DDS form a topic of this type is replayed from (the lossless one of its forms).
template <class Msg>
struct ReplayForm;
template <>
struct ReplayForm<msgs::PointCloud> {
  using Sample = dds::ros::PointCloud2;
  static constexpr const char* kType = "sensor_msgs/msg/PointCloud2";
};
template <>
struct ReplayForm<msgs::Pose> {
  using Sample = dds::ros::Odometry;
  static constexpr const char* kType = "nav_msgs/msg/Odometry";
};
template <>
struct ReplayForm<msgs::VehicleState> {
  using Sample = dds::ros::VehicleState;
  static constexpr const char* kType = "onestack_msgs/msg/VehicleState";
};
template <>
struct ReplayForm<msgs::MissionRequest> {
  using Sample = dds::ros::MissionRequest;
  static constexpr const char* kType = "onestack_msgs/msg/MissionRequest";
};
template <>
struct ReplayForm<msgs::OperatorCommand> {
  using Sample = dds::ros::OperatorCommand;
  static constexpr const char* kType = "onestack_msgs/msg/OperatorCommand";
};

// A type replays when it has a ReplayForm.
template <class Msg, class = void>
struct Replays : std::false_type {};
template <class Msg>
struct Replays<Msg, std::void_t<typename ReplayForm<Msg>::Sample>> : std::true_type {};

// Calls `f.template operator()<Msg>()` for the message type of a topic table type that
// replays; false for any other (the edge's type switch, dds::with_edge_message, filtered).
template <class F>
bool with_replay_message(std::string_view type, F&& f) {
  bool replays = false;
  dds::with_edge_message(type, [&]<class Msg>() {
    if constexpr (Replays<Msg>::value) {
      f.template operator()<Msg>();
      replays = true;
    }
  });
  return replays;
}

std::vector<double> numbers(const std::string& text) {
  std::vector<double> v;
  std::istringstream in(text);
  std::string w;
  while (in >> w) {
    const auto d = rt::parse_double(w);
    if (!d) return {};
    v.push_back(*d);
  }
  return v;
}

struct Recorded {
  rt::Time at{0};
  std::vector<std::uint8_t> cdr;
};

class PlayedTopic {
 public:
  virtual ~PlayedTopic() = default;
  // Publishes every message recorded at or before `now` not yet published; throws on a
  // sample that does not decode (naming the topic and the time).
  virtual void play(rt::Time now) = 0;
  virtual std::size_t left() const = 0;
  virtual std::size_t played() const = 0;
};

template <class Msg>
class TypedPlayed final : public PlayedTopic {
 public:
  TypedPlayed(rt::Context& ctx, const std::string& topic, const mcap::ChannelInfo& channel, std::deque<Recorded> msgs)
      : topic_(topic), queue_(std::move(msgs)) {
    const auto* table = topics::find_topic(topic);
    rt::WriterOptions opts;
    opts.latched = table && table->latched;
    writer_ = ctx.writer<Msg>(topic, opts);
    const dds::TypeInfo* type = dds::find_type(ReplayForm<Msg>::kType);
    if (!type) throw std::logic_error(std::string("no registered type ") + ReplayForm<Msg>::kType);
    codec_ = std::make_unique<dds::CdrCodec>(*type);
    // What the DDS form does not carry, from the channel (written by mcap_recorder).
    if constexpr (std::is_same_v<Msg, msgs::Pose>) {
      if (auto it = channel.metadata.find("reference"); it != channel.metadata.end()) {
        const auto v = numbers(it->second);
        if (v.size() != 3) throw std::invalid_argument(topic + ": the channel's reference '" + it->second + "' is not 3 numbers");
        fixed_.reference = {v[0], v[1], v[2]};
      }
    } else if constexpr (std::is_same_v<Msg, msgs::PointCloud>) {
      if (auto it = channel.metadata.find("sensor_pose"); it != channel.metadata.end()) {
        const auto v = numbers(it->second);
        if (v.size() != 7) throw std::invalid_argument(topic + ": the channel's sensor_pose '" + it->second + "' is not 7 numbers");
        fixed_.sensor_pose.position = {v[0], v[1], v[2]};
        fixed_.sensor_pose.orientation.x = v[3];
        fixed_.sensor_pose.orientation.y = v[4];
        fixed_.sensor_pose.orientation.z = v[5];
        fixed_.sensor_pose.orientation.w = v[6];
      }
    }
  }

  void play(rt::Time now) override {
    while (!queue_.empty() && queue_.front().at <= now) {
      Recorded r = std::move(queue_.front());
      queue_.pop_front();
      typename ReplayForm<Msg>::Sample sample;
      if (!codec_->decode(r.cdr.data(), r.cdr.size(), &sample))
        throw std::runtime_error(topic_ + " at " + std::to_string(rt::to_seconds(r.at)) + " s: " + codec_->reason());
      Msg m = fixed_;
      const std::string why = dds::from_dds(sample, m);
      if (!why.empty()) throw std::runtime_error(topic_ + " at " + std::to_string(rt::to_seconds(r.at)) + " s: " + why);
      writer_.publish(std::move(m));
      ++played_;
    }
  }
  std::size_t left() const override { return queue_.size(); }
  std::size_t played() const override { return played_; }

 private:
  std::string topic_;
  std::deque<Recorded> queue_;
  rt::Writer<Msg> writer_;
  std::unique_ptr<dds::CdrCodec> codec_;
  Msg fixed_{};
  std::size_t played_ = 0;
};

}  // namespace

class McapPlayer final : public rt::Component {
 public:
  static rt::ParamSchema schema() {
    rt::ParamSchema s;
    s.add_string("file", "", "the recording (mcap_recorder's), relative to the pipeline file")
        .add_string_list("topics", {}, "in-process topics published from it at their recorded publication times")
        .add_double("rate_hz", 100, "Hz", "step rate when the pipeline file names no trigger", 1, 100000);
    return s;
  }

  void configure(rt::Context& ctx) override {
    ctx_ = &ctx;
    const auto& p = ctx.params();
    const std::string file = ctx.resolve_path(p.get_string("file"));
    if (p.get_string("file").empty()) throw std::invalid_argument("file: no recording given");
    const auto wanted = p.get<std::vector<std::string>>("topics");
    if (wanted.empty()) throw std::invalid_argument("topics: nothing to play");
    mcap::Reader reader(file);
    // The replay form's channel of each wanted topic, then its messages in file order.
    std::map<std::string, std::string> form;  // topic -> ros type it is played from
    for (const auto& t : wanted) {
      if (std::count(wanted.begin(), wanted.end(), t) > 1) throw std::invalid_argument("topics: '" + t + "' is named twice");
      const auto* table = topics::find_topic(t);
      if (!table) throw std::invalid_argument("topics: '" + t + "' is not a topic of the topic table");
      if (!with_replay_message(table->type, [&]<class Msg>() { form[t] = ReplayForm<Msg>::kType; }))
        throw std::invalid_argument("topics: '" + t + "' (" + std::string(table->type) +
                                    ") cannot be replayed (no conversion back from its DDS form; docs/recording.md)");
    }
    std::map<std::string, std::deque<Recorded>> messages;
    std::map<std::string, mcap::ChannelInfo> channel_of;
    const auto result = reader.scan([&](const mcap::MessageView& m) {
      const auto it = m.channel->metadata.find("onestack_topic");
      if (it == m.channel->metadata.end()) return;
      const auto f = form.find(it->second);
      if (f == form.end()) return;
      const auto s = reader.schemas().find(m.channel->schema_id);
      if (s == reader.schemas().end() || s->second.name != f->second) return;
      if (!channel_of.count(it->second) && s->second.data != dds::ros2msg_schema(f->second))
        ctx.log().warn("{}: the file's {} schema differs from this build's; decoding with this build's", it->second,
                       f->second);
      channel_of.emplace(it->second, *m.channel);
      messages[it->second].push_back({rt::Time(static_cast<std::int64_t>(m.log_time)), {m.data.begin(), m.data.end()}});
    });
    if (!result.complete) ctx.log().warn("{}: {}; replaying what was read", file, result.stopped);
    for (const auto& t : wanted) {
      if (!channel_of.count(t))
        throw std::invalid_argument("topics: '" + t + "' has no " + form[t] + " channel in " + file +
                                    " (recorded by mcap_recorder?)");
      with_replay_message(topics::find_topic(t)->type, [&]<class Msg>() {
        played_.push_back(std::make_unique<TypedPlayed<Msg>>(ctx, t, channel_of.at(t), std::move(messages[t])));
      });
    }
    ctx.set_default_trigger(rt::Trigger::periodic(p.get_double("rate_hz")));
  }

  void step() override {
    const rt::Time now = ctx_->now();
    std::size_t played = 0, left = 0;
    for (auto& t : played_) {
      t->play(now);
      played += t->played(), left += t->left();
    }
    if (now - last_report_ >= std::chrono::milliseconds(100)) {
      last_report_ = now;
      ctx_->status().report(rt::Level::kOk, left > 0 ? "replaying" : "replayed",
                            {{"played", std::to_string(played)}, {"left", std::to_string(left)}});
    }
  }

 private:
  rt::Context* ctx_ = nullptr;
  std::vector<std::unique_ptr<PlayedTopic>> played_;
  rt::Time last_report_{std::numeric_limits<std::int64_t>::min() / 2};
};

rt::ComponentFactory player_factory() {
  return ONESTACK_COMPONENT(McapPlayer, "mcap_player", "generic",
                            "publishes recorded topics of an MCAP file at their recorded times (onestack replay)");
}

}  // namespace onestack::plugins::mcap_recorder
