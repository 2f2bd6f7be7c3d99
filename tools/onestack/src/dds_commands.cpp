#include "dds_commands.hpp"

#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "commands.hpp"
#include "onestack/runtime/drop_oldest_ring.hpp"
#include "onestack/topics.hpp"
#include "onestack/dds/convert.hpp"
#include "onestack/dds/participant.hpp"

namespace onestack::cli {

namespace fdds = eprosima::fastdds::dds;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

namespace {

const char* kUsage =
    "usage: onestack <tool> [options]      (DDS only; the stack runs the dds_bridge component)\n"
    "  topics [--duration SEC]                     onestack topics on the domain: type, rate, publishers\n"
    "  echo TOPIC [--once] [--rate HZ] [--count N] samples as JSON lines\n"
    "  monitor [--once]                            live diagnostics view (q or Ctrl-C quits)\n"
    "  send mission --id ID --goal X,Y[,YAW_DEG] [--goal ...] [--append | --cancel]\n"
    "  send pause|resume|stop [--reason TEXT]      operator commands\n"
    "  send record start|stop                      start / stop the trip recorder (mcap_recorder)\n"
    "  send ... [--source NAME] [--sequence N]     the sender the stack checks (default onestack-cli) and\n"
    "                                              its number (default: the send time in ns);\n"
    "                                              exits 0 only when the stack accepted it\n"
    "common: --domain N (default $ROS_DOMAIN_ID or 0)  --interface IPV4 (repeatable; default this host only)\n"
    "        --peer IPV4 (another host to announce to, repeatable)  --multicast (discovery multicast too)\n"
    "        --security DIR (a bundle of tools/dds-security)  --identity NAME (default: DIR's name)\n"
    "        --timeout SEC (wait for the stack, default 10)  --json (topics)\n";

constexpr const char* kStatusTopic = "rt/operator/status";

struct ToolOptions {
  std::string tool;
  std::vector<std::string> args;
  int domain = -1;
  std::vector<std::string> interfaces, peers;
  std::string security_dir, identity;  // identity "": the bundle's folder name
  bool identity_given = false;
  bool multicast = false;
  double timeout_s = 10;
  double duration_s = 2;
  bool once = false;
  bool json = false;
  double rate_hz = 0;
  long count = 0;
  std::string id, reason;
  std::string source = "onestack-cli";
  std::uint64_t sequence = 0;  // 0: the send time in ns
  std::vector<std::string> goals;
  bool append = false, cancel = false;
};

// A discovered DDS writer.
struct Endpoint {
  std::string topic, type;
  bool reliable = false, transient_local = false;
};

class Discovery : public fdds::DomainParticipantListener {
 public:
  void on_publisher_discovery(fdds::DomainParticipant*, eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override {
    std::ostringstream guid;
    guid << info.info.guid();
    std::lock_guard l(m_);
    if (info.status == eprosima::fastrtps::rtps::WriterDiscoveryInfo::REMOVED_WRITER) {
      writers_.erase(guid.str());
      return;
    }
    Endpoint e;
    e.topic = info.info.topicName().to_string();
    e.type = info.info.typeName().to_string();
    e.reliable = info.info.m_qos.m_reliability.kind == fdds::RELIABLE_RELIABILITY_QOS;
    e.transient_local = info.info.m_qos.m_durability.kind != fdds::VOLATILE_DURABILITY_QOS;
    writers_[guid.str()] = e;
  }
  std::vector<Endpoint> writers() const {
    std::lock_guard l(m_);
    std::vector<Endpoint> out;
    for (const auto& [g, e] : writers_) out.push_back(e);
    return out;
  }
  std::optional<Endpoint> find(const std::string& topic) const {
    std::lock_guard l(m_);
    for (const auto& [g, e] : writers_)
      if (e.topic == topic) return e;
    return std::nullopt;
  }

 private:
  mutable std::mutex m_;
  std::map<std::string, Endpoint> writers_;
};

// One participant of a tool, with its discovery listener; entities go with it.
class Session {
 public:
  explicit Session(const ToolOptions& o) {
    dds::ParticipantOptions po;
    po.domain = o.domain >= 0 ? o.domain : dds::domain_from_environment();
    po.name = "onestack_" + o.tool;
    po.transport.interfaces = o.interfaces;
    po.transport.peers = o.peers;
    po.transport.multicast = o.multicast;
    po.security = {o.security_dir, o.identity};
    po.listener = &discovery_;
    domain_ = po.domain;
    participant_ = dds::create_participant(po);
  }
  ~Session() { dds::delete_participant(participant_); }
  fdds::DomainParticipant* participant() const { return participant_; }
  const Discovery& discovery() const { return discovery_; }
  int domain() const { return domain_; }

