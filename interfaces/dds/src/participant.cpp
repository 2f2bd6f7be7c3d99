#include "onestack/dds/participant.hpp"
#include "onestack/topics.hpp"

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

namespace onestack::dds {

namespace fdds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;

namespace {

bool parse_ipv4(const std::string& s, unsigned char out[4]) {
  unsigned a, b, c, d;
  char tail;
  if (std::sscanf(s.c_str(), "%u.%u.%u.%u%c", &a, &b, &c, &d, &tail) != 4) return false;
  if (a > 255 || b > 255 || c > 255 || d > 255) return false;
  out[0] = static_cast<unsigned char>(a), out[1] = static_cast<unsigned char>(b);
  out[2] = static_cast<unsigned char>(c), out[3] = static_cast<unsigned char>(d);
  return true;
}

// The builtin security plugins' properties, every file checked first so a missing one is
// named (Fast DDS itself only says that the participant could not be created).
void add_security(fdds::DomainParticipantQos& qos, const SecurityOptions& s) {
  namespace fs = std::filesystem;
  fs::path folder = fs::path(s.dir).lexically_normal();
  if (!folder.has_filename()) folder = folder.parent_path();  // "dir/"
  const std::string identity = s.identity.empty() ? folder.filename().string() : s.identity;
  if (identity.empty()) throw std::invalid_argument("DDS Security: no identity for " + s.dir);
  auto file = [&](const std::string& name) {
    const fs::path p = fs::absolute(fs::path(s.dir) / name);
    std::error_code ec;
    if (!fs::is_regular_file(p, ec))
      throw std::invalid_argument("DDS Security: " + p.string() + " is missing (make the files with tools/dds-security)");
    return "file://" + p.string();
  };
  auto& props = qos.properties().properties();
  props.emplace_back("dds.sec.auth.plugin", "builtin.PKI-DH");
  props.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_ca", file("ca.pem"));
  props.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_certificate", file(identity + ".pem"));
  props.emplace_back("dds.sec.auth.builtin.PKI-DH.private_key", file(identity + ".key"));
  props.emplace_back("dds.sec.access.plugin", "builtin.Access-Permissions");
  props.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions_ca", file("ca.pem"));
  props.emplace_back("dds.sec.access.builtin.Access-Permissions.governance", file("governance.p7s"));
  props.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions", file("permissions.p7s"));
  props.emplace_back("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}

}  // namespace

int participants_per_host(int domain) {
  // Participant id i listens on 7400 + 250 d + 10 + 2 i (and + 11 for user data).
  const int first = static_cast<int>(kDiscoveryPortBase + kDiscoveryDomainGain * domain) + 11;
  return std::clamp((65535 - first) / 2 + 1, 0, kMaxParticipantsPerHost);
}

fdds::DomainParticipant* create_participant(const ParticipantOptions& options) {
  if (options.domain < 0 || options.domain > kMaxDomain)
    throw std::invalid_argument("DDS domain " + std::to_string(options.domain) + " is outside 0.." +
                                std::to_string(kMaxDomain));
  const auto& t = options.transport;
  if (t.participant_range < 1 || t.participant_range > kMaxParticipantsPerHost)
    throw std::invalid_argument("DDS discovery range " + std::to_string(t.participant_range) + " is outside 1.." +
                                std::to_string(kMaxParticipantsPerHost) + " participants per host");
  auto require_unicast = [](const std::vector<std::string>& ips, const char* what) {
    unsigned char bytes[4];
    for (const auto& ip : ips)
      if (!parse_ipv4(ip, bytes) || bytes[0] == 0 || bytes[0] >= 224)
        throw std::invalid_argument(std::string("DDS ") + what + " '" + ip + "' is not a unicast IPv4 address (a.b.c.d)");
  };
  require_unicast(t.interfaces, "interface");
  require_unicast(t.peers, "peer");
  if (!t.peers.empty() && t.interfaces.empty())
    throw std::invalid_argument("DDS peers need a network interface to reach them: name this host's address in "
                                "interfaces (with 127.0.0.1 alone nothing leaves the host)");

  fdds::DomainParticipantQos qos;
  qos.name(options.name);
  qos.transport().use_builtin_transports = false;
  if (t.shared_memory)
    qos.transport().user_transports.push_back(std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>());
  auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  // Every initial peer address without a port stands for this many participant ports, as
  // many as the domain's port range holds.
  const int range = std::min(t.participant_range, participants_per_host(options.domain));
  udp->maxInitialPeersRange = static_cast<std::uint32_t>(range);
  udp->interfaceWhiteList.push_back("127.0.0.1");
  for (const auto& ip : t.interfaces) udp->interfaceWhiteList.push_back(ip);
  qos.transport().user_transports.push_back(udp);

  // Discovery. The metatraffic locators are given explicitly (port 0: the participant's
  // well-known port), so Fast DDS creates no default multicast receiver: with multicast off
  // there is no socket on the multicast port and none is announced. Announcements go by
  // unicast to every participant port of 127.0.0.1 and of each peer.
  auto& builtin = qos.wire_protocol().builtin;
  builtin.metatrafficUnicastLocatorList.clear();
  builtin.metatrafficMulticastLocatorList.clear();
  builtin.initialPeersList.clear();
  auto udp_locator = [](const std::string& ip) {
    rtps::Locator_t l;
    l.kind = LOCATOR_KIND_UDPv4;
    rtps::IPLocator::setIPv4(l, ip);
    l.port = 0;
    return l;
  };
  builtin.metatrafficUnicastLocatorList.push_back(udp_locator("127.0.0.1"));
  for (const auto& ip : t.interfaces) builtin.metatrafficUnicastLocatorList.push_back(udp_locator(ip));
  builtin.initialPeersList.push_back(udp_locator("127.0.0.1"));
  for (const auto& ip : t.peers) builtin.initialPeersList.push_back(udp_locator(ip));
  builtin.avoid_builtin_multicast = true;
  // A process's participant ids start at 0; on a taken port Fast DDS tries the next one, as
  // often as this says (its default, 100, would stop short of the range).
  builtin.mutation_tries = static_cast<std::uint32_t>(range);
  if (t.multicast) {
    // ROS 2's discovery group on the whitelisted interfaces (127.0.0.1 and `interfaces`).
    auto group = udp_locator(kDiscoveryMulticastGroup);
    group.port = kDiscoveryPortBase + kDiscoveryDomainGain * static_cast<std::uint32_t>(options.domain);
    builtin.metatrafficMulticastLocatorList.push_back(group);
    builtin.initialPeersList.push_back(group);
  }
  if (!options.security.dir.empty()) add_security(qos, options.security);
  auto* participant = fdds::DomainParticipantFactory::get_instance()->create_participant(
      options.domain, qos, options.listener,
      options.listener ? fdds::StatusMask::none() : fdds::StatusMask::all());
  if (!participant)
    throw std::runtime_error("cannot create a DDS participant on domain " + std::to_string(options.domain) +
                             (options.security.dir.empty()
                                  ? std::string()
                                  : " with DDS Security from " + options.security.dir +
                                        " (files not signed by its ca.pem, not yet or no longer valid?)"));
  return participant;
}

void delete_participant(fdds::DomainParticipant* participant) {
  if (!participant) return;
  participant->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant);
}

fdds::Topic* find_or_create_topic(fdds::DomainParticipant* participant, const std::string& name,
                                  std::unique_ptr<fdds::TopicDataType> type) {
  // Every topic of the edge is a ROS 2 topic: a name ROS tools could not subscribe to is refused here.
  if (const std::string why = dds_name_problem(name); !why.empty())
    throw std::invalid_argument("DDS topic '" + name + "' " + why);
  const std::string type_name = type->getName();
  if (!participant->find_type(type_name)) fdds::TypeSupport(type.release()).register_type(participant);
  if (auto* existing = participant->find_topic(name, eprosima::fastrtps::Duration_t(0, 0))) return existing;
  auto* t = participant->create_topic(name, type_name, fdds::TOPIC_QOS_DEFAULT);
  if (!t) throw std::runtime_error("cannot create DDS topic '" + name + "' of type " + type_name);
  return t;
}

fdds::DataReaderQos reader_qos(bool reliable, bool transient_local, int depth) {
  fdds::DataReaderQos q = fdds::DATAREADER_QOS_DEFAULT;
  q.reliability().kind = reliable ? fdds::RELIABLE_RELIABILITY_QOS : fdds::BEST_EFFORT_RELIABILITY_QOS;
  q.durability().kind = transient_local ? fdds::TRANSIENT_LOCAL_DURABILITY_QOS : fdds::VOLATILE_DURABILITY_QOS;
  q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  q.history().depth = depth;
  return q;
}

int domain_from_environment() {
  const char* env = std::getenv("ROS_DOMAIN_ID");
  if (!env || !*env) return 0;
  char* end = nullptr;
  const long v = std::strtol(env, &end, 10);
  if (*end != '\0' || v < 0 || v > kMaxDomain)
    throw std::invalid_argument(std::string("ROS_DOMAIN_ID='") + env + "' is not a domain id in 0.." +
                                std::to_string(kMaxDomain));
  return static_cast<int>(v);
}

std::string ros_topic(std::string_view onestack_topic) {
  std::string out = "rt/";
  for (std::size_t i = 0; i < onestack_topic.size(); ++i) {
    const char c = onestack_topic[i];
    const bool digit_token = c == '/' && i + 1 < onestack_topic.size() && std::isdigit(static_cast<unsigned char>(onestack_topic[i + 1]));
    out += digit_token && out.size() > 3 ? '_' : c;
  }
  return out;
}

std::string ros_name_problem(std::string_view n) {
  if (n.empty()) return "is empty";
  if (n.front() != '/') return "is not absolute (must start with '/')";
  if (n.back() == '/') return "ends with '/'";  // "/" itself too, as rmw says
  if (n.size() > kMaxRosTopicLength) return "is longer than " + std::to_string(kMaxRosTopicLength) + " characters";
  for (std::size_t i = 0; i < n.size(); ++i) {
    const auto c = static_cast<unsigned char>(n[i]);
    const bool alnum = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9');  // not the locale's
    if (!alnum && c != '_' && c != '/')
      return std::string("contains '") + n[i] + "' (only letters, digits, '_' and '/')";
    if (c == '/' && i + 1 < n.size() && n[i + 1] == '/') return "contains '//'";
    if (c == '/' && i + 1 < n.size() && n[i + 1] >= '0' && n[i + 1] <= '9')
      return "has a token that starts with a digit ('" + std::string(n.substr(i + 1, n.find('/', i + 1) - i - 1)) + "')";
  }
  return "";
}

std::string dds_name_problem(std::string_view d) {
  if (d.substr(0, 3) != "rt/") return "does not start with 'rt/' (the prefix of ROS 2 topics)";
  return ros_name_problem(std::string("/") + std::string(d.substr(3)));
}

std::string edge_dds_name(std::string_view onestack_topic) {
  if (onestack_topic == topics::kMap) return "rt/map/info";
  if (onestack_topic == topics::kDiagnostics) return "rt/diagnostics";
  return ros_topic(onestack_topic);
}

std::string onestack_topic(std::string_view dds_topic) {
  if (dds_topic.substr(0, 3) != "rt/") return "";
  for (const auto& t : topics::kTopicTable) {
    if (t.name.back() != '*') {
      if (edge_dds_name(t.name) == dds_topic) return std::string(t.name);
      continue;
    }
    // per-sensor topics: "<prefix>/<index>" went out as "<prefix>_<index>"
    const std::string_view prefix = t.name.substr(0, t.name.size() - 1);  // "sensors/lidar/"
    if (prefix.empty() || prefix.back() != '/') continue;
    const std::string head = ros_topic(prefix.substr(0, prefix.size() - 1)) + "_";
    if (dds_topic.substr(0, head.size()) != head) continue;
    const std::string_view index = dds_topic.substr(head.size());
    if (!index.empty() && index.find_first_not_of("0123456789") == std::string_view::npos)
      return std::string(prefix) + std::string(index);
  }
  return std::string(dds_topic.substr(3));
}

}  // namespace onestack::dds
