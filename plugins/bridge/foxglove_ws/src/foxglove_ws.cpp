// The live view's server (docs/recording.md, "Live view"): the Foxglove WebSocket protocol
// (foxglove.websocket.v1) on Boost.Beast, loopback by default. It advertises the chosen
// topics in the DDS edge's forms (ros2msg schemas, CDR payloads: dds::EncodedTopic) and
// sends each subscriber the newest messages. The step only moves pointers; encoding and all
// socket work run on the server's own thread. A client that reads slowly gets the newest
// frame of each subscription, never a backlog, and never holds up the pipeline.
#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <functional>
#include <optional>
#include <random>
#include <sstream>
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
#include "operator_view.hpp"
#include "page_assets.hpp"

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
constexpr std::size_t kMaxClientMessage = 64 * 1024;   // a client's JSON request
constexpr std::size_t kMaxQueuedText = 1 << 20;        // a client that never reads its statuses is closed
constexpr auto kHandshakeTimeout = std::chrono::seconds(5);

// Text for a status: valid UTF-8 whatever the client sent (invalid bytes replaced).
std::string status_json(int level, const std::string& message) {
  return json{{"op", "status"}, {"level", level}, {"message", message}}.dump(-1, ' ', false,
                                                                           json::error_handler_t::replace);
}
std::string quote(const std::string& s, std::size_t n = 64) { return s.size() > n ? s.substr(0, n) + "..." : s; }

// The subprotocol list of an upgrade request holds ours as one of its comma-separated tokens.
bool offers_subprotocol(std::string_view list) {
  std::istringstream in{std::string(list)};
  for (std::string token; std::getline(in, token, ',');) {
    const auto b = token.find_first_not_of(" \t"), e = token.find_last_not_of(" \t");
    if (b != std::string::npos && token.substr(b, e - b + 1) == kSubprotocol) return true;
  }
  return false;
}

std::string host_part(std::string_view host);

struct Channel {
  enum class Kind { kCdr, kMap, kScene, kDiagnostics };
  std::uint32_t id = 0;
  Kind kind = Kind::kCdr;
  std::size_t topic = 0, form = 0;  // CDR: the topic (index) and which of its forms
  std::string name, schema_name;
  bool latched = false;  // a new subscriber gets the last message at once
};

struct Counters {
  std::atomic<std::uint64_t> connections{0}, refused{0}, bad_requests{0}, frames{0}, replaced{0}, failed{0}, io_errors{0};
  std::atomic<std::size_t> clients{0};
};

class Server;

// One client: its WebSocket, subscriptions and write queue. Binary frames are queued at most
// one per subscription (a newer one replaces the waiting one); control texts are bounded in
// bytes. Touched only on the server's thread.
class Session : public std::enable_shared_from_this<Session> {
 public:
  Session(tcp::socket socket, Server& server) : ws_(std::move(socket)), server_(server) {}
  void run();
  void send_text(std::string text);
  // The 13-byte header is this client's; the payload is shared by every client.
  void send_message(std::uint32_t sub, std::uint64_t time_ns, std::shared_ptr<const std::vector<std::uint8_t>> payload);
  std::optional<std::uint32_t> subscription(std::uint32_t channel) const {
    const auto it = by_channel_.find(channel);
    if (it == by_channel_.end()) return std::nullopt;
    return it->second;
  }
  bool open() const { return open_; }
  bool upgraded() const { return upgraded_; }
  void close();  // a Close frame (going away) when the WebSocket is up, then the socket
  void kill() {  // the socket at once
    open_ = false;
    beast::error_code ec;
    beast::get_lowest_layer(ws_).socket().shutdown(tcp::socket::shutdown_both, ec);
    beast::get_lowest_layer(ws_).socket().close(ec);
  }

 private:
  void on_request();
  void read();
  void on_text(const std::string& text);
  void on_binary(const std::string& data);
  void write();

  websocket::stream<beast::tcp_stream> ws_;
  Server& server_;
  beast::flat_buffer buffer_;
  std::optional<http::request_parser<http::empty_body>> parser_;
  http::request<http::empty_body> req_;  // the upgrade request, alive while accepting
  std::map<std::uint32_t, std::uint32_t> by_channel_;  // channel -> subscription id
  std::map<std::uint32_t, std::uint32_t> by_sub_;      // subscription id -> channel
  std::map<std::uint32_t, std::string> client_channels_;  // clientPublish: advertised id -> topic
  struct Frame {
    bool text = false;
    std::uint32_t sub = 0;  // binary: its subscription
    std::shared_ptr<const std::string> data;  // text
    std::array<std::uint8_t, 13> header{};    // binary
    std::shared_ptr<const std::vector<std::uint8_t>> payload;
  };
  std::deque<Frame> queue_;  // front() is being written while writing_
  std::size_t queued_text_ = 0;
  bool writing_ = false, open_ = false, upgraded_ = false, closing_ = false;
};

