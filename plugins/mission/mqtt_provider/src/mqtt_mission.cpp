// Mission provider over MQTT (docs/mission.md): JSON requests in on `request_topic`, every
// mission status out on `status_topic` (QoS 1, retained), refusals named. The provider's
// network thread connects and reconnects; libmosquitto's callbacks run on it and only fill a
// bounded inbox (`inbox` requests per step) that the component's step parses.
#include <mosquitto.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cstdlib>
#include <deque>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>

#include "mission_json.hpp"
#include "onestack/stages/mission_provider.hpp"

namespace onestack::plugins::mqtt_mission {
namespace rt = onestack::runtime;

namespace {
// mosquitto_lib_init/cleanup are process-wide: one count for every client of the plugin.
std::mutex lib_mutex;
int lib_users = 0;
void lib_acquire() {
  std::lock_guard l(lib_mutex);
  if (lib_users++ == 0) mosquitto_lib_init();
}
void lib_release() {
  std::lock_guard l(lib_mutex);
  if (--lib_users == 0) mosquitto_lib_cleanup();
}
bool has_wildcard(const std::string& t) { return t.find_first_of("+#") != std::string::npos; }
}  // namespace

class MqttMission final : public stages::MissionProviderStage {
  struct Incoming;

 public:
  static rt::ParamSchema schema() {
    rt::ParamSchema s;
    s.add_string("host", "127.0.0.1", "the broker's address")
        .add_int("port", 1883, "", "the broker's port", 1, 65535)
        .add_string("client_id", "onestack_mission", "MQTT client id (unique per broker)")
        .add_string("request_topic", "onestack/mission/request", "mission requests in (JSON)")
        .add_string("status_topic", "onestack/mission/status", "mission status out (JSON, retained)")
        .add_int("keepalive", 10, "s", "MQTT keep-alive", 5, 3600)
        .add_int("reconnect_min_s", 1, "s", "first delay before reconnecting", 1, 60)
        .add_int("reconnect_max_s", 5, "s", "longest delay between reconnects (doubling)", 1, 600)
        .add_string("username", "", "broker user (empty: anonymous)")
        .add_string("password_env", "", "environment variable holding the broker password")
        .add_int("max_goals", 64, "", "requests with more goals are refused", 1, 10000)
        .add_int("max_request_bytes", 65536, "B", "larger payloads are refused", 64, 16777216)
        .add_int("inbox", 16, "", "requests taken per step (10 Hz); more are refused. At most 16: mission/request holds 32 for the mission stage's 5 Hz", 1, 16)
        .add_double("warn_hold", 5, "s", "how long a refusal keeps the status at WARN", 0, 600);
    return s;
  }

  ~MqttMission() override { close(); }

