#include "onestack/dds/encoded_topic.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <stdexcept>

#include "onestack/dds/edge.hpp"
#include "onestack/dds/participant.hpp"
#include "onestack/dds/schema.hpp"
#include "onestack/topics.hpp"

namespace onestack::dds {

namespace {

std::string exact(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

template <class Msg>
class TypedTopic final : public EncodedTopic {
 public:
  TypedTopic(runtime::Context& ctx, const std::string& name, std::size_t copy_depth, std::size_t held_depth) {
    topic_ = name;
    copies_ = std::is_trivially_copyable_v<Msg> && sizeof(Msg) <= kCopyLimit;
    reader_ = ctx.reader<Msg>(name, runtime::ReaderOptions::queue(copies_ ? copy_depth : held_depth).as_optional());
    for_each_edge_form<Msg>(edge_dds_name(name), [&]<class PubSub>(const std::string& dds_name, auto convert) {
      const TypeInfo* type = find_type(PubSub().getName());
      if (!type) throw std::logic_error("no registered DDS type " + std::string(PubSub().getName()));
      forms_.push_back({ros_channel(dds_name), type});
      codecs_.push_back(std::make_unique<CdrCodec>(*type));
      encoders_.push_back([convert](const Msg& m, CdrCodec& codec, std::vector<std::uint8_t>& out) {
        auto sample = convert(m);
        return codec.encode(&sample, out);
      });
    });
  }
  runtime::Delivery<std::shared_ptr<const void>> take() override {
    auto d = reader_->take_delivery();
    runtime::Delivery<std::shared_ptr<const void>> out{d.msg, d.published, d.sequence};
    if constexpr (std::is_trivially_copyable_v<Msg> && sizeof(Msg) <= kCopyLimit)
      if (d.msg) out.msg = std::make_shared<const Msg>(*d.msg);  // the writer's slot goes back now
    return out;
  }
  std::uint64_t reader_dropped() const override { return reader_->dropped(); }
  std::string writer() const override { return reader_->topic().writer(); }
  bool encode(const void* msg, std::size_t i, std::vector<std::uint8_t>& out) override {
    return encoders_.at(i)(*static_cast<const Msg*>(msg), *codecs_.at(i), out);
  }
  std::map<std::string, std::string> metadata(const void* msg) const override {
    std::map<std::string, std::string> meta;
    const Msg& m = *static_cast<const Msg*>(msg);
    if constexpr (std::is_same_v<Msg, msgs::Pose>) {
      meta["reference"] = exact(m.reference.latitude) + " " + exact(m.reference.longitude) + " " + exact(m.reference.altitude);
    } else if constexpr (std::is_same_v<Msg, msgs::PointCloud>) {
      const auto& p = m.sensor_pose;
      meta["sensor_pose"] = exact(p.position.x) + " " + exact(p.position.y) + " " + exact(p.position.z) + " " +
                            exact(p.orientation.x) + " " + exact(p.orientation.y) + " " + exact(p.orientation.z) + " " +
                            exact(p.orientation.w);
    }
    (void)m;
    return meta;
  }
  bool static_transform(const void* msg, std::vector<std::uint8_t>& out) override {
    if constexpr (std::is_same_v<Msg, msgs::PointCloud>) {
      const auto& m = *static_cast<const msgs::PointCloud*>(msg);
      const auto& q = m.sensor_pose.orientation;
      FrameMount f;
      f.frame = "lidar_" + std::to_string(m.sensor_id);
      f.x = m.sensor_pose.position.x, f.y = m.sensor_pose.position.y, f.z = m.sensor_pose.position.z;
      // R = Rz(yaw) Ry(pitch) Rx(roll) from the quaternion.
      f.roll = std::atan2(2 * (q.w * q.x + q.y * q.z), 1 - 2 * (q.x * q.x + q.y * q.y));
      f.pitch = std::asin(std::clamp(2 * (q.w * q.y - q.z * q.x), -1.0, 1.0));
      f.yaw = std::atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z));
      auto sample = to_tf_static({f}, m.stamp);
      if (!tf_codec_) tf_codec_ = std::make_unique<CdrCodec>(*find_type("tf2_msgs/msg/TFMessage"));
      return tf_codec_->encode(&sample, out);
    } else {
      (void)msg, (void)out;
      return false;
    }
  }

 private:
  runtime::Reader<Msg>* reader_ = nullptr;
  std::vector<std::unique_ptr<CdrCodec>> codecs_;
  std::unique_ptr<CdrCodec> tf_codec_;
  std::vector<std::function<bool(const Msg&, CdrCodec&, std::vector<std::uint8_t>&)>> encoders_;
};

}  // namespace

std::vector<std::string> expand_topics(const std::vector<std::string>& topics, std::int64_t lidar_count) {
  std::vector<std::string> out;
  for (const auto& t : topics) {
    if (t == std::string(topics::kLidarPrefix) + "*")
      for (std::int64_t i = 0; i < lidar_count; ++i) out.push_back(topics::kLidarPrefix + std::to_string(i));
    else out.push_back(t);
  }
  for (const auto& t : out)
    if (std::count(out.begin(), out.end(), t) > 1) throw std::invalid_argument("topics: '" + t + "' is named twice");
  return out;
}

std::string ros_channel(const std::string& dds_name) {
  return dds_name.rfind("rt/", 0) == 0 ? dds_name.substr(2) : dds_name;
}

std::unique_ptr<EncodedTopic> make_encoded_topic(runtime::Context& ctx, const std::string& topic, std::size_t copy_depth,
                                                 std::size_t held_depth) {
  const auto* table = topics::find_topic(topic);
  if (!table) throw std::invalid_argument("'" + topic + "' is not a topic of the topic table (interfaces/topics.hpp)");
  std::unique_ptr<EncodedTopic> out;
  const bool known = with_edge_message(table->type, [&]<class Msg>() {
    out = std::make_unique<TypedTopic<Msg>>(ctx, topic, copy_depth, held_depth);
  });
  if (!known || !table->bridged)
    throw std::invalid_argument("'" + topic + "' (" + std::string(table->type) + ") has no DDS form (docs/dds.md)");
  return out;
}

}  // namespace onestack::dds
