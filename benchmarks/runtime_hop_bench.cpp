// Publish -> reader latency and throughput: onestack's in-process topics on the realtime
// scheduler versus Fast DDS intra-process delivery (a serialized vector) and Fast DDS
// zero-copy (data-sharing with loaned samples of a plain type), same payloads, same run. Every hop
// crosses threads: the publisher is its own thread, the readers run on the scheduler's
// workers (onestack) or on their own WaitSet threads (Fast DDS).
//
//   onestack_bench_hop [--quick] [--json FILE]
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <new>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <fastdds/dds/core/condition/WaitSet.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>

#include <fastdds/dds/core/LoanableSequence.hpp>

#include <fastrtps/xmlparser/XMLProfileManager.h>

#include "latency_stats.hpp"
#include "onestack/dds/participant.hpp"
#include "onestack/runtime/pipeline.hpp"
#include "onestack/runtime/plugin.hpp"
#include "onestack/runtime/scheduler.hpp"

namespace rt = onestack::runtime;
namespace fdds = eprosima::fastdds::dds;
using SteadyClock = std::chrono::steady_clock;

namespace {

std::int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(SteadyClock::now().time_since_epoch()).count();
}

struct Payload {
  static constexpr std::string_view kTypeName = "bench.Payload";
  std::int64_t t_ns = 0;
  std::uint64_t seq = 0;
  std::vector<std::uint8_t> data;
};

struct Result {
  std::string system;
  std::size_t bytes = 0;
  int readers = 0;
  double median_us = 0, p99_us = 0, throughput_hz = 0;
  std::size_t samples = 0;
};

void summarize(std::vector<double> lat_us, Result& r) {
  const auto s = onestack::bench::latency_stats(std::move(lat_us));
  r.samples = s.n;
  r.median_us = s.median;
  r.p99_us = s.p99;
}

// ---------------------------------------------------------------- onestack
struct HopShared {
  std::vector<std::vector<double>> latencies;  // per reader, preallocated
  std::vector<std::atomic<std::uint64_t>> seen;
  explicit HopShared(int readers, std::size_t n) : latencies(readers), seen(readers) {
    for (auto& l : latencies) l.reserve(n);
  }
};
HopShared* g_hop = nullptr;

class HopSource final : public rt::Component {
 public:
  void configure(rt::Context& ctx) override {
    (void)ctx.writer<Payload>("bench", {.pool_slots = 8, .pool_max = 8});
    ctx.set_default_trigger(rt::Trigger::periodic(0.001));  // the bench thread publishes
  }
  void step() override {}
};

class HopReader final : public rt::Component {
 public:
  static rt::ParamSchema schema() {
    rt::ParamSchema s;
    s.add_int("id", 0, "", "reader index", 0, 64);
    return s;
  }
  void configure(rt::Context& ctx) override {
    id_ = static_cast<int>(ctx.params().get_int("id"));
    in_ = ctx.reader<Payload>("bench", rt::ReaderOptions::queue(64));
    ctx.set_default_trigger(rt::Trigger::on_message("bench"));
  }
  void step() override {
    while (auto m = in_->take()) {
      const std::int64_t t = now_ns();
      auto& l = g_hop->latencies[id_];
      if (l.size() < l.capacity()) l.push_back(static_cast<double>(t - m->t_ns) * 1e-3);
      g_hop->seen[id_].store(m->seq + 1, std::memory_order_release);
    }
  }

 private:
  int id_ = 0;
  rt::Reader<Payload>* in_ = nullptr;
};

const rt::ComponentFactory kHopSource{"hop_source", "generic", "", []() { return rt::ParamSchema{}; },
                                      []() -> rt::Component* { return new HopSource(); }};
const rt::ComponentFactory kHopReader{"hop_reader", "generic", "", &rt::schema_of<HopReader>,
                                      []() -> rt::Component* { return new HopReader(); }};

bool wait_all(const std::vector<std::atomic<std::uint64_t>>& seen, std::uint64_t target, double timeout_s) {
  const auto until = SteadyClock::now() + std::chrono::duration<double>(timeout_s);
  for (;;) {
    bool all = true;
    for (const auto& s : seen) all = all && s.load(std::memory_order_acquire) >= target;
    if (all) return true;
    if (SteadyClock::now() > until) return false;
    std::this_thread::yield();  // 2 cores: leave them to the readers
  }
}

