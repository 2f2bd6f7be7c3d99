// The live view's server (docs/recording.md, "Live view"): the Foxglove WebSocket protocol
// (foxglove.websocket.v1) on Boost.Beast, loopback by default. It advertises the chosen
// topics in the DDS edge's forms (ros2msg schemas, CDR payloads: dds::EncodedTopic) and
// sends each subscriber the newest messages. The step only moves pointers; encoding and all
// socket work run on the server's own thread, and a slow client loses its oldest frames,
// never the pipeline's time.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <limits>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <utility>  // before Boost 1.74's asio, which uses std::exchange without it

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <nlohmann/json.hpp>

#include "onestack/dds/encoded_topic.hpp"
#include "onestack/dds/schema.hpp"
#include "onestack/runtime/plugin.hpp"
#include "onestack/topics.hpp"

namespace onestack::plugins::foxglove_ws {
namespace rt = onestack::runtime;
namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;
using nlohmann::json;

namespace {

constexpr const char* kSubprotocol = "foxglove.websocket.v1";
constexpr std::size_t kMaxClientMessage = 64 * 1024;  // a client's JSON request

struct Channel {
  std::uint32_t id = 0;
  std::size_t topic = 0, form = 0;  // the topic (index) and which of its forms
  std::string name, schema_name;
};

struct Counters {
  std::atomic<std::uint64_t> connections{0}, refused{0}, bad_requests{0}, frames{0}, dropped{0}, failed{0};
  std::atomic<std::size_t> clients{0};
};

class Server;

// One client: its WebSocket, subscriptions and write queue, bounded in bytes (binary frames
// dropped oldest first, control messages never). Touched only on the server's thread.
class Session : public std::enable_shared_from_this<Session> {
 public:
  Session(tcp::socket socket, Server& server) : ws_(std::move(socket)), server_(server) {}
  void run();
  void send_text(std::string text) { enqueue(std::make_shared<const std::string>(std::move(text)), true); }
  void send_binary(std::shared_ptr<const std::string> frame) { enqueue(std::move(frame), false); }
  std::optional<std::uint32_t> subscription(std::uint32_t channel) const {
    const auto it = by_channel_.find(channel);
    if (it == by_channel_.end()) return std::nullopt;
    return it->second;
  }
  bool open() const { return open_; }
  void close() {
    open_ = false;
    beast::error_code ec;
    beast::get_lowest_layer(ws_).socket().close(ec);
  }

 private:
  void on_request();
  void read();
  void on_text(const std::string& text);
  void status(int level, const std::string& message) {
    send_text(json{{"op", "status"}, {"level", level}, {"message", message}}.dump());
  }
  void enqueue(std::shared_ptr<const std::string> data, bool text);
  void write();

  websocket::stream<beast::tcp_stream> ws_;
  Server& server_;
  beast::flat_buffer buffer_;
  http::request<http::string_body> req_;
  std::map<std::uint32_t, std::uint32_t> by_channel_;  // channel -> subscription id
  std::map<std::uint32_t, std::uint32_t> by_sub_;      // subscription id -> channel
  struct Frame {
    std::shared_ptr<const std::string> data;
    bool text;
  };
  std::deque<Frame> queue_;
  std::size_t queued_bytes_ = 0;
  bool writing_ = false, open_ = false;
};

class Server {
 public:
  Server(const std::string& address, unsigned short port, std::size_t client_queue, std::size_t max_clients,
         Counters& counters)
      : acceptor_(ioc_), client_queue_(client_queue), max_clients_(max_clients), counters_(counters) {
    beast::error_code ec;
    const auto addr = asio::ip::make_address(address, ec);
    if (ec) throw std::invalid_argument("address: '" + address + "' is not an IP address");
    const tcp::endpoint ep(addr, port);
    acceptor_.open(ep.protocol(), ec);
    if (!ec) acceptor_.set_option(asio::socket_base::reuse_address(true), ec);
    if (!ec) acceptor_.bind(ep, ec);
    if (!ec) acceptor_.listen(asio::socket_base::max_listen_connections, ec);
    if (ec) throw std::runtime_error("cannot listen on " + address + ":" + std::to_string(port) + ": " + ec.message());
    port_ = acceptor_.local_endpoint().port();
  }
  unsigned short port() const { return port_; }
  asio::io_context& ioc() { return ioc_; }
  std::size_t client_queue() const { return client_queue_; }
  Counters& counters() { return counters_; }