class Server {
 public:
  Server(const std::string& address, unsigned short port, std::size_t max_clients, Counters& counters)
      : acceptor_(ioc_), retry_(ioc_), tick_(ioc_), max_clients_(max_clients), counters_(counters) {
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
  Counters& counters() { return counters_; }
  bool stopping() const { return stopping_; }

  std::string server_info, advertise;  // sent to every client on connect
  std::vector<Channel> channels;
  std::vector<std::shared_ptr<Session>> sessions;  // WebSocket up
  bool page = false, client_publish = false;
  std::vector<std::string> hosts;    // Host names served besides loopback ones
  std::vector<std::string> origins;  // browser origins allowed besides the page's own
  bool host_allowed(const std::string& h) const {
    if (h == "127.0.0.1" || h == "localhost" || h == "::1") return true;
    return std::find(hosts.begin(), hosts.end(), h) != hosts.end();
  }
  // The page's own origin is http://<an allowed host>:<our port>.
  bool origin_allowed(const std::string& o) const {
    if (std::find(origins.begin(), origins.end(), o) != origins.end()) return true;
    const std::string prefix = "http://", suffix = ":" + std::to_string(port_);
    if (o.size() <= prefix.size() + suffix.size() || o.compare(0, prefix.size(), prefix) != 0 ||
        o.compare(o.size() - suffix.size(), suffix.size(), suffix) != 0)
      return false;
    return host_allowed(host_part(o.substr(prefix.size())));
  }
  // A subscription was made (channel, subscription id): a latched channel's last message.
  std::function<void(Session&, std::uint32_t, std::uint32_t)> on_subscribe;
  // A message the client published on its channel for the operator's requests: the status
  // to send back (level, text).
  std::function<std::pair<int, std::string>(std::string_view)> on_request;

  void accept() {
    acceptor_.async_accept([this](beast::error_code ec, tcp::socket socket) {
      if (stopping_ || ec == asio::error::operation_aborted) return;
      if (ec) {  // e.g. out of file descriptors: try again shortly, never give up
        counters_.io_errors.fetch_add(1, std::memory_order_relaxed);
        retry_.expires_after(std::chrono::milliseconds(200));
        retry_.async_wait([this](beast::error_code e) {
          if (!e) accept();
        });
        return;
      }
      counters_.connections.fetch_add(1, std::memory_order_relaxed);
      prune();
      // Handshakes in progress count too: slow or idle openers cannot pile up.
      if (all_.size() >= 2 * max_clients_) {
        counters_.refused.fetch_add(1, std::memory_order_relaxed);
        beast::error_code ignored;
        socket.close(ignored);
      } else {
        auto s = std::make_shared<Session>(std::move(socket), *this);
        all_.push_back(s);
        s->run();
      }
      accept();
    });
  }
  // Calls `f` every `period` on the server's thread until stop().
  void every(std::chrono::nanoseconds period, std::function<void()> f) {
    tick_fn_ = std::move(f);
    tick_period_ = period;
    schedule_tick();
  }
  // A WebSocket handshake is about to complete: is there room for one more client?
  bool room() {
    drop_closed();
    return !stopping_ && sessions.size() < max_clients_;
  }
  void add(std::shared_ptr<Session> s) {
    sessions.push_back(std::move(s));
    counters_.clients = sessions.size();
  }
  void drop_closed() {
    std::erase_if(sessions, [](const auto& s) { return !s->open(); });
    counters_.clients = sessions.size();
  }
  // Closes the acceptor and every connection, handshaking or not; handlers then run out.
  void stop() {
    stopping_ = true;
    beast::error_code ec;
    acceptor_.close(ec);
    retry_.cancel();
    tick_.cancel();
    prune();
    for (auto& w : all_)
      if (auto s = w.lock()) s->close();
    sessions.clear();
    counters_.clients = 0;
  }

 private:
  void prune() {
    std::erase_if(all_, [](const auto& w) { return w.expired(); });
  }
  void schedule_tick() {
    tick_.expires_after(tick_period_);
    tick_.async_wait([this](beast::error_code ec) {
      if (ec || stopping_) return;
      schedule_tick();  // first: a throwing tick must not end the ticking
      tick_fn_();
    });
  }
  asio::io_context ioc_;  // first: destroyed last, after everything that uses it
  tcp::acceptor acceptor_;
  asio::steady_timer retry_, tick_;
  std::function<void()> tick_fn_;
  std::chrono::nanoseconds tick_period_{0};
  std::vector<std::weak_ptr<Session>> all_;  // every connection, handshaking ones too
  unsigned short port_ = 0;
  std::size_t max_clients_;
  Counters& counters_;
  bool stopping_ = false;
};

void Session::run() {
  // The HTTP request first (headers only, small, in time): a WebSocket upgrade asking for
  // our subprotocol becomes a session; any other request gets a short plain answer.
  parser_.emplace();
  parser_->header_limit(16 * 1024);
  parser_->body_limit(0);
  beast::get_lowest_layer(ws_).expires_after(kHandshakeTimeout);
  http::async_read(ws_.next_layer(), buffer_, *parser_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
    if (ec) return self->kill();
    self->on_request();
  });
}

// The host part of a Host header ("127.0.0.1:8765" -> "127.0.0.1", "[::1]:8765" -> "::1").
std::string host_part(std::string_view host) {
  if (!host.empty() && host.front() == '[') {
    const auto end = host.find(']');
    return end == std::string_view::npos ? std::string() : std::string(host.substr(1, end - 1));
  }
  return std::string(host.substr(0, host.find(':')));
}

// Browsers send security headers only from us: the page's files and every other answer.
template <class Response>
void security_headers(Response& res) {
  res.set(http::field::cache_control, "no-store");
  res.set("X-Content-Type-Options", "nosniff");
  res.set("X-Frame-Options", "DENY");  // no page of another site wraps the operator's buttons
  res.set("Referrer-Policy", "no-referrer");
}

