// Discovery of host-local participants: no multicast socket or locator unless asked for,
// and any number of participants (up to the port mapping's limit) meet in any order.
#include <catch2/catch.hpp>

#include <arpa/inet.h>
#include <dirent.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <fstream>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/rtps/participant/ParticipantDiscoveryInfo.h>

#include "onestack/dds/participant.hpp"


namespace fdds_t = eprosima::fastdds::dds;
namespace rtps_t = eprosima::fastrtps::rtps;

namespace discovery_test {

// A domain of its own per test process, so parallel test runs do not meet.
// Domains 20..59 (the DDS edge tests use 60..99; above 101 the ports reach into Linux's
// ephemeral range).
int test_domain(int offset) { return 20 + static_cast<int>((getpid() * 7 + offset) % 40); }

// UDP ports this process has sockets bound to (from /proc: its socket inodes in /proc/net/udp).
std::multiset<unsigned> own_udp_ports() {
  std::set<std::string> inodes;
  if (DIR* d = opendir("/proc/self/fd")) {
    while (dirent* e = readdir(d)) {
      char target[128];
      const std::string link = std::string("/proc/self/fd/") + e->d_name;
      const ssize_t n = readlink(link.c_str(), target, sizeof target - 1);
      if (n <= 0) continue;
      const std::string t(target, static_cast<std::size_t>(n));
      if (t.rfind("socket:[", 0) == 0) inodes.insert(t.substr(8, t.size() - 9));
    }
    closedir(d);
  }
  std::multiset<unsigned> ports;
  std::ifstream udp("/proc/net/udp");
  std::string line;
  std::getline(udp, line);  // header
  while (std::getline(udp, line)) {
    std::istringstream in(line);
    std::string slot, local, remote, state, queues, timer, retr, uid, timeout, inode;
    in >> slot >> local >> remote >> state >> queues >> timer >> retr >> uid >> timeout >> inode;
    if (!inodes.count(inode)) continue;
    ports.insert(static_cast<unsigned>(std::stoul(local.substr(local.find(':') + 1), nullptr, 16)));
  }
  return ports;
}

unsigned multicast_port(int domain) { return onestack::dds::kDiscoveryPortBase + onestack::dds::kDiscoveryDomainGain * domain; }

struct Discoveries : fdds_t::DomainParticipantListener {
  std::mutex m;
  std::set<std::string> names;
  std::vector<rtps_t::Locator_t> unicast;
  void on_participant_discovery(fdds_t::DomainParticipant*, rtps_t::ParticipantDiscoveryInfo&& info) override {
    if (info.status != rtps_t::ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT) return;
    std::lock_guard l(m);
    names.insert(info.info.m_participantName.to_string());
    for (const auto& loc : info.info.metatraffic_locators.unicast) unicast.push_back(loc);
  }
  std::size_t count() {
    std::lock_guard l(m);
    return names.size();
  }
};

// Deleted at scope exit, before the listener it was given (declared before it) goes away.
struct Owned {
  fdds_t::DomainParticipant* p;
  explicit Owned(const onestack::dds::ParticipantOptions& o) : p(onestack::dds::create_participant(o)) {}
  ~Owned() { onestack::dds::delete_participant(p); }
  Owned(const Owned&) = delete;
  Owned& operator=(const Owned&) = delete;
};

// A socket on the discovery group of 127.0.0.1 (where a host-local participant would send),
// counting the datagrams that arrive.
class MulticastSniffer {
 public:
  explicit MulticastSniffer(unsigned port) {
    fd_ = socket(AF_INET, SOCK_DGRAM, 0);
    if (fd_ < 0) return;
    const int one = 1;
    setsockopt(fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_port = htons(static_cast<std::uint16_t>(port));
    addr.sin_addr.s_addr = htonl(INADDR_ANY);
    ip_mreq group{};
    inet_pton(AF_INET, onestack::dds::kDiscoveryMulticastGroup, &group.imr_multiaddr);
    inet_pton(AF_INET, "127.0.0.1", &group.imr_interface);
    const timeval tv{0, 50'000};
    ok_ = bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0 &&
          setsockopt(fd_, IPPROTO_IP, IP_ADD_MEMBERSHIP, &group, sizeof group) == 0 &&
          setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv) == 0;
    if (ok_) thread_ = std::thread([this] {
      char buf[65536];
      while (!stop_) if (recv(fd_, buf, sizeof buf, 0) > 0) ++received_;
    });
  }
  ~MulticastSniffer() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
    if (fd_ >= 0) close(fd_);
  }
  bool ok() const { return ok_; }
  int received() const { return received_; }