  void configure(rt::Context& ctx) override {
    ctx_ = &ctx;
    const auto& p = ctx.params();
    host_ = p.get_string("host");
    port_ = static_cast<int>(p.get_int("port"));
    client_id_ = p.get_string("client_id");
    request_topic_ = p.get_string("request_topic");
    status_topic_ = p.get_string("status_topic");
    keepalive_ = static_cast<int>(p.get_int("keepalive"));
    reconnect_min_ = static_cast<unsigned>(p.get_int("reconnect_min_s"));
    reconnect_max_ = static_cast<unsigned>(p.get_int("reconnect_max_s"));
    limits_.max_goals = static_cast<std::size_t>(p.get_int("max_goals"));
    limits_.max_bytes = static_cast<std::size_t>(p.get_int("max_request_bytes"));
    inbox_limit_ = static_cast<std::size_t>(p.get_int("inbox"));
    warn_hold_ = rt::from_seconds(p.get_double("warn_hold"));
    if (host_.empty()) throw std::invalid_argument("host: empty");
    if (client_id_.empty() || client_id_.size() > 23 * 4) throw std::invalid_argument("client_id: empty or longer than 92 characters");
    if (request_topic_.empty()) throw std::invalid_argument("request_topic: empty");
    if (status_topic_.empty() || has_wildcard(status_topic_))
      throw std::invalid_argument("status_topic: '" + status_topic_ + "' is empty or holds a wildcard (+, #)");
    if (reconnect_max_ < reconnect_min_) throw std::invalid_argument("reconnect_max_s: below reconnect_min_s");
    if (mosquitto_sub_topic_check(request_topic_.c_str()) != MOSQ_ERR_SUCCESS)
      throw std::invalid_argument("request_topic: '" + request_topic_ + "' is not a valid MQTT topic filter");
    if (mosquitto_pub_topic_check(status_topic_.c_str()) != MOSQ_ERR_SUCCESS)
      throw std::invalid_argument("status_topic: '" + status_topic_ + "' is not a valid MQTT topic");
    bool loops = false;
    mosquitto_topic_matches_sub(request_topic_.c_str(), status_topic_.c_str(), &loops);
    if (loops)
      throw std::invalid_argument("request_topic: '" + request_topic_ + "' matches status_topic '" + status_topic_ +
                                  "': the provider would read its own statuses as requests");
    username_ = p.get_string("username");
    if (const auto env = p.get_string("password_env"); !env.empty()) {
      const char* v = std::getenv(env.c_str());
      if (!v) throw std::invalid_argument("password_env: the environment variable '" + env + "' is not set");
      password_ = v;
    }
    last_status_.state = msgs::MissionStatus::State::kIdle;
    last_status_.reason = "no mission yet";
  }

  void start() override {
    close();
    lib_acquire();
    lib_held_ = true;
    mosq_ = mosquitto_new(client_id_.c_str(), true, this);
    if (!mosq_) throw std::runtime_error("mosquitto_new failed: out of memory or a bad client_id");
    mosquitto_threaded_set(mosq_, true);  // the step publishes while the network thread runs
    if (!username_.empty() &&
        mosquitto_username_pw_set(mosq_, username_.c_str(), password_.empty() ? nullptr : password_.c_str()) != MOSQ_ERR_SUCCESS)
      throw std::runtime_error("username: refused by libmosquitto");
    mosquitto_connect_callback_set(mosq_, &MqttMission::on_connect);
    mosquitto_disconnect_callback_set(mosq_, &MqttMission::on_disconnect);
    mosquitto_message_callback_set(mosq_, &MqttMission::on_message);
    mosquitto_subscribe_callback_set(mosq_, &MqttMission::on_subscribe);
    stopping_ = false;
    network_ = std::thread([this] { network_loop(); });
  }

  void stop() override { close(); }

  void exchange(const stages::ProviderInputs& in, stages::ProviderOutputs& out) override {
    bool state_sent = false;
    for (const auto& s : in.statuses) {
      // A rejection answers one request; the retained status is the mission's own state.
      const bool rejection = s->state == msgs::MissionStatus::State::kRejected;
      if (!rejection) {
        last_status_ = *s;
        last_source_ = "stack";
        state_sent = true;
      }
      publish(status_json(*s, "stack"), !rejection);
    }
    std::deque<Incoming> inbox;
    std::size_t dropped = 0;
    bool republish = false;
    {
      std::lock_guard l(m_);
      inbox.swap(inbox_);
      dropped = dropped_;
      dropped_ = 0;
      republish = republish_;
      republish_ = false;
    }
    // After a (re)connect: the current status again, so a restarted broker holds it.
    if (republish && !state_sent) publish(status_json(last_status_, last_source_), true);
    if (dropped > 0) refuse("", std::to_string(dropped) + " request(s) dropped: more than " + std::to_string(inbox_limit_) +
                                    " arrived within one step", in.now);
    for (const auto& msg : inbox) {
      if (msg.bytes > limits_.max_bytes) {
        refuse("", "the request has " + std::to_string(msg.bytes) + " bytes, more than " + std::to_string(limits_.max_bytes), in.now);
        continue;
      }
      auto parsed = parse_request(msg.payload, limits_);
      if (!parsed.request) {
        refuse(parsed.mission_id, parsed.error, in.now);
        continue;
      }
      if (!parsed.request_id.empty()) {  // QoS 1 is at least once: a redelivered request is dropped
        if (std::find(seen_.begin(), seen_.end(), parsed.request_id) != seen_.end()) {
          ctx_->log().info("request '{}' delivered again: dropped", parsed.request_id);
          continue;
        }
        seen_[seen_next_++ % seen_.size()] = parsed.request_id;
      }
      ctx_->log().info("mission request '{}' from MQTT ({} goals)", parsed.request->mission_id, parsed.request->goals.size());
      out.requests.push_back(std::move(*parsed.request));
    }
    report(in.now);
  }