  std::string server_info, advertise;  // sent to every client on connect
  std::vector<Channel> channels;
  std::vector<std::shared_ptr<Session>> sessions;  // connected (WebSocket accepted)

  void accept() {
    acceptor_.async_accept([this](beast::error_code ec, tcp::socket socket) {
      if (ec) return;  // the acceptor was closed
      counters_.connections.fetch_add(1, std::memory_order_relaxed);
      std::make_shared<Session>(std::move(socket), *this)->run();
      accept();
    });
  }
  bool full() {
    drop_closed();
    return sessions.size() >= max_clients_;
  }
  void add(std::shared_ptr<Session> s) {
    sessions.push_back(std::move(s));
    counters_.clients = sessions.size();
  }
  void drop_closed() {
    std::erase_if(sessions, [](const auto& s) { return !s->open(); });
    counters_.clients = sessions.size();
  }
  void stop() {
    beast::error_code ec;
    acceptor_.close(ec);
    for (auto& s : sessions) s->close();
    sessions.clear();
    counters_.clients = 0;
  }

 private:
  asio::io_context ioc_;
  tcp::acceptor acceptor_;
  unsigned short port_ = 0;
  std::size_t client_queue_, max_clients_;
  Counters& counters_;
};

void Session::run() {
  // The HTTP request first: a WebSocket upgrade asking for our subprotocol becomes a
  // session; any other request gets a short plain answer and the connection closes.
  beast::get_lowest_layer(ws_).expires_after(std::chrono::seconds(10));
  http::async_read(ws_.next_layer(), buffer_, req_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
    if (ec) return;
    self->on_request();
  });
}

void Session::on_request() {
  auto plain = [self = shared_from_this()](http::status status, std::string body) {
    auto res = std::make_shared<http::response<http::string_body>>(status, self->req_.version());
    res->set(http::field::content_type, "text/plain; charset=utf-8");
    res->keep_alive(false);
    res->body() = std::move(body);
    res->prepare_payload();
    http::async_write(self->ws_.next_layer(), *res, [self, res](beast::error_code, std::size_t) { self->close(); });
  };
  if (!websocket::is_upgrade(req_)) {
    plain(http::status::ok, "onestack live view: connect a Foxglove WebSocket client (foxglove.websocket.v1) here\n");
    return;
  }
  const std::string protocols(req_[http::field::sec_websocket_protocol]);
  if (protocols.find(kSubprotocol) == std::string::npos) {
    server_.counters().refused.fetch_add(1, std::memory_order_relaxed);
    plain(http::status::bad_request, std::string("the WebSocket subprotocol must be ") + kSubprotocol + "\n");
    return;
  }
  if (server_.full()) {
    server_.counters().refused.fetch_add(1, std::memory_order_relaxed);
    plain(http::status::service_unavailable, "too many clients\n");
    return;
  }
  beast::get_lowest_layer(ws_).expires_never();
  ws_.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
  ws_.set_option(websocket::stream_base::decorator(
      [](websocket::response_type& res) { res.set(http::field::sec_websocket_protocol, kSubprotocol); }));
  ws_.read_message_max(kMaxClientMessage);
  ws_.async_accept(req_, [self = shared_from_this()](beast::error_code ec) {
    if (ec) return;
    self->open_ = true;
    self->server_.add(self);
    self->send_text(self->server_.server_info);
    self->send_text(self->server_.advertise);
    self->buffer_.clear();
    self->read();
  });
}

void Session::read() {
  ws_.async_read(buffer_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
    if (ec) {  // closed, reset, or a message above kMaxClientMessage
      self->open_ = false;
      if (ec == websocket::error::message_too_big) self->server_.counters().bad_requests.fetch_add(1);
      self->close();
      return;
    }
    if (self->ws_.got_text()) self->on_text(beast::buffers_to_string(self->buffer_.data()));
    else self->status(1, "binary client messages are not supported (no clientPublish capability)");
    self->buffer_.consume(self->buffer_.size());
    self->read();
  });
}