void Session::on_request() {
  const auto& req = parser_->get();
  auto plain = [self = shared_from_this(), version = req.version()](http::status status, std::string body) {
    auto res = std::make_shared<http::response<http::string_body>>(status, version);
    res->set(http::field::content_type, "text/plain; charset=utf-8");
    security_headers(*res);
    res->set("Content-Security-Policy", "default-src 'none'; frame-ancestors 'none'");
    res->keep_alive(false);
    res->body() = std::move(body);
    res->prepare_payload();
    http::async_write(self->ws_.next_layer(), *res, [self, res](beast::error_code, std::size_t) { self->kill(); });
  };
  // DNS rebinding: a name that resolves to this host must not make our pages and sockets
  // another site's. Only loopback names, the listen address and `allowed_hosts` are served.
  const std::string host(req[http::field::host]);
  if (!server_.host_allowed(host_part(host))) {
    server_.counters().refused.fetch_add(1, std::memory_order_relaxed);
    plain(http::status::forbidden, "Host '" + quote(host, 64) + "' is not served here (allowed_hosts)\n");
    return;
  }
  if (!websocket::is_upgrade(req)) {
    if (!server_.page) {
      plain(http::status::ok, "onestack live view: connect a Foxglove WebSocket client (foxglove.websocket.v1) here\n");
      return;
    }
    // The operator page: its three files, nothing else.
    std::string target(req.target());
    target = target.substr(0, target.find('?'));
    if (target == "/") target = "/index.html";
    const PageAsset* asset = find_page_asset(target);
    if (!asset || (req.method() != http::verb::get && req.method() != http::verb::head)) {
      plain(asset ? http::status::method_not_allowed : http::status::not_found,
            asset ? "GET or HEAD\n" : "not found (the operator page is at /)\n");
      return;
    }
    auto res = std::make_shared<http::response<http::string_body>>(http::status::ok, req.version());
    res->set(http::field::content_type, std::string(asset->content_type));
    security_headers(*res);
    // Scripts, styles and connections from this server only (the Host was checked above).
    const bool plain_host = !host.empty() && host.size() < 256 && std::all_of(host.begin(), host.end(), [](char c) {
      return std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == ':' || c == '-' || c == '[' || c == ']';
    });
    res->set("Content-Security-Policy",
             "default-src 'self'; img-src 'self' data:; frame-ancestors 'none'; connect-src 'self'" +
                 (plain_host ? " ws://" + host : std::string()));
    res->keep_alive(false);
    if (req.method() == http::verb::get) {
      res->body().assign(asset->body);
      res->prepare_payload();
    } else {
      res->content_length(asset->body.size());
    }
    http::async_write(ws_.next_layer(), *res, [self = shared_from_this(), res](beast::error_code, std::size_t) { self->kill(); });
    return;
  }
  // A browser says which page opens the socket: only ours (and `allowed_origins`). Clients
  // that are not browsers (Foxglove's desktop app, tools) send none and are served.
  if (const auto origin = req.find(http::field::origin); origin != req.end() && !server_.origin_allowed(std::string(origin->value()))) {
    server_.counters().refused.fetch_add(1, std::memory_order_relaxed);
    plain(http::status::forbidden, "Origin '" + quote(std::string(origin->value()), 64) + "' may not connect (allowed_origins)\n");
    return;
  }
  if (!offers_subprotocol(std::string(req[http::field::sec_websocket_protocol]))) {
    server_.counters().refused.fetch_add(1, std::memory_order_relaxed);
    plain(http::status::bad_request, std::string("the WebSocket subprotocol must be ") + kSubprotocol + "\n");
    return;
  }
  if (!server_.room()) {
    server_.counters().refused.fetch_add(1, std::memory_order_relaxed);
    plain(http::status::service_unavailable, "too many clients\n");
    return;
  }
  ws_.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
  ws_.set_option(websocket::stream_base::decorator(
      [](websocket::response_type& res) { res.set(http::field::sec_websocket_protocol, kSubprotocol); }));
  ws_.read_message_max(kMaxClientMessage);
  ws_.auto_fragment(false);  // one frame per message: a large costmap is not 256 writes
  beast::get_lowest_layer(ws_).expires_never();
  req_ = parser_->release();
  ws_.async_accept(req_, [self = shared_from_this()](beast::error_code ec) {
    if (ec) return self->kill();
    if (!self->server_.room()) {  // another handshake took the last place meanwhile
      self->server_.counters().refused.fetch_add(1, std::memory_order_relaxed);
      self->open_ = self->upgraded_ = true;
      self->send_text(status_json(2, "too many clients"));
      self->close();
      return;
    }
    self->open_ = self->upgraded_ = true;
    self->server_.add(self);
    self->send_text(self->server_.server_info);
    self->send_text(self->server_.advertise);
    self->buffer_.clear();
    self->read();
  });
}

void Session::close() {
  if (closing_) return;
  closing_ = true;
  if (!upgraded_ || !open_) return kill();
  open_ = false;
  queue_.erase(queue_.begin() + (writing_ ? 1 : 0), queue_.end());
  if (writing_) return;  // write()'s handler sees open_ false and closes
  ws_.async_close(websocket::close_code::going_away, [self = shared_from_this()](beast::error_code) { self->kill(); });
}

void Session::read() {
  ws_.async_read(buffer_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
    if (ec) {  // closed, reset, timed out, or a message above kMaxClientMessage
      if (ec == websocket::error::message_too_big) self->server_.counters().bad_requests.fetch_add(1);
      return self->kill();
    }
    if (self->ws_.got_text()) {
      self->on_text(beast::buffers_to_string(self->buffer_.data()));
    } else {
      self->on_binary(beast::buffers_to_string(self->buffer_.data()));
    }
    self->buffer_.consume(self->buffer_.size());
    if (self->open_) self->read();
  });
}