 private:
  int fd_ = -1;
  bool ok_ = false;
  std::atomic<bool> stop_{false};
  std::atomic<int> received_{0};
  std::thread thread_;
};

template <class Pred>
bool wait_for(Pred pred, double seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    if (pred()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return pred();
}

}  // namespace discovery_test
using namespace discovery_test;

TEST_CASE("a host-local participant neither listens nor sends on the discovery multicast group") {
  const int domain = test_domain(0);
  MulticastSniffer sniffer(multicast_port(domain));
  REQUIRE(sniffer.ok());
  onestack::dds::ParticipantOptions a;
  a.domain = domain;
  a.name = "quiet";
  Discoveries seen;
  onestack::dds::ParticipantOptions b;
  b.domain = domain;
  b.name = "observer";
  b.transport.shared_memory = false;  // SHM would hide announced UDP locators from its listener
  b.listener = &seen;
  {
    Owned quiet(a);
    const auto ports = own_udp_ports();
    // The reading works: the participant's unicast discovery port (7410 + 250 d + 2 id) is there.
    CHECK(std::any_of(ports.begin(), ports.end(), [&](unsigned p) {
      return p >= multicast_port(domain) + 10 && p < multicast_port(domain) + 250 && (p - multicast_port(domain)) % 2 == 0;
    }));
    CHECK(ports.count(multicast_port(domain)) == 1);  // the sniffer's own socket only
    Owned observer(b);
    REQUIRE(wait_for([&] { return seen.count() == 1; }, 10));
    {
      std::lock_guard l(seen.m);
      REQUIRE_FALSE(seen.unicast.empty());
      for (const auto& loc : seen.unicast) {
        INFO("announced metatraffic locator " << loc);
        CHECK(loc.kind == LOCATOR_KIND_UDPv4);
        CHECK(loc.address[12] == 127);
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(500));  // initial announcements done
  }
  CHECK(sniffer.received() == 0);

  SECTION("with multicast asked for, both appear: a socket on the group's port and datagrams to it") {
    onestack::dds::ParticipantOptions m = a;
    m.name = "loud";
    m.transport.multicast = true;
    Owned loud(m);
    CHECK(own_udp_ports().count(multicast_port(domain)) > 1);  // besides the sniffer's
    CHECK(wait_for([&] { return sniffer.received() > 0; }, 5));
  }
}

TEST_CASE("nine participants on the host all meet: eight first, then one more") {
  const int domain = test_domain(1);
  constexpr int kFirst = 8;
  std::vector<Discoveries> seen(kFirst + 1);
  std::vector<std::unique_ptr<Owned>> parts;
  for (int i = 0; i <= kFirst; ++i) {
    onestack::dds::ParticipantOptions o;
    o.domain = domain;
    o.name = "p" + std::to_string(i);
    o.listener = &seen[static_cast<std::size_t>(i)];
    parts.push_back(std::make_unique<Owned>(o));
    if (i == kFirst - 1) std::this_thread::sleep_for(std::chrono::milliseconds(500));  // the eight settle first
  }
  const bool all = wait_for(
      [&] {
        return std::all_of(seen.begin(), seen.end(), [](Discoveries& d) { return d.count() == kFirst; });
      },
      15);
  for (int i = 0; i <= kFirst; ++i) {
    INFO("participant p" << i << " discovered " << seen[static_cast<std::size_t>(i)].count() << " of " << kFirst);
    CHECK(seen[static_cast<std::size_t>(i)].count() == kFirst);
  }
  CHECK(all);
  parts.clear();
}

TEST_CASE("discovery options are checked") {
  onestack::dds::ParticipantOptions o;
  o.transport.participant_range = 0;
  CHECK_THROWS_WITH(onestack::dds::create_participant(o), Catch::Contains("1..120"));
  o.transport.participant_range = 121;
  CHECK_THROWS_WITH(onestack::dds::create_participant(o), Catch::Contains("1..120"));
  o = {};
  o.transport.peers = {"239.1.2.3"};
  CHECK_THROWS_WITH(onestack::dds::create_participant(o), Catch::Contains("peer '239.1.2.3'"));
  o = {};
  o.transport.interfaces = {"10.0.0"};
  CHECK_THROWS_WITH(onestack::dds::create_participant(o), Catch::Contains("interface '10.0.0'"));
  o = {};
  o.transport.peers = {"192.0.2.7"};  // reachable only through an interface of this host's
  CHECK_THROWS_WITH(onestack::dds::create_participant(o), Catch::Contains("need a network interface"));
  // The port range ends at 65535: fewer participant ids on the highest domains.
  CHECK(onestack::dds::participants_per_host(0) == 120);
  CHECK(onestack::dds::participants_per_host(101) == 120);
  CHECK(onestack::dds::participants_per_host(232) == (65535 - (7400 + 250 * 232 + 11)) / 2 + 1);
}