 private:
  static void on_connect(mosquitto* m, void* self, int rc) {
    auto* me = static_cast<MqttMission*>(self);
    if (rc != 0) {
      me->note_error(std::string("the broker refused the connection: ") + mosquitto_connack_string(rc));
      return;
    }
    const int sub = mosquitto_subscribe(m, nullptr, me->request_topic_.c_str(), 1);
    std::lock_guard l(me->m_);
    me->connected_ = true;
    me->republish_ = true;
    me->error_ = sub == MOSQ_ERR_SUCCESS ? "" : std::string("subscribing: ") + mosquitto_strerror(sub);
  }
  // The broker may refuse the subscription (an ACL): granted QoS 0x80.
  static void on_subscribe(mosquitto*, void* self, int, int count, const int* granted) {
    auto* me = static_cast<MqttMission*>(self);
    if (count >= 1 && granted[0] == 0x80) {
      std::lock_guard l(me->m_);
      me->error_ = "the broker refused the subscription to '" + me->request_topic_ + "'";
      me->subscribed_ = false;
    } else {
      std::lock_guard l(me->m_);
      me->subscribed_ = true;
    }
  }
  static void on_disconnect(mosquitto*, void* self, int rc) {
    auto* me = static_cast<MqttMission*>(self);
    std::lock_guard l(me->m_);
    me->connected_ = false;
    me->subscribed_ = false;
    if (rc != 0) me->error_ = "connection lost; reconnecting";
  }
  static void on_message(mosquitto*, void* self, const mosquitto_message* msg) {
    auto* me = static_cast<MqttMission*>(self);
    if (msg->retain) return;  // an old request left on the broker is not a new order
    std::lock_guard l(me->m_);
    if (me->inbox_.size() >= me->inbox_limit_) {
      ++me->dropped_;
      return;
    }
    const auto n = static_cast<std::size_t>(std::max(0, msg->payloadlen));
    // An oversized payload is not copied: its size is enough to refuse it.
    Incoming in{n > me->limits_.max_bytes || n == 0 ? std::string() : std::string(static_cast<const char*>(msg->payload), n), n};
    me->inbox_.push_back(std::move(in));
  }

  void note_error(std::string e) {
    std::lock_guard l(m_);
    error_ = std::move(e);
  }

  void publish(const std::string& json, bool retain) {
    if (!mosq_) return;
    {
      // Not connected: not queued (libmosquitto would hold every status of an outage and
      // replay them stale); the current status is republished on the next connect.
      std::lock_guard l(m_);
      if (!connected_) return;
    }
    const int rc = mosquitto_publish(mosq_, nullptr, status_topic_.c_str(), static_cast<int>(json.size()), json.data(), 1, retain);
    if (rc != MOSQ_ERR_SUCCESS && rc != MOSQ_ERR_NO_CONN)
      ctx_->log().warn("publishing the status on '{}': {}", status_topic_, mosquitto_strerror(rc));
  }

  void refuse(const std::string& id, const std::string& why, rt::Time now) {
    msgs::MissionStatus st;
    st.stamp = now;
    st.mission_id = id;
    st.state = msgs::MissionStatus::State::kRejected;
    st.reason = why;
    publish(status_json(st, "provider"), false);
    ctx_->log().warn("refused a request on '{}': {}", request_topic_, why);
    last_refusal_ = why;
    refusal_until_ = now + warn_hold_;
  }