// subscribe / unsubscribe; one status per request that had problems, naming them.
void Session::on_text(const std::string& text) {
  std::vector<std::string> errors, warnings;
  const json j = json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object() || !j.contains("op") || !j["op"].is_string()) {
    errors.push_back("not a JSON object with an \"op\": " + quote(text));
  } else if (const std::string op = j["op"]; op == "subscribe") {
    if (!j.contains("subscriptions") || !j["subscriptions"].is_array()) errors.push_back("subscribe: no subscriptions array");
    else
      for (const auto& s : j["subscriptions"]) {
        if (!s.is_object() || !s.contains("id") || !s.contains("channelId") || !s["id"].is_number_unsigned() ||
            !s["channelId"].is_number_unsigned()) {
          errors.push_back("subscribe: each subscription needs unsigned id and channelId");
          continue;
        }
        const auto id = s["id"].get<std::uint64_t>(), ch = s["channelId"].get<std::uint64_t>();
        if (id > 0xFFFFFFFFu || ch == 0 || ch > server_.channels.size()) {
          errors.push_back("subscribe: no channel " + std::to_string(ch));
        } else if (by_sub_.count(static_cast<std::uint32_t>(id))) {
          errors.push_back("subscribe: subscription id " + std::to_string(id) + " is in use");
        } else if (by_channel_.count(static_cast<std::uint32_t>(ch))) {
          warnings.push_back("subscribe: channel " + std::to_string(ch) + " is already subscribed");
        } else {
          by_channel_[static_cast<std::uint32_t>(ch)] = static_cast<std::uint32_t>(id);
          by_sub_[static_cast<std::uint32_t>(id)] = static_cast<std::uint32_t>(ch);
          if (server_.on_subscribe) server_.on_subscribe(*this, static_cast<std::uint32_t>(ch), static_cast<std::uint32_t>(id));
        }
        if (errors.size() + warnings.size() >= 8) break;  // enough said
      }
  } else if (op == "unsubscribe") {
    if (!j.contains("subscriptionIds") || !j["subscriptionIds"].is_array()) {
      errors.push_back("unsubscribe: no subscriptionIds array");
    } else {
      for (const auto& s : j["subscriptionIds"]) {
        const auto it = s.is_number_unsigned() ? by_sub_.find(static_cast<std::uint32_t>(s.get<std::uint64_t>())) : by_sub_.end();
        if (it == by_sub_.end()) {
          if (warnings.size() < 8) warnings.push_back("unsubscribe: no subscription " + quote(s.dump(), 20));
          continue;
        }
        // Frames of it still waiting go too: its id may be reused for another channel.
        const std::uint32_t sub = it->first;
        std::erase_if(queue_, [&, first = writing_ ? &queue_.front() : nullptr](const Frame& f) {
          return &f != first && !f.text && f.sub == sub;
        });
        by_channel_.erase(it->second);
        by_sub_.erase(it);
      }
    }
  } else if (op == "advertise" && server_.client_publish) {
    // The page (or any client) announces the channel it publishes its requests on.
    if (!j.contains("channels") || !j["channels"].is_array()) errors.push_back("advertise: no channels array");
    else
      for (const auto& c : j["channels"]) {
        if (!c.is_object() || !c.contains("id") || !c["id"].is_number_unsigned() || c["id"].get<std::uint64_t>() > 0xFFFFFFFFu ||
            !c.contains("topic") || !c["topic"].is_string() || !c.contains("encoding") || !c["encoding"].is_string()) {
          errors.push_back("advertise: each channel needs an unsigned 32-bit id, a topic and an encoding");
        } else if (c["topic"] != kRequestChannel || c["encoding"] != "json") {
          errors.push_back("advertise: clients publish only JSON on " + std::string(kRequestChannel) + ", not '" +
                           quote(c["topic"].get<std::string>(), 48) + "' (" + quote(c["encoding"].get<std::string>(), 16) + ")");
        } else if (client_channels_.size() >= 8 && !client_channels_.count(c["id"].get<std::uint32_t>())) {
          errors.push_back("advertise: at most 8 channels per client");
        } else {
          client_channels_[c["id"].get<std::uint32_t>()] = c["topic"].get<std::string>();
        }
        if (errors.size() >= 8) break;
      }
  } else if (op == "unadvertise" && server_.client_publish) {
    if (!j.contains("channelIds") || !j["channelIds"].is_array()) errors.push_back("unadvertise: no channelIds array");
    else
      for (const auto& c : j["channelIds"])
        if (!c.is_number_unsigned() || c.get<std::uint64_t>() > 0xFFFFFFFFu ||
            client_channels_.erase(static_cast<std::uint32_t>(c.get<std::uint64_t>())) == 0) {
          if (warnings.size() < 8) warnings.push_back("unadvertise: no channel " + quote(c.dump(), 20));
        }
  } else {
    errors.push_back("unsupported op '" + quote(op, 32) + "' (this server offers subscribe, unsubscribe" +
                     (server_.client_publish ? ", advertise and unadvertise)" : " and unsubscribe)"));
  }
  if (!errors.empty()) server_.counters().bad_requests.fetch_add(1, std::memory_order_relaxed);
  auto joined = [](const std::vector<std::string>& v) {
    std::string s;
    for (const auto& e : v) s += (s.empty() ? "" : "; ") + e;
    return s;
  };
  if (!errors.empty()) send_text(status_json(2, joined(errors)));
  else if (!warnings.empty()) send_text(status_json(1, joined(warnings)));
}

// clientPublish's Client Message Data: opcode 1, the client's channel id (uint32 LE), payload.
void Session::on_binary(const std::string& data) {
  if (!server_.client_publish) {
    server_.counters().bad_requests.fetch_add(1, std::memory_order_relaxed);
    send_text(status_json(1, "binary client messages are not supported (no clientPublish capability)"));
    return;
  }
  if (data.size() < 5 || static_cast<std::uint8_t>(data[0]) != 0x01) {
    server_.counters().bad_requests.fetch_add(1, std::memory_order_relaxed);
    send_text(status_json(2, "a binary client message is opcode 1, a 4-byte channel id and the payload"));
    return;
  }
  std::uint32_t id = 0;
  for (int i = 0; i < 4; ++i) id |= static_cast<std::uint32_t>(static_cast<std::uint8_t>(data[1 + i])) << (8 * i);
  if (!client_channels_.count(id)) {
    server_.counters().bad_requests.fetch_add(1, std::memory_order_relaxed);
    send_text(status_json(2, "no client channel " + std::to_string(id) + " advertised"));
    return;
  }
  const auto [level, text] = server_.on_request(std::string_view(data).substr(5));
  if (level >= 2) server_.counters().bad_requests.fetch_add(1, std::memory_order_relaxed);
  send_text(status_json(level, text));
}

void Session::send_text(std::string text) {
  if (!open_) return;
  queued_text_ += text.size();
  if (queued_text_ > kMaxQueuedText) {  // it sends but never reads: let it go
    server_.counters().bad_requests.fetch_add(1, std::memory_order_relaxed);
    return kill();
  }
  Frame f;
  f.text = true;
  f.data = std::make_shared<const std::string>(std::move(text));
  queue_.push_back(std::move(f));
  if (!writing_) write();
}

