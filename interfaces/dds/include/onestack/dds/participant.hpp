#pragma once
// Fast DDS participants confined to this host unless told otherwise: shared memory plus
// UDPv4 on 127.0.0.1; discovery by unicast announcements to every participant port of
// 127.0.0.1 (participant_range of them), no multicast socket or locator at all. Naming
// network interfaces (their IPv4 addresses) adds them to the UDP whitelist; `peers` adds
// other hosts to announce to; `multicast` adds ROS 2's discovery group on the whitelisted
// interfaces (127.0.0.1 included).
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

namespace eprosima::fastdds::dds {
class DomainParticipant;
class DomainParticipantListener;
class Topic;
class TopicDataType;
}

namespace onestack::dds {

// Participants per host and domain the well-known ports leave room for (RTPS port mapping:
// 7400 + 250 * domain + 10 + 2 * participant id stays below the next domain's ports); on
// the highest domains fewer, as the ports end at 65535 (participants_per_host).
inline constexpr int kMaxParticipantsPerHost = 120;
inline constexpr const char* kDiscoveryMulticastGroup = "239.255.0.1";
inline constexpr std::uint32_t kDiscoveryPortBase = 7400, kDiscoveryDomainGain = 250;

struct TransportOptions {
  bool shared_memory = true;
  std::vector<std::string> interfaces;  // IPv4 addresses besides 127.0.0.1; empty = host-local only
  std::vector<std::string> peers;       // IPv4 addresses of other hosts announced to
  bool multicast = false;               // discovery multicast on the whitelisted interfaces
  int participant_range = kMaxParticipantsPerHost;  // participant ports announced to per address
};

// DDS Security (Fast DDS's builtin PKI-DH, Access-Permissions, AES-GCM-GMAC) from one of
// the bundles tools/dds-security makes: <dir>/ca.pem, governance.p7s, permissions.p7s and
// the identity's <dir>/<identity>.pem and .key. Empty dir: no security.
struct SecurityOptions {
  std::string dir;
  std::string identity;  // empty: the folder's name (tools/dds-security names bundles so)
};

struct ParticipantOptions {
  int domain = 0;
  std::string name = "onestack";
  TransportOptions transport;
  SecurityOptions security;
  // Discovery callbacks from the very first announcement on (optional, not owned).
  eprosima::fastdds::dds::DomainParticipantListener* listener = nullptr;
};

// Participant ids whose discovery port exists on `domain`: 120, down to 63 on domain 232.
int participants_per_host(int domain);

// The participant, or throws runtime::Error naming the domain and the reason.
eprosima::fastdds::dds::DomainParticipant* create_participant(const ParticipantOptions& options);
// Deletes every entity of the participant, then the participant (null is fine).
void delete_participant(eprosima::fastdds::dds::DomainParticipant* participant);

// The topic `name` of `type`'s registered name: registers the type on first use (else
// drops `type`), reuses the topic when the participant already has it. Throws on failure,
// and std::invalid_argument for a name that is not a valid ROS 2 topic's (dds_name_problem).
eprosima::fastdds::dds::Topic* find_or_create_topic(eprosima::fastdds::dds::DomainParticipant* participant,
                                                    const std::string& name,
                                                    std::unique_ptr<eprosima::fastdds::dds::TopicDataType> type);

// Keep-last reader QoS with the given reliability, durability and depth.
eprosima::fastdds::dds::DataReaderQos reader_qos(bool reliable, bool transient_local, int depth);

// The DDS name of an in-process topic, as ROS 2 names the ROS topic: "rt/" + the name,
// a token that starts with a digit joined to the one before it by '_' (ROS names may not
// start a token with a digit): "sensors/lidar/0" -> "rt/sensors/lidar_0".
std::string ros_topic(std::string_view onestack_topic);
// Why `ros_name` (fully qualified, "/a/b") is not a valid ROS 2 topic name under the rmw
// rules (not empty, absolute, no trailing or repeated '/', only [A-Za-z0-9_/], no token
// starting with a digit, at most kMaxRosTopicLength characters); "" when it is valid.
std::string ros_name_problem(std::string_view ros_name);
inline constexpr std::size_t kMaxRosTopicLength = 255 - 8;  // rmw's limit (room for prefixes)
// The same for a DDS topic name: "rt/" followed by a valid ROS name without its '/'.
std::string dds_name_problem(std::string_view dds_name);
// The DDS name the edge gives an in-process topic (bridge and tools alike): ros_topic(),
// except the map, which goes out as its metadata on rt/map/info (ROS expects an
// OccupancyGrid on /map), and the diagnostics summary, on rt/diagnostics, where ROS's
// diagnostic_aggregator listens.
std::string edge_dds_name(std::string_view onestack_topic);
// The in-process topic of a DDS name, the inverse of edge_dds_name for the topic table's
// topics (rt/sensors/lidar_3 -> sensors/lidar/3); other rt/ names lose the prefix; "" when
// it does not start with "rt/".
std::string onestack_topic(std::string_view dds_topic);
// $ROS_DOMAIN_ID when set (throws if it is not a whole number in 0..232), else 0.
int domain_from_environment();
// Domain ids DDS allows with the default port mapping (0..232).
inline constexpr int kMaxDomain = 232;

}  // namespace onestack::dds