Result bench_onestack(std::size_t bytes, int readers, int iterations, int spin_us, std::chrono::microseconds gap) {
  HopShared shared(readers, iterations);
  g_hop = &shared;
  rt::PluginRegistry reg;
  reg.add_builtin(&kHopSource, "bench");
  reg.add_builtin(&kHopReader, "bench");
  std::string yaml = "clock: system\nscheduler: {mode: realtime, threads: 2, spin_us: " + std::to_string(spin_us) +
                     "}\ndiagnostics: {rate_hz: 0.001}\ncomponents:\n  - {name: src, component: hop_source}\n";
  for (int i = 0; i < readers; ++i)
    yaml += "  - {name: r" + std::to_string(i) + ", component: hop_reader, params: {id: " + std::to_string(i) + "}}\n";
  rt::Pipeline p(rt::PipelineConfig::parse(yaml, "bench.yaml"), reg);
  auto* topic = static_cast<rt::Topic<Payload>*>(p.topic("bench"));
  auto& pool = topic->pool();
  {  // fill every slot once: payload contents are the application's work, not the hop's
    std::vector<rt::Loan<Payload>> loans;
    while (auto l = pool.loan()) {
      l->data.assign(bytes, 0x5a);
      loans.push_back(std::move(l));
    }
  }
  auto sched = rt::make_scheduler(p.config().scheduler);
  std::thread runner([&] { sched->run(p, rt::Duration{0}); });
  while (!p.started()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  Result r{"onestack", bytes, readers};
  // Latency: one message at a time, readers idle (and asleep past the spin) before each.
  for (int i = 0; i < iterations; ++i) {
    auto loan = pool.loan();
    if (!loan) continue;
    loan->seq = static_cast<std::uint64_t>(i);
    loan->t_ns = now_ns();
    topic->publish(std::move(loan).freeze(), p.clock().now());
    if (!wait_all(shared.seen, static_cast<std::uint64_t>(i) + 1, 5.0)) break;
    std::this_thread::sleep_for(gap);
  }
  std::vector<double> all;
  for (auto& l : shared.latencies) all.insert(all.end(), l.begin(), l.end());
  summarize(std::move(all), r);
  // Throughput: publish back to back for 0.5 s; a message counts when every reader has it.
  const std::uint64_t base = static_cast<std::uint64_t>(iterations);
  for (auto& s : shared.seen) s.store(base);
  std::uint64_t sent = 0;
  const auto t0 = SteadyClock::now();
  while (SteadyClock::now() - t0 < std::chrono::milliseconds(500)) {
    auto loan = pool.loan();
    if (!loan) continue;  // all slots still held by readers: back-pressure
    loan->seq = base + sent;
    loan->t_ns = now_ns();
    topic->publish(std::move(loan).freeze(), p.clock().now());
    ++sent;
  }
  wait_all(shared.seen, base + sent, 5.0);
  std::uint64_t delivered = UINT64_MAX;
  for (auto& s : shared.seen) delivered = std::min<std::uint64_t>(delivered, s.load() - base);
  r.throughput_hz = static_cast<double>(delivered) / std::chrono::duration<double>(SteadyClock::now() - t0).count();
  p.request_stop();
  runner.join();
  return r;
}

// ---------------------------------------------------------------- Fast DDS
class PayloadType final : public fdds::TopicDataType {
 public:
  explicit PayloadType(std::size_t max_bytes) {
    setName("bench::msg::dds_::Payload_");
    m_typeSize = static_cast<std::uint32_t>(max_bytes + 64);
    m_isGetKeyDefined = false;
  }
  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override {
    auto* p = static_cast<Payload*>(data);
    eprosima::fastcdr::FastBuffer fb(reinterpret_cast<char*>(payload->data), payload->max_size);
    eprosima::fastcdr::Cdr ser(fb, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN, eprosima::fastcdr::Cdr::DDS_CDR);
    payload->encapsulation = ser.endianness() == eprosima::fastcdr::Cdr::BIG_ENDIANNESS ? CDR_BE : CDR_LE;
    try {
      ser.serialize_encapsulation();
      ser << p->t_ns << p->seq << p->data;
    } catch (...) {
      return false;
    }
    payload->length = static_cast<std::uint32_t>(ser.getSerializedDataLength());
    return true;
  }
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    auto* p = static_cast<Payload*>(data);
    eprosima::fastcdr::FastBuffer fb(reinterpret_cast<char*>(payload->data), payload->length);
    eprosima::fastcdr::Cdr deser(fb, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN, eprosima::fastcdr::Cdr::DDS_CDR);
    try {
      deser.read_encapsulation();
      deser >> p->t_ns >> p->seq >> p->data;
    } catch (...) {
      return false;
    }
    return true;
  }
  std::function<std::uint32_t()> getSerializedSizeProvider(void* data) override {
    const std::size_t n = static_cast<Payload*>(data)->data.size();
    return [n]() { return static_cast<std::uint32_t>(4 + 8 + 8 + 4 + n + 8); };
  }
  void* createData() override { return new Payload(); }
  void deleteData(void* data) override { delete static_cast<Payload*>(data); }
  bool getKey(void*, eprosima::fastrtps::rtps::InstanceHandle_t*, bool) override { return false; }
};