  fdds::Topic* topic(const std::string& name, const dds::TypeInfo& info) {
    return dds::find_or_create_topic(participant_, name, std::unique_ptr<fdds::TopicDataType>(info.make_type()));
  }
  fdds::Subscriber* subscriber() {
    if (!subscriber_) subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
    return subscriber_;
  }
  fdds::Publisher* publisher() {
    if (!publisher_) publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
    return publisher_;
  }
  // Waits for a writer on `topic`; nullopt on timeout or Ctrl-C.
  std::optional<Endpoint> wait_for_writer(const std::string& topic, double timeout_s) const {
    const auto until = Clock::now() + std::chrono::duration<double>(timeout_s);
    while (!interrupted() && Clock::now() < until) {
      if (auto e = discovery_.find(topic)) return e;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return std::nullopt;
  }

 private:
  Discovery discovery_;
  fdds::DomainParticipant* participant_ = nullptr;
  fdds::Subscriber* subscriber_ = nullptr;
  fdds::Publisher* publisher_ = nullptr;
  int domain_ = 0;
};

// Takes samples of one registered type on a listener thread and hands them out as JSON.
class JsonReader : public fdds::DataReaderListener {
 public:
  JsonReader(Session& s, const Endpoint& e, const dds::TypeInfo& info, bool keep)
      : info_(info), keep_(keep), subscriber_(s.subscriber()) {
    type_ = info.make_type();
    sample_ = type_->createData();
    reader_ = subscriber_->create_datareader(s.topic(e.topic, info), dds::reader_qos(e.reliable, e.transient_local, 8), this,
                                                fdds::StatusMask::data_available());
    if (!reader_) throw std::runtime_error("cannot create a DDS reader on " + e.topic);
  }
  ~JsonReader() override {
    if (reader_) subscriber_->delete_datareader(reader_);
    type_->deleteData(sample_);
    delete type_;
  }
  void on_data_available(fdds::DataReader* r) override {
    fdds::SampleInfo si;
    std::lock_guard l(m_);
    while (r->take_next_sample(sample_, &si) == ReturnCode_t::RETCODE_OK) {
      if (!si.valid_data) continue;
      ++count_;
      if (!keep_) continue;
      if (!pending_.push(info_.to_json(sample_))) ++dropped_;  // a slow terminal drops the oldest
    }
  }
  std::uint64_t count() const {
    std::lock_guard l(m_);
    return count_;
  }
  std::uint64_t dropped() const {  // samples the terminal did not keep up with
    std::lock_guard l(m_);
    return dropped_;
  }
  std::vector<json> drain() {
    std::lock_guard l(m_);
    std::vector<json> out;
    out.reserve(pending_.size());
    pending_.drain([&out](json j) { out.push_back(std::move(j)); });
    return out;
  }
  fdds::DataReader* reader() const { return reader_; }

