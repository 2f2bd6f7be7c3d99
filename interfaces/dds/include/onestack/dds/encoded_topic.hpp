#pragma once
// An in-process topic read for the edge outside DDS: the trip recorder and the live view.
// Its reader (pipeline side) and its DDS forms (edge.hpp) as CDR channels (schema.hpp).
// docs/recording.md.
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "onestack/dds/types.hpp"
#include "onestack/runtime/component.hpp"

namespace onestack::dds {

// Fixed-size messages up to this size are copied when taken (one allocation), so they hold
// no slot of their writer's loan pool; larger ones and those with buffers are held, zero-copy.
inline constexpr std::size_t kCopyLimit = 64 * 1024;

class EncodedTopic {
 public:
  struct Form {
    std::string channel;  // the ROS 2 name of its DDS topic: "/localization/pose"
    const TypeInfo* type = nullptr;
  };
  virtual ~EncodedTopic() = default;
  const std::string& topic() const { return topic_; }
  const std::vector<Form>& forms() const { return forms_; }
  // take() hands out copies (small fixed-size messages), not the writer's own message.
  bool copies() const { return copies_; }

  // Pipeline side: the next message with its publication time, or an empty delivery.
  virtual runtime::Delivery<std::shared_ptr<const void>> take() = 0;
  virtual std::uint64_t reader_dropped() const = 0;
  // The component writing the topic ("" before the pipeline is built).
  virtual std::string writer() const = 0;
  // Any one thread at a time: form `i` of `msg` (the topic's message type) as CDR.
  virtual bool encode(const void* msg, std::size_t i, std::vector<std::uint8_t>& out) = 0;
  // What the forms do not carry, for replay: a pose's `reference`, a cloud's `sensor_pose`.
  virtual std::map<std::string, std::string> metadata(const void* msg) const = 0;
  // A cloud's mount as /tf_static (tf2_msgs/TFMessage base_link -> lidar_<i>) in CDR; false
  // for other types.
  virtual bool static_transform(const void* msg, std::vector<std::uint8_t>& out) = 0;

 protected:
  std::string topic_;
  std::vector<Form> forms_;
  bool copies_ = false;
};

// A topic list as the recorder and the live view take it: sensors/lidar/* stands for
// sensors/lidar/0 .. lidar_count-1. Throws std::invalid_argument "topics: '<t>' is named twice".
std::vector<std::string> expand_topics(const std::vector<std::string>& topics, std::int64_t lidar_count);

// The ROS 2 name of a DDS topic, as rosbag2 and Foxglove name channels: rt/a/b -> /a/b.
std::string ros_channel(const std::string& dds_name);

// Declares the reader (`copy_depth` deep for copied types, `held_depth` for held ones, whose
// queue holds writer slots too). Throws std::invalid_argument naming the topic when it is
// not in the topic table, not bridged, or has no DDS form.
std::unique_ptr<EncodedTopic> make_encoded_topic(runtime::Context& ctx, const std::string& topic, std::size_t copy_depth,
                                                 std::size_t held_depth);

}  // namespace onestack::dds
