#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>

#include "onestack/dds/guarded_type.hpp"

namespace onestack::dds {

std::string precheck_mission_request(const eprosima::fastrtps::rtps::SerializedPayload_t& payload) {
  if (payload.length < 4) return "payload shorter than its encapsulation header";
  eprosima::fastcdr::FastBuffer buffer(reinterpret_cast<char*>(payload.data), payload.length);
  eprosima::fastcdr::Cdr cdr(buffer, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN, eprosima::fastcdr::Cdr::DDS_CDR);
  try {
    cdr.read_encapsulation();
    std::int32_t sec = 0;
    std::uint32_t nanosec = 0, goals = 0;
    std::string frame, mission_id;
    std::uint8_t kind = 0;
    cdr >> sec >> nanosec >> frame >> mission_id >> kind >> goals;
    // A Waypoint takes at least 33 bytes (x, y, heading, has_heading, lanelet_id).
    const std::size_t left = payload.length - cdr.getSerializedDataLength();
    if (static_cast<std::uint64_t>(goals) * 33 > left)
      return "goals claims " + std::to_string(goals) + " entries but only " + std::to_string(left) +
             " bytes follow";
  } catch (const std::exception& e) {
    return std::string("truncated or malformed CDR: ") + e.what();
  }
  return "";
}

}  // namespace onestack::dds