void Session::send_message(std::uint32_t sub, std::uint64_t time_ns, std::shared_ptr<const std::vector<std::uint8_t>> payload) {
  if (!open_) return;
  Frame f;
  f.sub = sub;
  f.header[0] = 0x01;  // Message Data
  for (int i = 0; i < 4; ++i) f.header[1 + i] = static_cast<std::uint8_t>((sub >> (8 * i)) & 0xff);
  for (int i = 0; i < 8; ++i) f.header[5 + i] = static_cast<std::uint8_t>((time_ns >> (8 * i)) & 0xff);
  f.payload = std::move(payload);
  // One waiting frame per subscription: the newer replaces it (not the one being written).
  for (auto it = queue_.begin() + (writing_ ? 1 : 0); it != queue_.end(); ++it)
    if (!it->text && it->sub == sub) {
      *it = std::move(f);
      server_.counters().replaced.fetch_add(1, std::memory_order_relaxed);
      return;
    }
  queue_.push_back(std::move(f));
  if (!writing_) write();
}

void Session::write() {
  if (queue_.empty()) {
    writing_ = false;
    if (closing_ && upgraded_)
      ws_.async_close(websocket::close_code::going_away, [self = shared_from_this()](beast::error_code) { self->kill(); });
    return;
  }
  writing_ = true;
  const Frame& f = queue_.front();
  auto done = [self = shared_from_this()](beast::error_code ec, std::size_t) {
    const Frame& sent = self->queue_.front();
    if (sent.text) self->queued_text_ -= sent.data->size();
    else self->server_.counters().frames.fetch_add(1, std::memory_order_relaxed);
    self->queue_.pop_front();
    if (ec) return self->kill();
    self->write();
  };
  if (f.text) {
    ws_.text(true);
    ws_.async_write(asio::buffer(*f.data), std::move(done));
  } else {
    ws_.binary(true);
    const std::array<asio::const_buffer, 2> parts{asio::buffer(f.header), asio::buffer(*f.payload)};
    ws_.async_write(parts, std::move(done));
  }
}

}  // namespace

class FoxgloveWs final : public rt::Component {
 public:
  static rt::ParamSchema schema() {
    rt::ParamSchema s;
    s.add_string("address", "127.0.0.1", "listen address (loopback by default; another one exposes the stack's topics)")
        .add_int("port", 8765, "", "TCP port; 0: any free one (the status and the log say which)", 0, 65535)
        .add_string_list("topics", {}, "in-process topics offered in CDR; sensors/lidar/* stands for the lidar_count scans")
        .add_int("lidar_count", 1, "", "how many scans sensors/lidar/* stands for", 0, 64)
        .add_int("max_clients", 16, "", "WebSocket clients at once (as many more may be handshaking)", 1, 1024)
        .add_double("rate_hz", 100, "Hz", "how often the pipeline side hands messages over", 1, 2000)
        .add_bool("page", true, "serve the operator page at http://address:port/ and its three JSON channels")
        .add_string("vehicle", "", "vehicle file: the ego's footprint on the page; empty: the ego is drawn as an arrow")
        .add_string("objects", "prediction/objects", "object list the page shows (prediction/objects or perception/objects)")
        .add_double("scene_rate_hz", 10, "Hz", "how often the page's scene and diagnostics are refreshed", 1, 50)
        .add_string_list("commands", {},
                         "topics the page's requests are published on (operator/command, mission/request); each "
                         "topic has one writer, so not also taken in over DDS")
        .add_string("token", "", "the commands' token; empty: a random one per run, printed with the page's address")
        .add_string_list("allowed_hosts", {},
                         "Host names served besides 127.0.0.1, localhost, ::1 and the listen address (DNS rebinding)")
        .add_string_list("allowed_origins", {},
                         "browser origins that may open the WebSocket besides the page's own, e.g. "
                         "https://app.foxglove.dev")
        .add_bool("allow_remote_commands", false,
                  "take commands on a non-loopback address (the token then crosses the network in clear)");
    return s;
  }

  ~FoxgloveWs() override { shut_down(); }

