#pragma once
// A TopicDataType for samples from outside the process: decoding never throws out of it,
// a malformed payload is refused with a counted reason, and a precheck may bound sequence
// lengths before the generated code allocates for them.
#include <atomic>
#include <cstdint>
#include <mutex>
#include <string>

#include <fastdds/rtps/common/SerializedPayload.h>

namespace onestack::dds {

class DecodeFailures {
 public:
  void note(std::string why) {
    std::lock_guard l(m_);
    ++count_;
    last_ = std::move(why);
  }
  std::uint64_t count() const {
    std::lock_guard l(m_);
    return count_;
  }
  std::string last() const {
    std::lock_guard l(m_);
    return last_;
  }

 private:
  mutable std::mutex m_;
  std::uint64_t count_ = 0;
  std::string last_;
};

using Precheck = std::string (*)(const eprosima::fastrtps::rtps::SerializedPayload_t& payload);

template <class Base>
class GuardedType final : public Base {
 public:
  GuardedType(DecodeFailures* failures, Precheck precheck = nullptr) : failures_(failures), precheck_(precheck) {}
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    try {
      if (precheck_) {
        std::string why = precheck_(*payload);
        if (!why.empty()) return refuse(std::move(why));
      }
      if (Base::deserialize(payload, data)) return true;
      return refuse("truncated or malformed CDR (" + std::to_string(payload->length) + " bytes)");
    } catch (const std::exception& e) {
      return refuse(std::string("undecodable CDR: ") + e.what());
    } catch (...) {
      return refuse("undecodable CDR");
    }
  }

 private:
  bool refuse(std::string why) {
    if (failures_) failures_->note(std::move(why));
    return false;
  }
  DecodeFailures* failures_;
  Precheck precheck_;
};

// onestack_msgs/MissionRequest: the goals sequence must fit the payload it claims.
std::string precheck_mission_request(const eprosima::fastrtps::rtps::SerializedPayload_t& payload);

}  // namespace onestack::dds