// A participant confined to this host, as the DDS edge makes them (shared memory plus UDP
// on 127.0.0.1, unicast discovery, no multicast).
fdds::DomainParticipant* host_local_participant(int domain) {
  onestack::dds::ParticipantOptions o;
  o.domain = domain;
  o.name = "onestack_bench";
  return onestack::dds::create_participant(o);
}

// The measurement both Fast DDS variants share: wait for the readers to match, one WaitSet
// thread per reader (`drain(i, seen_fn)` takes what reader i has and calls
// seen_fn(t_ns, seq) per sample), latency one message at a time, then throughput back to
// back for 0.5 s; deletes the endpoints and the participant.
template <class Drain, class Send>
Result run_dds_hop(Result r, fdds::DomainParticipant* part, fdds::Publisher* pub, fdds::Subscriber* sub,
                   fdds::Topic* topic, fdds::DataWriter* writer, const std::vector<fdds::DataReader*>& dreaders,
                   int iterations, std::chrono::microseconds gap, Drain drain, Send send) {
  const int readers = static_cast<int>(dreaders.size());
  const auto until = SteadyClock::now() + std::chrono::seconds(10);
  fdds::PublicationMatchedStatus st;
  while (SteadyClock::now() < until) {
    writer->get_publication_matched_status(st);
    if (st.current_count >= readers) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  std::vector<std::vector<double>> lat(readers);
  for (auto& l : lat) l.reserve(iterations);
  std::vector<std::atomic<std::uint64_t>> seen(readers);
  std::atomic<bool> stop{false};
  std::atomic<bool> measuring{true};
  std::vector<std::thread> threads;
  for (int i = 0; i < readers; ++i)
    threads.emplace_back([&, i] {
      fdds::WaitSet ws;
      fdds::StatusCondition& cond = dreaders[i]->get_statuscondition();
      cond.set_enabled_statuses(fdds::StatusMask::data_available());
      ws.attach_condition(cond);
      fdds::ConditionSeq active;
      auto on_sample = [&](std::int64_t t_ns, std::uint64_t seq) {
        const std::int64_t t = now_ns();
        if (measuring.load() && lat[i].size() < lat[i].capacity()) lat[i].push_back(static_cast<double>(t - t_ns) * 1e-3);
        seen[i].store(seq + 1, std::memory_order_release);
      };
      while (!stop.load()) {
        ws.wait(active, eprosima::fastrtps::Duration_t(0, 100'000'000));
        drain(i, on_sample);
      }
    });
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  for (int i = 0; i < iterations; ++i) {
    if (!send(static_cast<std::uint64_t>(i))) {
      std::fprintf(stderr, "%s: message %d not sent\n", r.system.c_str(), i);
      break;
    }
    if (!wait_all(seen, static_cast<std::uint64_t>(i) + 1, 5.0)) {
      std::fprintf(stderr, "%s: message %d not delivered\n", r.system.c_str(), i);
      break;
    }
    std::this_thread::sleep_for(gap);
  }
  std::vector<double> all;
  for (auto& l : lat) all.insert(all.end(), l.begin(), l.end());
  summarize(std::move(all), r);
  measuring = false;
  const std::uint64_t base = static_cast<std::uint64_t>(iterations);
  std::uint64_t sent = 0;
  const auto t0 = SteadyClock::now();
  while (SteadyClock::now() - t0 < std::chrono::milliseconds(500))
    if (send(base + sent)) ++sent;
  std::uint64_t last = 0;
  const auto settle = SteadyClock::now() + std::chrono::seconds(2);
  while (SteadyClock::now() < settle) {  // keep-last: readers may skip some; wait until they go quiet
    std::uint64_t m = UINT64_MAX;
    for (auto& sn : seen) m = std::min<std::uint64_t>(m, sn.load());
    if (m >= base + sent || m == last) break;
    last = m;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  // Delivered = messages every reader took (keep-last may drop under overload, like latest readers).
  std::uint64_t delivered = UINT64_MAX;
  for (int i = 0; i < readers; ++i) delivered = std::min<std::uint64_t>(delivered, seen[i].load() - base);
  r.throughput_hz = static_cast<double>(delivered) / std::chrono::duration<double>(SteadyClock::now() - t0).count();
  stop = true;
  for (auto& t : threads) t.join();
  for (auto* d : dreaders) sub->delete_datareader(d);
  pub->delete_datawriter(writer);
  part->delete_publisher(pub);
  part->delete_subscriber(sub);
  part->delete_topic(topic);
  fdds::DomainParticipantFactory::get_instance()->delete_participant(part);
  return r;
}

Result bench_dds(std::size_t bytes, int readers, int iterations, std::chrono::microseconds gap) {
  Result r{"fastdds", bytes, readers};
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipant* part = host_local_participant(100);
  if (!part) {
    std::fprintf(stderr, "fastdds: cannot create participant\n");
    return r;
  }
  fdds::TypeSupport type(new PayloadType(bytes));
  type.register_type(part);
  fdds::Topic* topic = part->create_topic("rt/bench", type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  fdds::Publisher* pub = part->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  fdds::Subscriber* sub = part->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  fdds::DataWriterQos wq = fdds::DATAWRITER_QOS_DEFAULT;
  wq.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  wq.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  wq.history().depth = 4;
  wq.endpoint().history_memory_policy = eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
  if (bytes > 60000) wq.publish_mode().kind = fdds::ASYNCHRONOUS_PUBLISH_MODE;
  fdds::DataWriter* writer = pub->create_datawriter(topic, wq);
  fdds::DataReaderQos rq = fdds::DATAREADER_QOS_DEFAULT;
  rq.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  rq.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  rq.history().depth = 4;
  rq.endpoint().history_memory_policy = eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
  std::vector<fdds::DataReader*> dreaders;
  for (int i = 0; i < readers; ++i) dreaders.push_back(sub->create_datareader(topic, rq));
  if (!writer || std::find(dreaders.begin(), dreaders.end(), nullptr) != dreaders.end()) {
    std::fprintf(stderr, "fastdds: cannot create endpoints for %zu bytes\n", bytes);
    part->delete_contained_entities();
    factory->delete_participant(part);
    return r;
  }
  Payload msg;
  msg.data.assign(bytes, 0x5a);
  return run_dds_hop(
      r, part, pub, sub, topic, writer, dreaders, iterations, gap,
      [&, sample = std::vector<Payload>(dreaders.size())](int i, auto& on_sample) mutable {
        fdds::SampleInfo info;
        while (dreaders[i]->take_next_sample(&sample[i], &info) == ReturnCode_t::RETCODE_OK)
          if (info.valid_data) on_sample(sample[i].t_ns, sample[i].seq);
      },
      [&](std::uint64_t seq) {
        msg.seq = seq;
        msg.t_ns = now_ns();
        return writer->write(&msg);
      });
}

// ------------------------------------------- Fast DDS zero-copy (data-sharing + loans)
// Fast DDS's fastest documented mode for a same-host hop: a plain, bounded type, the
// writer's samples loaned from its data-sharing pool (DataWriter::loan_sample), readers
// taking loans into that pool (take() into a LoanableSequence, return_loan()); nothing is
// serialized or copied.
struct PlainHeader {  // the start of every plain sample; the payload bytes follow
  std::int64_t t_ns;
  std::uint64_t seq;
};

class PlainType final : public fdds::TopicDataType {
 public:
  explicit PlainType(std::size_t bytes) {
    setName("bench::msg::dds_::Plain_");
    // Fast DDS counts the 4-byte representation header in a plain type's size: a loaned
    // sample is m_typeSize - 4 bytes after it.
    m_typeSize = static_cast<std::uint32_t>(4 + sizeof(PlainHeader) + ((bytes + 7) / 8) * 8);
    m_isGetKeyDefined = false;
  }
  bool is_bounded() const override { return true; }
  bool is_plain() const override { return true; }
  // Only used off the data-sharing path (not in this benchmark): the raw bytes.
  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override {
    if (payload->max_size < m_typeSize) return false;
    payload->data[0] = 0, payload->data[1] = 1, payload->data[2] = 0, payload->data[3] = 0;
    std::memcpy(payload->data + 4, data, m_typeSize - 4);
    payload->length = m_typeSize;
    return true;
  }
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    if (payload->length < 4) return false;
    std::memcpy(data, payload->data + 4, std::min<std::size_t>(payload->length - 4, m_typeSize - 4));
    return true;
  }
  std::function<std::uint32_t()> getSerializedSizeProvider(void*) override {
    const std::uint32_t n = m_typeSize;
    return [n]() { return n; };
  }
  void* createData() override { return ::operator new(m_typeSize - 4, std::align_val_t(8)); }
  void deleteData(void* data) override { ::operator delete(data, std::align_val_t(8)); }
  bool getKey(void*, eprosima::fastrtps::rtps::InstanceHandle_t*, bool) override { return false; }
};

Result bench_dds_zero_copy(std::size_t bytes, int readers, int iterations, std::chrono::microseconds gap,
                           bool intraprocess) {
  Result r{intraprocess ? "fastdds-zc" : "fastdds-ds", bytes, readers};
  // Fast DDS's intra-process delivery hands the writer's change to the reader inside the
  // process; with it off, same-process endpoints take the data-sharing path as separate
  // processes do. Both are measured; the faster is the peer.
  eprosima::fastrtps::LibrarySettingsAttributes lib;
  lib.intraprocess_delivery = intraprocess ? eprosima::fastrtps::INTRAPROCESS_FULL : eprosima::fastrtps::INTRAPROCESS_OFF;
  eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(lib);
  struct Restore {
    ~Restore() {
      eprosima::fastrtps::LibrarySettingsAttributes full;
      eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(full);
    }
  } restore;
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipant* part = host_local_participant(101);
  if (!part) {
    std::fprintf(stderr, "fastdds-zc: cannot create participant\n");
    return r;
  }
  fdds::TypeSupport type(new PlainType(bytes));
  type.register_type(part);
  fdds::Topic* topic = part->create_topic("rt/bench_plain", type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  fdds::Publisher* pub = part->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  fdds::Subscriber* sub = part->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  fdds::DataWriterQos wq = fdds::DATAWRITER_QOS_DEFAULT;
  wq.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  wq.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
  wq.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  wq.history().depth = 4;
  wq.data_sharing().automatic();  // on for a plain type between endpoints on one host
  fdds::DataWriter* writer = pub->create_datawriter(topic, wq);
  fdds::DataReaderQos rq = fdds::DATAREADER_QOS_DEFAULT;
  rq.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  rq.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
  rq.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  rq.history().depth = 4;
  rq.data_sharing().automatic();
  std::vector<fdds::DataReader*> dreaders;
  for (int i = 0; i < readers; ++i) dreaders.push_back(sub->create_datareader(topic, rq));
  if (!writer || std::find(dreaders.begin(), dreaders.end(), nullptr) != dreaders.end()) {
    std::fprintf(stderr, "%s: cannot create endpoints for %zu bytes\n", r.system.c_str(), bytes);
    part->delete_contained_entities();
    factory->delete_participant(part);
    return r;
  }
  {  // fill the pool's samples once: payload contents are the application's work, not the hop's
    std::vector<void*> held;
    for (int k = 0; k < 16; ++k) {
      void* s = nullptr;
      if (writer->loan_sample(s) != ReturnCode_t::RETCODE_OK) break;
      std::memset(s, 0x5a, type->m_typeSize - 4);
      held.push_back(s);
    }
    for (void* s : held) writer->discard_loan(s);
  }
  std::atomic<int> not_loaned{0};
  auto send = [&](std::uint64_t seq) {
    void* s = nullptr;
    if (writer->loan_sample(s) != ReturnCode_t::RETCODE_OK) return false;
    auto* h = static_cast<PlainHeader*>(s);
    h->seq = seq;
    h->t_ns = now_ns();
    return writer->write(s);
  };
  // One sequence pair per reader thread.
  std::vector<fdds::LoanableSequence<PlainHeader>> samples(dreaders.size());
  std::vector<fdds::SampleInfoSeq> infos(dreaders.size());
  auto drain = [&](int i, auto& on_sample) {
    while (dreaders[i]->take(samples[i], infos[i]) == ReturnCode_t::RETCODE_OK) {
      if (samples[i].has_ownership()) not_loaned.fetch_add(1);  // a loan points into the writer's pool
      for (fdds::LoanableCollection::size_type k = 0; k < infos[i].length(); ++k)
        if (infos[i][k].valid_data) on_sample(samples[i][k].t_ns, samples[i][k].seq);
      dreaders[i]->return_loan(samples[i], infos[i]);
    }
  };
  r = run_dds_hop(r, part, pub, sub, topic, writer, dreaders, iterations, gap, drain, send);
  if (not_loaned.load() > 0) std::fprintf(stderr, "%s: %d takes were copies, not loans\n", r.system.c_str(), not_loaned.load());
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  bool quick = false;
  std::string json_file;
  int spin_us = 50;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--quick") quick = true;
    else if (a == "--json" && i + 1 < argc) json_file = argv[++i];
    else if (a == "--spin-us" && i + 1 < argc) spin_us = std::stoi(argv[++i]);
    else {
      std::fprintf(stderr, "usage: onestack_bench_hop [--quick] [--spin-us N] [--json FILE]\n");
      return 2;
    }
  }
  const int iterations = quick ? 200 : 2000;
  const auto gap = std::chrono::microseconds(200);
  std::vector<Result> results;
  std::printf("%-10s %9s %7s %11s %11s %14s\n", "system", "payload", "readers", "median_us", "p99_us", "throughput/s");
  for (std::size_t bytes : {std::size_t{64}, std::size_t{64} << 10, std::size_t{4} << 20})
    for (int readers : {1, 8}) {
      for (int sys = 0; sys < 4; ++sys) {
        const int dds_iterations = quick ? 100 : std::min(iterations, bytes > 1'000'000 ? 300 : 2000);
        Result r = sys == 0   ? bench_onestack(bytes, readers, iterations, spin_us, gap)
                   : sys == 1 ? bench_dds(bytes, readers, dds_iterations, gap)
                              : bench_dds_zero_copy(bytes, readers, iterations, gap, sys == 2);
        std::printf("%-10s %9zu %7d %11.2f %11.2f %14.0f\n", r.system.c_str(), r.bytes, r.readers, r.median_us, r.p99_us,
                    r.throughput_hz);
        std::fflush(stdout);
        results.push_back(r);
      }
    }
  if (!json_file.empty()) {
    std::ofstream out(json_file);
    out << "[\n";
    for (std::size_t i = 0; i < results.size(); ++i) {
      const auto& r = results[i];
      out << "  {\"system\": \"" << r.system << "\", \"bytes\": " << r.bytes << ", \"readers\": " << r.readers
          << ", \"median_us\": " << r.median_us << ", \"p99_us\": " << r.p99_us << ", \"throughput_hz\": "
          << r.throughput_hz << ", \"samples\": " << r.samples << "}" << (i + 1 < results.size() ? "," : "") << "\n";
    }
    out << "]\n";
  }
  return 0;
}