  void configure(rt::Context& ctx) override {
    ctx_ = &ctx;
    const auto& p = ctx.params();
    page_ = p.get_bool("page");
    const auto names = dds::expand_topics(p.get<std::vector<std::string>>("topics"), p.get_int("lidar_count"));
    if (names.empty() && !page_) throw std::invalid_argument("topics: nothing to offer (and page: false)");
    for (std::size_t i = 0; i < names.size(); ++i) {
      try {
        // The newest of each topic is what a live view needs: held types keep one message.
        topics_.push_back(dds::make_encoded_topic(ctx, names[i], 4, 1));
      } catch (const std::invalid_argument& e) {
        throw std::invalid_argument("topics[" + std::to_string(i) + "]: " + e.what());
      }
    }
    if (page_) {
      const std::string objects = p.get_string("objects");
      if (objects != topics::kObjects && objects != topics::kPredictedObjects)
        throw std::invalid_argument("objects: '" + objects + "' is neither perception/objects nor prediction/objects");
      std::optional<vehicles::VehicleDescription> vehicle;
      if (const std::string v = p.get_string("vehicle"); !v.empty()) vehicle = vehicles::VehicleDescription::load(ctx.resolve_path(v));
      view_ = std::make_unique<OperatorView>(ctx, objects, std::move(vehicle));
    }
    const auto commands = p.get<std::vector<std::string>>("commands");
    for (std::size_t i = 0; i < commands.size(); ++i) {
      const std::string where = "commands[" + std::to_string(i) + "]: '" + commands[i] + "'";
      if (commands[i] == topics::kOperatorCommand && !command_out_) {
        command_out_ = ctx.writer<msgs::OperatorCommand>(topics::kOperatorCommand);
      } else if (commands[i] == topics::kMissionRequest && !mission_out_) {
        mission_out_ = ctx.writer<msgs::MissionRequest>(topics::kMissionRequest);
      } else {
        throw std::invalid_argument(where + (commands[i] == topics::kOperatorCommand || commands[i] == topics::kMissionRequest
                                                 ? " is named twice"
                                                 : " is neither operator/command nor mission/request"));
      }
    }
    token_ = p.get_string("token");
    if (!token_.empty() && token_.size() < 16) throw std::invalid_argument("token: at least 16 characters");
    if (token_.empty() && (command_out_ || mission_out_)) token_ = random_token();
    address_ = p.get_string("address");
    port_ = static_cast<unsigned short>(p.get_int("port"));
    max_clients_ = static_cast<std::size_t>(p.get_int("max_clients"));
    tick_ = std::chrono::nanoseconds(static_cast<std::int64_t>(1e9 / p.get_double("scene_rate_hz")));
    beast::error_code ec;
    const auto a = asio::ip::make_address(address_, ec);
    if (ec) throw std::invalid_argument("address: '" + address_ + "' is not an IP address");
    if (!a.is_loopback()) {
      if ((command_out_ || mission_out_) && !p.get_bool("allow_remote_commands"))
        throw std::invalid_argument("commands: on the non-loopback address " + address_ +
                                    " the token would cross the network in clear; set allow_remote_commands to accept that");
      ctx.log().warn("listening on {}: the stack's topics are readable from the network", address_);
    }
    hosts_ = p.get<std::vector<std::string>>("allowed_hosts");
    if (!a.is_unspecified()) hosts_.push_back(address_);
    origins_ = p.get<std::vector<std::string>>("allowed_origins");
    // Channels: one per form of each topic, ids from 1; then the page's JSON channels.
    json list = json::array();
    for (std::size_t t = 0; t < topics_.size(); ++t) {
      const auto* spec = topics::find_topic(topics_[t]->topic());
      for (std::size_t f = 0; f < topics_[t]->forms().size(); ++f) {
        const auto& form = topics_[t]->forms()[f];
        Channel c{static_cast<std::uint32_t>(channels_.size() + 1), Channel::Kind::kCdr, t, f, form.channel,
                  std::string(form.type->ros_name), spec && spec->latched};
        list.push_back({{"id", c.id}, {"topic", c.name}, {"encoding", "cdr"}, {"schemaName", c.schema_name},
                        {"schema", dds::ros2msg_schema(c.schema_name)}, {"schemaEncoding", "ros2msg"}});
        channels_.push_back(std::move(c));
      }
    }
    if (page_) {
      const std::pair<Channel::Kind, const char*> page_channels[] = {
          {Channel::Kind::kMap, kMapChannel}, {Channel::Kind::kScene, kSceneChannel}, {Channel::Kind::kDiagnostics, kDiagnosticsChannel}};
      for (const auto& [kind, name] : page_channels) {
        Channel c{static_cast<std::uint32_t>(channels_.size() + 1), kind, 0, 0, name,
                  std::string("onestack.operator.") + (kind == Channel::Kind::kMap ? "Map" : kind == Channel::Kind::kScene ? "Scene" : "Diagnostics"),
                  true};
        list.push_back({{"id", c.id}, {"topic", c.name}, {"encoding", "json"}, {"schemaName", c.schema_name},
                        {"schema", R"({"type":"object"})"}, {"schemaEncoding", "jsonschema"}});
        channels_.push_back(std::move(c));
      }
    }
    advertise_ = json{{"op", "advertise"}, {"channels", list}}.dump();
    const bool publish = command_out_ || mission_out_;
    server_info_ = json{{"op", "serverInfo"},
                        {"name", "onestack"},
                        {"capabilities", publish ? json::array({"clientPublish"}) : json::array()},
                        {"supportedEncodings", publish ? json::array({"json"}) : json::array()},
                        {"metadata", {{"operator_page", page_ ? "/" : ""}, {"request_channel", publish ? kRequestChannel : ""}}},
                        {"sessionId", std::to_string(std::chrono::system_clock::now().time_since_epoch().count())}}
                       .dump();
    pending_.resize(topics_.size());
    kept_cdr_.resize(topics_.size());
    kept_json_.resize(channels_.size());
    listen();  // a port in use fails the build of the pipeline, with the reason
    ctx.set_default_trigger(rt::Trigger::periodic(p.get_double("rate_hz")));
  }

  void start() override {
    {
      std::lock_guard l(requests_m_);
      requests_.clear();  // nothing accepted before a restart comes out after it
    }
    if (!server_) listen();  // a restart after stop()
    flush_posted_ = false;
    server_->accept();
    if (view_) server_->every(tick_, [this] { refresh_page(); });
    ran_out_ = false;
    thread_ = std::thread([this] { serve(); });
  }

  void step() override {
    last_step_.store(std::chrono::steady_clock::now().time_since_epoch().count(), std::memory_order_relaxed);
    bool any = false;
    {
      std::lock_guard l(m_);
      for (std::size_t t = 0; t < topics_.size(); ++t)
        while (auto d = topics_[t]->take()) {  // the newest wins: a live view shows the present
          pending_[t] = {std::move(d.msg), d.published};
          any = true;
        }
    }
    if (any && server_ && !flush_posted_.exchange(true)) asio::post(server_->ioc(), [this] { flush(); });
    // The page's requests, in the order they came (swapped into a kept deque: a step with
    // none allocates nothing).
    {
      std::lock_guard l(requests_m_);
      publishing_.swap(requests_);
    }
    for (auto& r : publishing_) {
      if (auto* c = std::get_if<msgs::OperatorCommand>(&r)) {
        c->stamp = ctx_->now();
        command_out_->publish(std::move(*c));
      } else if (auto* m = std::get_if<msgs::MissionRequest>(&r)) {
        m->stamp = ctx_->now();
        mission_out_->publish(std::move(*m));
      }
    }
    publishing_.clear();
    const rt::Time now = ctx_->now();
    if (now - last_report_ >= std::chrono::milliseconds(100)) report(now);
  }

  void stop() override {
    shut_down();
    {
      std::lock_guard l(requests_m_);
      requests_.clear();
    }
    last_step_.store(0, std::memory_order_relaxed);
    report(ctx_->now());
  }

 private:
  struct Newest {
    std::shared_ptr<const void> msg;
    rt::Time published{0};
  };
  struct Kept {  // a JSON channel's last payload
    std::shared_ptr<const std::vector<std::uint8_t>> payload;
    std::uint64_t time = 0;
  };
  static constexpr double kBurst = 8, kPerSecond = 4;
  static constexpr std::chrono::milliseconds kStepSilence{500};