// subscribe / unsubscribe; anything else is answered with a status and ignored.
void Session::on_text(const std::string& text) {
  auto bad = [&](const std::string& why) {
    server_.counters().bad_requests.fetch_add(1, std::memory_order_relaxed);
    status(2, why);
  };
  const json j = json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object() || !j.contains("op") || !j["op"].is_string())
    return bad("not a JSON object with an \"op\": " + text.substr(0, 80));
  const std::string op = j["op"];
  if (op == "subscribe") {
    if (!j.contains("subscriptions") || !j["subscriptions"].is_array()) return bad("subscribe: no subscriptions array");
    for (const auto& s : j["subscriptions"]) {
      if (!s.is_object() || !s.contains("id") || !s.contains("channelId") || !s["id"].is_number_unsigned() ||
          !s["channelId"].is_number_unsigned()) {
        bad("subscribe: each subscription needs unsigned id and channelId");
        continue;
      }
      const auto id = s["id"].get<std::uint64_t>(), ch = s["channelId"].get<std::uint64_t>();
      if (id > 0xFFFFFFFFu || ch == 0 || ch > server_.channels.size()) {
        bad("subscribe: no channel " + std::to_string(ch));
        continue;
      }
      if (by_sub_.count(static_cast<std::uint32_t>(id))) {
        bad("subscribe: subscription id " + std::to_string(id) + " is in use");
        continue;
      }
      if (auto old = by_channel_.find(static_cast<std::uint32_t>(ch)); old != by_channel_.end()) by_sub_.erase(old->second);
      by_channel_[static_cast<std::uint32_t>(ch)] = static_cast<std::uint32_t>(id);
      by_sub_[static_cast<std::uint32_t>(id)] = static_cast<std::uint32_t>(ch);
    }
    return;
  }
  if (op == "unsubscribe") {
    if (!j.contains("subscriptionIds") || !j["subscriptionIds"].is_array()) return bad("unsubscribe: no subscriptionIds array");
    for (const auto& s : j["subscriptionIds"]) {
      if (!s.is_number_unsigned()) continue;
      const auto it = by_sub_.find(static_cast<std::uint32_t>(s.get<std::uint64_t>()));
      if (it == by_sub_.end()) continue;
      by_channel_.erase(it->second);
      by_sub_.erase(it);
    }
    return;
  }
  bad("unsupported op '" + op + "' (this server offers subscribe and unsubscribe)");
}

void Session::enqueue(std::shared_ptr<const std::string> data, bool text) {
  if (!open_) return;
  queued_bytes_ += data->size();
  queue_.push_back({std::move(data), text});
  // Over the budget: the oldest binary frames go (not the one being written).
  for (auto it = queue_.begin() + (writing_ ? 1 : 0); queued_bytes_ > server_.client_queue() && it != queue_.end();) {
    if (it->text || std::next(it) == queue_.end()) {
      ++it;
      continue;
    }
    queued_bytes_ -= it->data->size();
    it = queue_.erase(it);
    server_.counters().dropped.fetch_add(1, std::memory_order_relaxed);
  }
  if (!writing_) write();
}

void Session::write() {
  if (queue_.empty() || !open_) {
    writing_ = false;
    return;
  }
  writing_ = true;
  const Frame& f = queue_.front();
  ws_.text(f.text);
  ws_.async_write(asio::buffer(*f.data), [self = shared_from_this()](beast::error_code ec, std::size_t) {
    self->queued_bytes_ -= self->queue_.front().data->size();
    self->queue_.pop_front();
    if (ec) {
      self->close();
      return;
    }
    self->write();
  });
}

}  // namespace

