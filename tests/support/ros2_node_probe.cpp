// A stand-in for a ROS 2 node on this host confined to it, set up the way rmw_fastrtps sets
// up localhost-only mode (ROS_LOCALHOST_ONLY=1): the UDPv4 transport whitelisted to
// 127.0.0.1 and Fast DDS's default SIMPLE discovery (its multicast group, on loopback
// because of the whitelist). Without --shm it has no shared memory (a node with
// FASTDDS_BUILTIN_TRANSPORTS=UDPv4); --shm adds the shared-memory transport, as some
// rmw_fastrtps releases do in that mode.
//
//   onestack_ros2_node_probe DOMAIN COUNT TIMEOUT_S [--shm]
//
// Subscribes /localization/pose (geometry_msgs/msg/PoseStamped, reliable, volatile, as
// `ros2 topic echo` does) and exits 0 after COUNT samples, 1 on timeout, 2 on bad arguments.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <thread>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>

#include "onestack/dds/types.hpp"

namespace fdds = eprosima::fastdds::dds;

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: %s DOMAIN COUNT TIMEOUT_S [--shm]\n", argv[0]);
    return 2;
  }
  const int domain = std::atoi(argv[1]);
  const int count = std::atoi(argv[2]);
  const double timeout = std::atof(argv[3]);
  const bool shm = argc > 4 && std::strcmp(argv[4], "--shm") == 0;

  fdds::DomainParticipantQos qos;  // Fast DDS defaults: SIMPLE discovery, default locators
  qos.name("ros2_node_probe");
  qos.transport().use_builtin_transports = false;
  auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  udp->interfaceWhiteList.emplace_back("127.0.0.1");
  qos.transport().user_transports.push_back(udp);
  if (shm)
    qos.transport().user_transports.push_back(std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>());
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  auto* participant = factory->create_participant(domain, qos);
  if (!participant) return 2;
  fdds::TypeSupport type(new geometry_msgs::msg::dds_::PoseStamped_PubSubType());
  type.register_type(participant);
  auto* topic = participant->create_topic("rt/localization/pose", type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  auto* sub = participant->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  fdds::DataReaderQos rq = fdds::DATAREADER_QOS_DEFAULT;
  rq.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  rq.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
  auto* reader = sub->create_datareader(topic, rq);

  int got = 0;
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout);
  onestack::dds::ros::PoseStamped pose;
  fdds::SampleInfo info;
  while (got < count && std::chrono::steady_clock::now() < until) {
    if (reader->take_next_sample(&pose, &info) == ReturnCode_t::RETCODE_OK && info.valid_data) {
      ++got;
      std::printf("pose %s %.3f %.3f\n", pose.header().frame_id().c_str(), pose.pose().position().x(),
                  pose.pose().position().y());
      std::fflush(stdout);
    } else {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  participant->delete_contained_entities();
  factory->delete_participant(participant);
  return got >= count ? 0 : 1;
}