  static std::string random_token() {
    std::random_device rd;  // the kernel's random source
    static constexpr char kHex[] = "0123456789abcdef";
    std::string t;
    for (int i = 0; i < 4; ++i) {
      const std::uint32_t v = rd();
      for (int k = 0; k < 8; k += 2) {
        t += kHex[(v >> (4 * k)) & 0xf];
        t += kHex[(v >> (4 * k + 4)) & 0xf];
      }
    }
    return t;  // 128 random bits as 32 hex digits
  }

  void listen() {
    server_ = std::make_unique<Server>(address_, port_, max_clients_, counters_);
    server_->channels = channels_;
    server_->advertise = advertise_;
    server_->server_info = server_info_;
    server_->page = page_;
    server_->hosts = hosts_;
    server_->origins = origins_;
    server_->client_publish = command_out_ || mission_out_;
    server_->on_subscribe = [this](Session& s, std::uint32_t channel, std::uint32_t sub) { send_kept(s, channel, sub); };
    server_->on_request = [this](std::string_view payload) { return take_request(payload); };
    url_ = "ws://" + address_ + ":" + std::to_string(server_->port());
    ctx_->log().info("Foxglove WebSocket server on {} ({} channels)", url_, channels_.size());
    const std::string page = "http://" + address_ + ":" + std::to_string(server_->port()) + "/";
    // Without the token the operator cannot command: at warn level, or on stderr when the
    // log level hides warnings.
    std::string line;
    if (page_ && !token_.empty()) line = "operator page: " + page + "#token=" + token_ + " (commands need this token)";
    else if (!token_.empty()) line = std::string("commands on ") + kRequestChannel + " need the token " + token_;
    if (line.empty()) {
      if (page_) ctx_->log().info("operator page: {} (view only: no commands configured)", page);
    } else if (ctx_->log().should_log(spdlog::level::warn)) {
      ctx_->log().warn("{}", line);
    } else {
      std::fprintf(stderr, "%s\n", line.c_str());
    }
  }

  void serve() {
    for (;;) {
      try {
        server_->ioc().run();
        break;
      } catch (const std::exception& e) {  // a handler's bug must not end the process
        counters_.io_errors.fetch_add(1, std::memory_order_relaxed);
        ctx_->log().error("live view: {}", e.what());
      }
    }
    std::lock_guard l(run_m_);
    ran_out_ = true;
    run_cv_.notify_all();
  }

  // Closes every connection (Close frames first), lets the handlers run out, then joins; a
  // connection that does not finish within a second is cut.
  void shut_down() {
    if (!server_) return;
    if (thread_.joinable()) {
      asio::post(server_->ioc(), [this] { server_->stop(); });
      std::unique_lock l(run_m_);
      if (!run_cv_.wait_for(l, std::chrono::seconds(1), [this] { return ran_out_; })) server_->ioc().stop();
      l.unlock();
      thread_.join();
    }
    server_.reset();  // kept_cdr_ stays: its readers delivered the latched messages already
  }

  std::shared_ptr<const std::vector<std::uint8_t>> encode(const Channel& c, const Newest& n) {
    auto payload = std::make_shared<std::vector<std::uint8_t>>();
    if (!topics_[c.topic]->encode(n.msg.get(), c.form, *payload)) {
      counters_.failed.fetch_add(1, std::memory_order_relaxed);
      return nullptr;
    }
    return payload;
  }
  static std::uint64_t wire_time(rt::Time t) { return static_cast<std::uint64_t>(std::max<std::int64_t>(t.count(), 0)); }

  // Server thread: the newest message of each topic to every subscriber of its forms,
  // encoded once and shared by all clients. A latched topic's last message is kept for
  // those who subscribe later.
  void flush() {
    flush_posted_ = false;
    {
      std::lock_guard l(m_);
      now_.resize(topics_.size());
      for (std::size_t t = 0; t < topics_.size(); ++t) now_[t] = std::exchange(pending_[t], Newest{});
    }
    server_->drop_closed();
    for (const auto& c : channels_) {
      if (c.kind != Channel::Kind::kCdr) continue;
      const Newest& n = now_[c.topic];
      if (!n.msg) continue;
      if (c.latched) kept_cdr_[c.topic] = n;
      bool wanted = false;
      for (const auto& s : server_->sessions) wanted |= s->subscription(c.id).has_value();
      if (!wanted) continue;
      const auto payload = encode(c, n);
      if (!payload) continue;
      for (const auto& s : server_->sessions)
        if (const auto sub = s->subscription(c.id)) s->send_message(*sub, wire_time(n.published), payload);
    }
    for (auto& n : now_) n = {};  // no message outlives the flush here (but the latched kept)
  }

  // Server thread, on a new subscription: a latched channel's last message at once.
  void send_kept(Session& s, std::uint32_t channel, std::uint32_t sub) {
    const Channel& c = channels_[channel - 1];
    if (!c.latched) return;
    if (c.kind == Channel::Kind::kCdr) {
      const Newest& n = kept_cdr_[c.topic];
      if (!n.msg) return;
      if (const auto payload = encode(c, n)) s.send_message(sub, wire_time(n.published), payload);
    } else if (const Kept& k = kept_json_[channel - 1]; k.payload) {
      s.send_message(sub, k.time, k.payload);
    }
  }

  // Server thread, every 1/scene_rate_hz: the page's channels from the newest messages.
  void refresh_page() {
    server_->drop_closed();
    const rt::Time now = ctx_->now();
    auto u = view_->poll(now);
    for (std::size_t i = 0; i < channels_.size(); ++i) {
      const Channel& c = channels_[i];
      std::optional<std::string>* text = c.kind == Channel::Kind::kMap      ? &u.map
                                         : c.kind == Channel::Kind::kScene  ? &u.scene
                                         : c.kind == Channel::Kind::kDiagnostics ? &u.diagnostics
                                                                                 : nullptr;
      if (!text || !*text) continue;
      auto payload = std::make_shared<const std::vector<std::uint8_t>>((*text)->begin(), (*text)->end());
      kept_json_[i] = {payload, wire_time(now)};
      for (const auto& s : server_->sessions)
        if (const auto sub = s->subscription(c.id)) s->send_message(*sub, wire_time(now), payload);
    }
  }