 private:
  const dds::TypeInfo& info_;
  bool keep_;
  fdds::Subscriber* subscriber_;
  fdds::TopicDataType* type_ = nullptr;
  void* sample_ = nullptr;
  fdds::DataReader* reader_ = nullptr;
  mutable std::mutex m_;
  std::uint64_t count_ = 0;
  static constexpr std::size_t kPending = 256;  // samples held for a slow terminal
  onestack::runtime::DropOldestRing<json> pending_{kPending};
  std::uint64_t dropped_ = 0;
};

std::string dds_name(const std::string& topic) {
  if (topic.rfind("rt/", 0) == 0) return topic;
  if (!topic.empty() && topic[0] == '/') return "rt" + topic;
  return dds::edge_dds_name(topic);
}

int tool_topics(const ToolOptions& o, std::ostream& out, std::ostream& err) {
  Session s(o);
  // Discovery first (until the set of writers has been quiet for 0.7 s, at least 1 s, at
  // most --timeout), then count samples of every onestack topic for the window.
  {
    const auto start = Clock::now();
    auto changed = start;
    std::size_t seen = 0;
    while (!interrupted()) {
      const auto now = Clock::now();
      const std::size_t n = s.discovery().writers().size();
      if (n != seen) seen = n, changed = now;
      if (now - start > std::chrono::duration<double>(o.timeout_s)) break;
      if (seen > 0 && now - start > std::chrono::seconds(1) && now - changed > std::chrono::milliseconds(700)) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
  struct Row {
    std::string type;
    int publishers = 0;
    std::unique_ptr<JsonReader> reader;
  };
  std::map<std::string, Row> rows;
  std::map<std::string, bool> reliable;
  for (const auto& e : s.discovery().writers()) {
    if (e.topic.rfind("rt/", 0) != 0) continue;
    auto& r = rows[e.topic];
    r.type = e.type;
    ++r.publishers;
    reliable[e.topic] = e.reliable;
  }
  for (auto& [topic, r] : rows) {
    const auto* info = dds::find_type(r.type);
    if (!info) continue;
    if (!dds::dds_name_problem(topic).empty()) continue;  // listed, not read: not a valid ROS 2 name
    // The writer's reliability; volatile, so a latched sample does not count as traffic.
    Endpoint e{topic, r.type, reliable[topic], false};
    r.reader = std::make_unique<JsonReader>(s, e, *info, false);
  }
  std::map<std::string, std::uint64_t> at_start;  // samples that arrived while readers were made
  for (auto& [topic, r] : rows)
    if (r.reader) at_start[topic] = r.reader->count();
  const auto t0 = Clock::now();
  while (!interrupted() && Clock::now() - t0 < std::chrono::duration<double>(o.duration_s))
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  const double window = std::chrono::duration<double>(Clock::now() - t0).count();
  json list = json::array();
  for (auto& [topic, r] : rows) {
    const auto* info = dds::find_type(r.type);
    json row{{"topic", dds::onestack_topic(topic)}, {"dds_topic", topic},
             {"type", info ? std::string(info->ros_name) : r.type}, {"publishers", r.publishers}};
    if (r.reader) row["rate_hz"] = std::round(static_cast<double>(r.reader->count() - at_start[topic]) / window * 10) / 10;
    else row["rate_hz"] = nullptr;
    list.push_back(row);
  }
  if (o.json) {
    out << json{{"domain", s.domain()}, {"window_s", window}, {"topics", list}}.dump(2) << "\n";
    return 0;
  }
  if (list.empty()) {
    err << "no onestack topics on DDS domain " << s.domain() << " (is a pipeline with dds_bridge running?)\n";
    return 1;
  }
  out << std::left << std::setw(30) << "topic" << std::setw(40) << "type" << std::right << std::setw(9)
      << "rate Hz" << std::setw(11) << "publishers" << "\n";
  for (const auto& r : list) {
    std::ostringstream rate;
    if (r["rate_hz"].is_null()) rate << "?";
    else rate << std::fixed << std::setprecision(1) << r["rate_hz"].get<double>();
    out << std::left << std::setw(30) << r["topic"].get<std::string>() << std::setw(40) << r["type"].get<std::string>()
        << std::right << std::setw(9) << rate.str() << std::setw(11) << r["publishers"].get<int>() << "\n";
  }
  return 0;
}

int tool_echo(const ToolOptions& o, std::ostream& out, std::ostream& err) {
  if (o.args.size() != 1) throw std::invalid_argument("echo needs exactly one TOPIC");
  const std::string topic = dds_name(o.args[0]);
  Session s(o);
  auto e = s.wait_for_writer(topic, o.timeout_s);
  if (!e && interrupted()) return 130;
  if (!e) {
    err << "no writer of " << topic << " on DDS domain " << s.domain() << " within " << o.timeout_s << " s\n";
    return 1;
  }
  const auto* info = dds::find_type(e->type);
  if (!info) {
    err << topic << " has type " << e->type << ", which onestack cannot decode\n";
    return 1;
  }
  JsonReader reader(s, *e, *info, true);
  long printed = 0;
  const double min_gap = o.rate_hz > 0 ? 1.0 / o.rate_hz : 0;
  auto last = Clock::now() - std::chrono::hours(1);
  const auto until = Clock::now() + std::chrono::duration<double>(o.timeout_s);
  const long limit = o.once ? 1 : o.count;
  std::uint64_t told_dropped = 0;
  while (!interrupted()) {
    auto samples = reader.drain();
    if (const std::uint64_t d = reader.dropped(); d > told_dropped) {
      err << "(" << d - told_dropped << " samples dropped: the output is slower than " << topic << ")\n";
      told_dropped = d;
    }
    for (auto& j : samples) {
      const auto now = Clock::now();
      if (std::chrono::duration<double>(now - last).count() < min_gap) continue;
      last = now;
      out << j.dump() << "\n" << std::flush;
      if (limit > 0 && ++printed >= limit) return 0;
    }
    if (printed == 0 && Clock::now() > until) {
      err << "no sample on " << topic << " within " << o.timeout_s << " s\n";
      return 1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return 0;
}

// ---- monitor ---------------------------------------------------------------------------

const char* level_name(int l) {
  switch (l) {
    case 0: return "OK";
    case 1: return "WARN";
    case 2: return "ERROR";
    case 3: return "STALE";
  }
  return "?";
}

std::string value_of(const json& status, const std::string& key) {
  for (const auto& kv : status["values"])
    if (kv["key"] == key) return kv["value"].get<std::string>();
  return "";
}

std::string fit(std::string s, std::size_t w) {
  if (s.size() > w) s = s.substr(0, w > 1 ? w - 1 : 0) + "~";
  return s;
}

void render(const json& diag, int domain, double age_s, bool color, std::ostream& out) {
  auto paint = [&](int level, const std::string& text) {
    if (!color) return text;
    const char* c = level == 0 ? "\033[32m" : level == 1 ? "\033[33m" : level == 2 ? "\033[31;1m" : "\033[35m";
    return std::string(c) + text + "\033[0m";
  };
  int overall = 0;
  auto rank = [](int l) { return l == 2 ? 3 : l == 3 ? 2 : l; };  // ERROR > STALE > WARN > OK
  std::vector<const json*> comps, topics;
  for (const auto& st : diag["status"]) {
    const int l = st["level"].get<int>();
    if (rank(l) > rank(overall)) overall = l;
    (st["name"].get<std::string>().rfind("topic ", 0) == 0 ? topics : comps).push_back(&st);
  }
  const auto& stamp = diag["header"]["stamp"];
  out << "onestack monitor   domain " << domain << "   stamp " << stamp["sec"].get<long>() << "."
      << std::setw(3) << std::setfill('0') << stamp["nanosec"].get<long>() / 1'000'000 << std::setfill(' ')
      << "   received " << std::fixed << std::setprecision(1) << age_s << " s ago   overall "
      << paint(overall, level_name(overall)) << "\n\n";
  out << std::left << std::setw(24) << "COMPONENT" << std::setw(7) << "LEVEL" << "MESSAGE\n";
  for (const auto* c : comps) {
    const int l = (*c)["level"].get<int>();
    const std::string lv = level_name(l);
    out << std::left << std::setw(24) << fit((*c)["name"].get<std::string>(), 23) << paint(l, lv)
        << std::string(7 - lv.size(), ' ') << fit((*c)["message"].get<std::string>(), 90) << "\n";
  }
  out << "\n"
      << std::left << std::setw(28) << "TOPIC" << std::setw(20) << "WRITER" << std::right << std::setw(9)
      << "RATE Hz" << std::setw(11) << "DELAY ms" << std::setw(10) << "SILENT s" << "  " << std::left
      << std::setw(7) << "LEVEL" << "MESSAGE\n";
  for (const auto* t : topics) {
    const int l = (*t)["level"].get<int>();
    const std::string lv = level_name(l);
    const std::string delay = value_of(*t, "delay_ms"), silent = value_of(*t, "silent_s");
    out << std::left << std::setw(28) << fit((*t)["name"].get<std::string>().substr(6), 27) << std::setw(20)
        << fit(value_of(*t, "writer"), 19) << std::right << std::setw(9) << value_of(*t, "rate_hz") << std::setw(11)
        << (delay.rfind("-1", 0) == 0 ? "-" : delay) << std::setw(10) << (silent.rfind("-1", 0) == 0 ? "never" : silent)
        << "  " << paint(l, lv) << std::string(7 - lv.size(), ' ') << fit((*t)["message"].get<std::string>(), 60)
        << "\n";
  }
}

// Raw, non-echoing stdin while the monitor runs (restored on every exit path).
struct RawTerminal {
  RawTerminal() {
    if (!isatty(STDIN_FILENO) || tcgetattr(STDIN_FILENO, &saved) != 0) return;
    termios raw = saved;
    raw.c_lflag &= ~static_cast<tcflag_t>(ICANON | ECHO);
    raw.c_cc[VMIN] = 0;
    raw.c_cc[VTIME] = 0;
    active = tcsetattr(STDIN_FILENO, TCSANOW, &raw) == 0;
  }
  ~RawTerminal() {
    if (active) tcsetattr(STDIN_FILENO, TCSANOW, &saved);
  }
  bool quit_pressed() const {
    if (!active) return false;
    pollfd p{STDIN_FILENO, POLLIN, 0};
    if (poll(&p, 1, 0) <= 0) return false;
    char c = 0;
    return read(STDIN_FILENO, &c, 1) == 1 && (c == 'q' || c == 'Q' || c == 3 || c == 27);
  }
  termios saved{};
  bool active = false;
};

int tool_monitor(const ToolOptions& o, std::ostream& out, std::ostream& err) {
  const std::string topic = dds::edge_dds_name(topics::kDiagnostics);
  Session s(o);
  auto e = s.wait_for_writer(topic, o.timeout_s);
  if (!e && interrupted()) return 130;
  if (!e) {
    err << "no diagnostics (" << topic << ") on DDS domain " << s.domain() << " within " << o.timeout_s
        << " s: is a pipeline with dds_bridge exporting diagnostics/summary running?\n";
    return 1;
  }
  JsonReader reader(s, *e, *dds::find_type("diagnostic_msgs/msg/DiagnosticArray"), true);
  const bool tty = !o.once && &out == &std::cout && isatty(STDOUT_FILENO);
  RawTerminal term;
  json latest;
  auto received = Clock::now();
  auto drawn = Clock::now() - std::chrono::hours(1);
  const auto until = Clock::now() + std::chrono::duration<double>(o.timeout_s);
  if (tty) out << "\033[?25l";  // hide the cursor
  while (!interrupted() && !term.quit_pressed()) {
    auto samples = reader.drain();
    if (!samples.empty()) latest = std::move(samples.back()), received = Clock::now();
    if (latest.is_null()) {
      if (Clock::now() > until) {
        err << "no diagnostics sample within " << o.timeout_s << " s\n";
        return 1;
      }
    } else if (o.once) {
      render(latest, s.domain(), 0, false, out);
      return 0;
    } else if (Clock::now() - drawn > std::chrono::milliseconds(250)) {
      std::ostringstream frame;
      render(latest, s.domain(), std::chrono::duration<double>(Clock::now() - received).count(), tty, frame);
      if (tty) out << "\033[H\033[2J";
      out << frame.str() << (tty ? "\nq: quit" : "") << "\n" << std::flush;
      drawn = Clock::now();
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (tty) out << "\033[?25h\n";
  return 0;
}

// ---- send ------------------------------------------------------------------------------

msgs::Waypoint parse_goal(const std::string& text) {
  std::vector<double> v;
  std::stringstream ss(text);
  std::string part;
  while (std::getline(ss, part, ',')) v.push_back(parse_number("--goal", part, -1e7, 1e7));
  if (v.size() < 2 || v.size() > 3) throw std::invalid_argument("--goal: '" + text + "' is not X,Y or X,Y,YAW_DEG");
  msgs::Waypoint w;
  w.x = v[0], w.y = v[1];
  if (v.size() == 3) w.has_heading = true, w.heading = v[2] * M_PI / 180.0;
  return w;
}

template <class DdsMsg>
int publish_once(const ToolOptions& o, const std::string& ros_type, const std::string& onestack_topic,
                 DdsMsg& sample, std::ostream& out, std::ostream& err) {
  Session s(o);
  const std::string topic = dds::ros_topic(onestack_topic);
  const auto* info = dds::find_type(ros_type);
  fdds::DataWriterQos q = fdds::DATAWRITER_QOS_DEFAULT;
  q.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  q.history().depth = 1;
  auto* w = s.publisher()->create_datawriter(s.topic(topic, *info), q);
  if (!w) throw std::runtime_error("cannot create a DDS writer on " + topic);
  // The stack's decision comes on rt/operator/status: listen before sending.
  const auto* status_info = dds::find_type("onestack_msgs/msg/CommandStatus");
  auto* r = s.subscriber()->create_datareader(s.topic(kStatusTopic, *status_info), dds::reader_qos(true, true, 32));
  if (!r) throw std::runtime_error(std::string("cannot create a DDS reader on ") + kStatusTopic);
  const auto until = Clock::now() + std::chrono::duration<double>(o.timeout_s);
  fdds::PublicationMatchedStatus st;
  fdds::SubscriptionMatchedStatus rs;
  while (!interrupted() && Clock::now() < until) {
    w->get_publication_matched_status(st);
    r->get_subscription_matched_status(rs);
    if (st.current_count > 0 && rs.current_count > 0) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (st.current_count == 0 || rs.current_count == 0) {
    err << "no " << (st.current_count == 0 ? "reader of " + topic : std::string("writer of ") + kStatusTopic)
        << " on DDS domain " << s.domain() << " within " << o.timeout_s
        << " s (is a pipeline with dds_bridge taking it in running?)\n";
    return 1;
  }
  if (!w->write(&sample)) {
    err << "writing to " << topic << " failed\n";
    return 1;
  }
  dds::ros::CommandStatus decision;
  fdds::SampleInfo si;
  while (!interrupted() && Clock::now() < until) {
    if (r->take_next_sample(&decision, &si) != ReturnCode_t::RETCODE_OK) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
      continue;
    }
    if (!si.valid_data || decision.topic() != onestack_topic || decision.source() != sample.source() ||
        decision.sequence_number() != sample.sequence_number())
      continue;  // another sender's
    if (!decision.accepted()) {
      err << topic << ": refused by the stack: " << decision.reason() << "\n";
      return 1;
    }
    out << "accepted by the stack on " << topic << ": " << info->to_json(&sample).dump() << "\n";
    return 0;
  }
  err << topic << ": no decision from the stack within " << o.timeout_s << " s (sent as " << sample.source()
      << " #" << sample.sequence_number() << ")\n";
  return 1;
}

int tool_send(const ToolOptions& o, std::ostream& out, std::ostream& err) {
  if (o.args.empty()) throw std::invalid_argument("send needs what to send: mission, pause, resume, stop or record");
  const std::string what = o.args[0];
  const std::size_t words = what == "record" ? 2 : 1;  // record start|stop
  if (o.args.size() > words) throw std::invalid_argument("send " + what + ": unexpected argument '" + o.args[words] + "'");
  const auto now = std::chrono::duration_cast<runtime::Time>(std::chrono::system_clock::now().time_since_epoch());
  // Numbered by the send time (ns): later invocations from one host count up without state.
  const auto sequence = o.sequence ? o.sequence : static_cast<std::uint64_t>(now.count());
  if (o.source.empty() || o.source.size() > 256) throw std::invalid_argument("--source: 1..256 bytes");
  if (what == "mission") {
    msgs::MissionRequest m;
    m.stamp = now;
    m.mission_id = o.id;
    if (o.append && o.cancel) throw std::invalid_argument("--append and --cancel exclude each other");
    m.kind = o.cancel ? msgs::MissionRequest::Kind::kCancel
             : o.append ? msgs::MissionRequest::Kind::kAppend
                        : msgs::MissionRequest::Kind::kNew;
    for (const auto& g : o.goals) m.goals.push_back(parse_goal(g));
    auto sample = dds::to_dds(m);
    msgs::MissionRequest check;
    // The bridge validates again; refusing here gives the sender the reason at once.
    if (auto why = dds::from_dds(sample, check); !why.empty()) throw std::invalid_argument("mission: " + why);
    sample.source(o.source);
    sample.sequence_number(sequence);
    return publish_once(o, "onestack_msgs/msg/MissionRequest", "mission/request", sample, out, err);
  }
  msgs::OperatorCommand c;
  if (what == "pause") c.command = msgs::OperatorCommand::Kind::kPause;
  else if (what == "resume") c.command = msgs::OperatorCommand::Kind::kResume;
  else if (what == "stop") c.command = msgs::OperatorCommand::Kind::kStop;
  else if (what == "record") {
    const std::string how = o.args.size() > 1 ? o.args[1] : "";
    if (how == "start") c.command = msgs::OperatorCommand::Kind::kRecordStart;
    else if (how == "stop") c.command = msgs::OperatorCommand::Kind::kRecordStop;
    else throw std::invalid_argument("send record: say start or stop");
  }
  else throw std::invalid_argument("send: unknown '" + what + "' (mission, pause, resume, stop, record start|stop)");
  c.stamp = now;
  c.source = o.source;
  c.reason = o.reason;
  auto sample = dds::to_dds(c);
  sample.sequence_number(sequence);
  return publish_once(o, "onestack_msgs/msg/OperatorCommand", "operator/command", sample, out, err);
}

}  // namespace

int dds_main(int argc, char** argv, std::ostream& out, std::ostream& err) {
  ToolOptions o;
  o.tool = argv[1];
  try {
    for (int i = 2; i < argc; ++i) {
      const std::string a = argv[i];
      auto value = [&]() -> std::string {
        if (i + 1 >= argc) throw std::invalid_argument(a + " needs a value");
        return argv[++i];
      };
      if (a == "--domain") o.domain = static_cast<int>(parse_number(a, value(), 0, dds::kMaxDomain));
      else if (a == "--interface") o.interfaces.push_back(value());
      else if (a == "--peer") o.peers.push_back(value());
      else if (a == "--multicast") o.multicast = true;
      else if (a == "--security") o.security_dir = value();
      else if (a == "--identity") o.identity = value(), o.identity_given = true;
      else if (a == "--timeout") o.timeout_s = parse_number(a, value(), 0.1, 86400);
      else if (a == "--duration") o.duration_s = parse_number(a, value(), 0.1, 3600);
      else if (a == "--once") o.once = true;
      else if (a == "--json") o.json = true;
      else if (a == "--rate") o.rate_hz = parse_number(a, value(), 0.001, 10000);
      else if (a == "--count") o.count = static_cast<long>(parse_number(a, value(), 1, 1e9));
      else if (a == "--id") o.id = value();
      else if (a == "--goal") o.goals.push_back(value());
      else if (a == "--append") o.append = true;
      else if (a == "--cancel") o.cancel = true;
      else if (a == "--reason") o.reason = value();
      else if (a == "--source") o.source = value();
      else if (a == "--sequence") {
        const std::string v = value();
        char* end = nullptr;
        errno = 0;
        const unsigned long long n = std::strtoull(v.c_str(), &end, 10);
        if (v.empty() || v[0] == '-' || *end != '\0' || errno == ERANGE || n == 0)
          throw std::invalid_argument("--sequence: '" + v + "' is not a whole number >= 1");
        o.sequence = n;
      }
      else if (a == "-h" || a == "--help") {
        out << kUsage;
        return 0;
      } else if (a.rfind("--", 0) == 0) throw std::invalid_argument("unknown option " + a);
      else o.args.push_back(a);
    }
  } catch (const std::exception& e) {
    err << "error: " << e.what() << "\n" << kUsage;
    return 2;
  }
  if (o.security_dir.empty() && o.identity_given)
    return err << "error: --identity needs --security DIR\n" << kUsage, 2;
  InterruptScope signals;
  try {
    if (o.tool == "topics") return tool_topics(o, out, err);
    if (o.tool == "echo") return tool_echo(o, out, err);
    if (o.tool == "monitor") return tool_monitor(o, out, err);
    if (o.tool == "send") return tool_send(o, out, err);
  } catch (const std::invalid_argument& e) {
    err << "error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    err << "error: " << e.what() << "\n";
    return 1;
  }
  err << "error: unknown tool '" << o.tool << "'\n" << kUsage;
  return 2;
}

}  // namespace onestack::cli
