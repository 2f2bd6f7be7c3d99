#pragma once
// The bytes and schemas of the DDS edge's samples outside DDS: recordings (MCAP's ros2
// profile: message encoding "cdr", schema encoding "ros2msg").
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <fastdds/rtps/common/SerializedPayload.h>

#include "onestack/dds/types.hpp"

namespace onestack::dds {

// The ros2msg schema of a registered type ("geometry_msgs/msg/PoseStamped"): its .msg text
// (interfaces/dds/msg), then every type it uses, once each in order of first use, after a
// line of 80 '=' and "MSG: pkg/Type", as rosbag2's MCAP storage writes them.
// Throws std::invalid_argument naming the type when it or a type it uses has no .msg text.
std::string ros2msg_schema(std::string_view ros_name);

// One type's samples to and from CDR with the 4-byte encapsulation header, byte for byte
// what a DataWriter of the type sends. Reuses its buffer; one thread at a time.
class CdrCodec {
 public:
  explicit CdrCodec(const TypeInfo& type);
  ~CdrCodec();
  CdrCodec(const CdrCodec&) = delete;
  CdrCodec& operator=(const CdrCodec&) = delete;
  const TypeInfo& type() const { return type_; }
  // `sample` is the type's generated C++ object (ros::PoseStamped, ...). False on failure.
  bool encode(const void* sample, std::vector<std::uint8_t>& out);
  // Into a sample made by new_sample(); false (with reason()) for bytes that do not decode.
  bool decode(const std::uint8_t* data, std::size_t size, void* sample);
  void* new_sample();
  void delete_sample(void* sample);
  std::string reason() const { return reason_; }

 private:
  const TypeInfo& type_;
  std::unique_ptr<eprosima::fastdds::dds::TopicDataType> pubsub_;
  eprosima::fastrtps::rtps::SerializedPayload_t payload_;
  std::string reason_;
};

}  // namespace onestack::dds