  void report(rt::Time now) {
    bool connected = false, subscribed = false;
    std::string error;
    {
      std::lock_guard l(m_);
      connected = connected_;
      subscribed = subscribed_;
      error = error_;
    }
    const std::string where = host_ + ":" + std::to_string(port_);
    if (connected && !subscribed)
      ctx_->status().warn("connected to " + where + ", not subscribed" + (error.empty() ? "" : ": " + error));
    else if (!connected)
      ctx_->status().warn("not connected to the broker at " + where + (error.empty() ? "" : ": " + error));
    else if (now < refusal_until_)
      ctx_->status().warn("refused a request: " + last_refusal_);
    else
      ctx_->status().ok("connected to " + where);
  }

  // The network thread: connect, serve, and after any failure wait (doubling from
  // reconnect_min_s to reconnect_max_s) and reconnect, until stop. libmosquitto's own
  // loop_start does not retry when the very first connect fails (broker not up yet).
  void network_loop() {
    unsigned delay = reconnect_min_;
    // Non-blocking connects: a host that never answers cannot hold stop() for a TCP timeout.
    int rc = mosquitto_connect_async(mosq_, host_.c_str(), port_, keepalive_);
    while (!stopping_) {
      if (rc == MOSQ_ERR_SUCCESS) rc = mosquitto_loop(mosq_, 100, 1);
      if (rc == MOSQ_ERR_SUCCESS) {
        delay = reconnect_min_;
        continue;
      }
      if (stopping_) break;
      {
        std::lock_guard l(m_);
        connected_ = false;
        if (error_.empty() || rc != MOSQ_ERR_NO_CONN) error_ = mosquitto_strerror(rc) + std::string("; retrying");
      }
      for (unsigned i = 0; i < delay * 20 && !stopping_; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(50));
      delay = std::min(delay * 2, reconnect_max_);
      if (!stopping_) rc = mosquitto_reconnect_async(mosq_);
    }
  }

  void close() {
    stopping_ = true;
    if (mosq_) mosquitto_disconnect(mosq_);
    if (network_.joinable()) network_.join();
    if (mosq_) {
      mosquitto_destroy(mosq_);
      mosq_ = nullptr;
    }
    if (lib_held_) lib_release();
    lib_held_ = false;
    std::lock_guard l(m_);
    connected_ = false;
  }

  rt::Context* ctx_ = nullptr;
  std::string host_, client_id_, request_topic_, status_topic_, username_, password_;
  int port_ = 1883, keepalive_ = 10;
  unsigned reconnect_min_ = 1, reconnect_max_ = 5;
  ParseLimits limits_;
  std::size_t inbox_limit_ = 64;
  rt::Duration warn_hold_{0};

  mosquitto* mosq_ = nullptr;
  bool lib_held_ = false;
  std::atomic<bool> stopping_{false};
  std::thread network_;

  std::mutex m_;  // the network thread's callbacks against the step
  struct Incoming {
    std::string payload;
    std::size_t bytes = 0;
  };
  std::deque<Incoming> inbox_;
  std::size_t dropped_ = 0;
  bool connected_ = false, subscribed_ = false, republish_ = false;
  std::string error_;

  std::array<std::string, 64> seen_;  // the last request_ids taken
  std::size_t seen_next_ = 0;
  msgs::MissionStatus last_status_;
  std::string last_source_ = "provider";
  std::string last_refusal_;
  rt::Time refusal_until_{0};
};

}  // namespace onestack::plugins::mqtt_mission

ONESTACK_PLUGIN("mqtt_mission", ONESTACK_STAGE(onestack::plugins::mqtt_mission::MqttMission, "mqtt_mission",
                                                "mission requests in and status out as JSON over MQTT"))