class FoxgloveWs final : public rt::Component {
 public:
  static rt::ParamSchema schema() {
    rt::ParamSchema s;
    s.add_string("address", "127.0.0.1", "listen address (loopback by default; another one exposes the stack's topics)")
        .add_int("port", 8765, "", "TCP port; 0: any free one (the status and the log say which)", 0, 65535)
        .add_string_list("topics", {}, "in-process topics offered; sensors/lidar/* stands for the lidar_count scans")
        .add_int("lidar_count", 1, "", "how many scans sensors/lidar/* stands for", 0, 64)
        .add_int("client_queue", 16, "MiB", "per client: frames waiting to be sent; beyond it the oldest go", 1, 4096)
        .add_int("max_clients", 16, "", "connections at once", 1, 1024)
        .add_double("rate_hz", 100, "Hz", "how often the pipeline side hands messages over", 1, 2000);
    return s;
  }

  ~FoxgloveWs() override { stop_thread(); }

  void configure(rt::Context& ctx) override {
    ctx_ = &ctx;
    const auto& p = ctx.params();
    std::vector<std::string> names;
    for (const auto& n : p.get<std::vector<std::string>>("topics")) {
      if (n == std::string(topics::kLidarPrefix) + "*")
        for (std::int64_t i = 0; i < p.get_int("lidar_count"); ++i) names.push_back(topics::kLidarPrefix + std::to_string(i));
      else names.push_back(n);
    }
    if (names.empty()) throw std::invalid_argument("topics: nothing to offer");
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (std::count(names.begin(), names.end(), names[i]) > 1)
        throw std::invalid_argument("topics: '" + names[i] + "' is named twice");
      try {
        // The newest of each topic is what a live view needs: held types keep one message.
        topics_.push_back(dds::make_encoded_topic(ctx, names[i], 4, 1));
      } catch (const std::invalid_argument& e) {
        throw std::invalid_argument("topics[" + std::to_string(i) + "]: " + e.what());
      }
    }
    const std::string address = p.get_string("address");
    server_ = std::make_unique<Server>(address, static_cast<unsigned short>(p.get_int("port")),
                                       static_cast<std::size_t>(p.get_int("client_queue")) << 20,
                                       static_cast<std::size_t>(p.get_int("max_clients")), counters_);
    if (const auto a = asio::ip::make_address(address); !a.is_loopback())
      ctx.log().warn("listening on {}: the stack's topics are readable from the network", address);
    // Channels: one per form of each topic, ids from 1.
    json channels = json::array();
    for (std::size_t t = 0; t < topics_.size(); ++t)
      for (std::size_t f = 0; f < topics_[t]->forms().size(); ++f) {
        const auto& form = topics_[t]->forms()[f];
        Channel c{static_cast<std::uint32_t>(server_->channels.size() + 1), t, f, form.channel, std::string(form.type->ros_name)};
        channels.push_back({{"id", c.id}, {"topic", c.name}, {"encoding", "cdr"}, {"schemaName", c.schema_name},
                            {"schema", dds::ros2msg_schema(c.schema_name)}, {"schemaEncoding", "ros2msg"}});
        server_->channels.push_back(std::move(c));
      }
    server_->advertise = json{{"op", "advertise"}, {"channels", channels}}.dump();
    server_->server_info = json{{"op", "serverInfo"}, {"name", "onestack"}, {"capabilities", json::array()},
                                {"supportedEncodings", json::array()}, {"metadata", json::object()},
                                {"sessionId", std::to_string(std::chrono::system_clock::now().time_since_epoch().count())}}
                               .dump();
    pending_.resize(topics_.size());
    ctx.set_default_trigger(rt::Trigger::periodic(p.get_double("rate_hz")));
    ctx.log().info("Foxglove WebSocket server on ws://{}:{} ({} channels)", address, server_->port(),
                   server_->channels.size());
  }

  void start() override {
    server_->accept();
    thread_ = std::thread([this] { server_->ioc().run(); });
  }

  void step() override {
    bool any = false;
    {
      std::lock_guard l(m_);
      for (std::size_t t = 0; t < topics_.size(); ++t)
        while (auto d = topics_[t]->take()) {  // the newest wins: a live view shows the present
          pending_[t] = {std::move(d.msg), d.published};
          any = true;
        }
    }
    if (any && !flush_posted_.exchange(true)) asio::post(server_->ioc(), [this] { flush(); });
    const rt::Time now = ctx_->now();
    if (now - last_report_ >= std::chrono::milliseconds(100)) report(now);
  }

  void stop() override {
    stop_thread();
    report(ctx_->now());
  }

 private:
  struct Newest {
    std::shared_ptr<const void> msg;
    rt::Time published{0};
  };

  // Server thread: the newest message of each topic to every subscriber of its forms.
  void flush() {
    flush_posted_ = false;
    std::vector<Newest> now(topics_.size());
    {
      std::lock_guard l(m_);
      for (std::size_t t = 0; t < topics_.size(); ++t) now[t] = std::move(pending_[t]), pending_[t] = {};
    }
    server_->drop_closed();
    for (const auto& c : server_->channels) {
      const Newest& n = now[c.topic];
      if (!n.msg) continue;
      bool wanted = false;
      for (const auto& s : server_->sessions) wanted |= s->subscription(c.id).has_value();
      if (!wanted) continue;
      if (!topics_[c.topic]->encode(n.msg.get(), c.form, cdr_)) {
        counters_.failed.fetch_add(1, std::memory_order_relaxed);
        continue;
      }
      const auto t = static_cast<std::uint64_t>(std::max<std::int64_t>(n.published.count(), 0));
      for (const auto& s : server_->sessions) {
        const auto sub = s->subscription(c.id);
        if (!sub) continue;
        auto frame = std::make_shared<std::string>(1 + 4 + 8 + cdr_.size(), '\0');
        auto* b = reinterpret_cast<unsigned char*>(frame->data());
        b[0] = 0x01;  // Message Data
        for (int i = 0; i < 4; ++i) b[1 + i] = static_cast<unsigned char>((*sub >> (8 * i)) & 0xff);
        for (int i = 0; i < 8; ++i) b[5 + i] = static_cast<unsigned char>((t >> (8 * i)) & 0xff);
        std::copy(cdr_.begin(), cdr_.end(), b + 13);
        s->send_binary(std::move(frame));
        counters_.frames.fetch_add(1, std::memory_order_relaxed);
      }
    }
  }

  void stop_thread() {
    if (!server_) return;
    if (thread_.joinable()) {
      asio::post(server_->ioc(), [this] { server_->stop(); });
      // Sessions end when their sockets close; the io context then runs out of work.
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      server_->ioc().stop();
      thread_.join();
    }
  }

  void report(rt::Time now) {
    last_report_ = now;
    std::vector<rt::KeyValue> values{
        {"url", "ws://" + ctx_->params().get_string("address") + ":" + std::to_string(server_->port())},
        {"clients", std::to_string(counters_.clients.load())},
        {"connections", std::to_string(counters_.connections.load())},
        {"refused", std::to_string(counters_.refused.load())},
        {"bad_requests", std::to_string(counters_.bad_requests.load())},
        {"frames_sent", std::to_string(counters_.frames.load())},
        {"frames_dropped", std::to_string(counters_.dropped.load())},
        {"encode_failed", std::to_string(counters_.failed.load())}};
    ctx_->status().report(rt::Level::kOk, "serving " + std::to_string(counters_.clients.load()) + " clients",
                          std::move(values));
  }

  rt::Context* ctx_ = nullptr;
  std::vector<std::unique_ptr<dds::EncodedTopic>> topics_;
  Counters counters_;
  std::unique_ptr<Server> server_;
  std::thread thread_;
  std::mutex m_;
  std::vector<Newest> pending_;  // under m_
  std::atomic<bool> flush_posted_{false};
  std::vector<std::uint8_t> cdr_;  // the server thread's
  rt::Time last_report_{std::numeric_limits<std::int64_t>::min() / 2};
};

}  // namespace onestack::plugins::foxglove_ws

ONESTACK_PLUGIN("foxglove_ws",
                ONESTACK_COMPONENT(onestack::plugins::foxglove_ws::FoxgloveWs, "foxglove_ws", "generic",
                                   "Foxglove WebSocket server (foxglove.websocket.v1): the edge's topics live to "
                                   "Foxglove / Lichtblick"))