  // Server thread: a request the page published; the status it gets back.
  std::pair<int, std::string> take_request(std::string_view payload) {
    Parsed p = parse_request(payload, token_, "operator-page");
    if (!p.request) return refuse(p.error);
    std::string what;
    if (const auto* c = std::get_if<msgs::OperatorCommand>(&*p.request)) {
      if (!command_out_) return refuse("commands are not taken from the page here (its commands list lacks operator/command)");
      what = msgs::to_string(c->command);
    } else {
      const auto& m = std::get<msgs::MissionRequest>(*p.request);
      if (!mission_out_) return refuse("missions are not taken from the page here (its commands list lacks mission/request)");
      what = "mission " + m.mission_id + " (" + std::to_string(m.goals.size()) + " goals)";
    }
    // Published by the next step, so only while steps run (not while stopped, backing off
    // after a fault, or disabled).
    const auto since_step = std::chrono::steady_clock::now().time_since_epoch().count() - last_step_.load(std::memory_order_relaxed);
    if (last_step_.load(std::memory_order_relaxed) == 0 ||
        since_step > std::chrono::duration_cast<std::chrono::steady_clock::duration>(kStepSilence).count())
      return refuse("the live view is not stepping (stopped or faulted): nothing would be published");
    // At most kBurst at once and kPerSecond beyond: the consumers' queues (the guards', the
    // mission's) hold 8 and are read at 10 Hz, so nothing accepted is pushed out of them.
    const double now_s = std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
    budget_ = std::min(kBurst, budget_ + (now_s - budget_at_) * kPerSecond);
    budget_at_ = now_s;
    if (budget_ < 1.0) return refuse("busy: at most " + std::to_string(static_cast<int>(kPerSecond)) + " requests a second");
    {
      std::lock_guard l(requests_m_);
      requests_.push_back(std::move(*p.request));
    }
    budget_ -= 1.0;
    requests_accepted_.fetch_add(1, std::memory_order_relaxed);
    ctx_->log().info("operator page: {}", what);
    return {0, "accepted: " + what};
  }
  // Logged at most once a second (the count is in the status): anyone who can connect could
  // otherwise fill the log. The text has its control characters replaced.
  std::pair<int, std::string> refuse(std::string why) {
    const auto n = requests_refused_.fetch_add(1, std::memory_order_relaxed) + 1;
    const auto now = std::chrono::steady_clock::now();
    if (now - last_refusal_log_ >= std::chrono::seconds(1)) {
      std::string text = why;
      for (char& c : text)
        if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '?';
      ctx_->log().warn("operator page: request refused: {} ({} refused in all)", text, n);
      last_refusal_log_ = now;
    }
    return {2, "refused: " + why};
  }

  void report(rt::Time now) {
    last_report_ = now;
    std::vector<rt::KeyValue> values{{"url", url_},
                                     {"clients", std::to_string(counters_.clients.load())},
                                     {"connections", std::to_string(counters_.connections.load())},
                                     {"refused", std::to_string(counters_.refused.load())},
                                     {"bad_requests", std::to_string(counters_.bad_requests.load())},
                                     {"frames_sent", std::to_string(counters_.frames.load())},
                                     {"frames_replaced", std::to_string(counters_.replaced.load())},
                                     {"encode_failed", std::to_string(counters_.failed.load())},
                                     {"io_errors", std::to_string(counters_.io_errors.load())},
                                     {"requests_accepted", std::to_string(requests_accepted_.load())},
                                     {"requests_refused", std::to_string(requests_refused_.load())}};
    ctx_->status().report(rt::Level::kOk, "serving " + std::to_string(counters_.clients.load()) + " clients",
                          std::move(values));
  }

  rt::Context* ctx_ = nullptr;
  std::vector<std::unique_ptr<dds::EncodedTopic>> topics_;
  std::vector<Channel> channels_;
  std::string advertise_, server_info_, address_, url_, token_;
  unsigned short port_ = 0;
  std::size_t max_clients_ = 16;
  bool page_ = false;
  std::unique_ptr<OperatorView> view_;
  std::optional<rt::Writer<msgs::OperatorCommand>> command_out_;
  std::optional<rt::Writer<msgs::MissionRequest>> mission_out_;
  std::chrono::nanoseconds tick_{100'000'000};
  Counters counters_;
  std::unique_ptr<Server> server_;
  std::thread thread_;
  std::mutex m_, run_m_, requests_m_;
  std::condition_variable run_cv_;
  bool ran_out_ = false;
  std::vector<Newest> pending_;  // under m_
  std::vector<Newest> now_;      // the server thread's
  std::vector<Newest> kept_cdr_;  // the server thread's: latched topics' last message
  std::vector<Kept> kept_json_;   // the server thread's: by channel index
  std::deque<Request> requests_;  // under requests_m_
  std::deque<Request> publishing_;  // the step's
  std::atomic<std::uint64_t> requests_accepted_{0}, requests_refused_{0};
  std::atomic<std::int64_t> last_step_{0};  // steady clock, ns; 0: not stepping
  double budget_ = kBurst, budget_at_ = 0;   // the server thread's request budget
  std::chrono::steady_clock::time_point last_refusal_log_{};
  std::vector<std::string> hosts_, origins_;
  std::atomic<bool> flush_posted_{false};
  rt::Time last_report_{std::numeric_limits<std::int64_t>::min() / 2};
};

}  // namespace onestack::plugins::foxglove_ws

ONESTACK_PLUGIN("foxglove_ws",
                ONESTACK_COMPONENT(onestack::plugins::foxglove_ws::FoxgloveWs, "foxglove_ws", "generic",
                                   "Foxglove WebSocket server (foxglove.websocket.v1): the edge's topics live to "
                                   "Foxglove / Lichtblick"))
