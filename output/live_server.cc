#include "output/live_server.h"

// websocketpp 0.8.2 over standalone asio (Debian's libwebsocketpp-dev, libasio-dev), no TLS.
#define ASIO_STANDALONE
#include <spdlog/spdlog.h>

#include <algorithm>
#include <atomic>
#include <deque>
#include <future>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <thread>
#include <websocketpp/config/asio_no_tls.hpp>
#include <websocketpp/server.hpp>

#include "output/foxglove_protocol.h"

namespace otaform::output {
namespace {

using WsServer = websocketpp::server<websocketpp::config::asio>;
using websocketpp::connection_hdl;
using Milliseconds = std::chrono::milliseconds;

/// How often the server thread hands queued frames to sockets that were full.
constexpr long kPumpPeriodMs = 5;
/// The largest text message read from a client (subscribe lists are small).
constexpr std::size_t kMaxClientMessageBytes = std::size_t{1} << 20;

std::string listen_error(std::uint16_t port, const std::string& why) {
  return "cannot serve the live view on TCP port " + std::to_string(port) + ": " + why +
         "; expected a free port (--live 0 takes any free one)";
}

/// A channel as the server knows it (ids are reused only for the very same channel).
struct KnownChannel {
  std::string topic;
  std::string schema_name;
  std::string schema;
  bool operator==(const KnownChannel& o) const {
    return topic == o.topic && schema_name == o.schema_name && schema == o.schema;
  }
};

/// What the run loop hands the server thread: a run that begins, or an instant's messages.
struct Update {
  std::optional<std::vector<KnownChannel>> run;
  std::vector<TopicMessage> messages;
  std::size_t bytes = 0;
};

/// A frame queued for one client.
struct Frame {
  std::string bytes;
  bool binary = false;
  std::uint32_t subscription = 0;  ///< binary frames: the subscription it belongs to
};

struct Client {
  std::string name;                                        ///< remote endpoint
  std::map<std::uint32_t, std::uint32_t> channel_of;       ///< subscription id -> channel id
  std::map<std::uint32_t, std::uint32_t> subscription_of;  ///< channel id -> subscription id
  std::deque<Frame> queue;
  std::size_t queued_bytes = 0;
  std::uint64_t dropped = 0;
};

struct Latest {
  std::uint64_t log_time_ns = 0;
  std::shared_ptr<const std::string> payload;
};

}  // namespace

class LiveServer::Impl {
 public:
  Impl(std::uint16_t port, std::string name, LiveServerLimits limits)
      : name_(std::move(name)), limits_(limits) {
    server_.clear_access_channels(websocketpp::log::alevel::all);
    server_.clear_error_channels(websocketpp::log::elevel::all);
    server_.set_max_message_size(kMaxClientMessageBytes);
    server_.init_asio();
    server_.set_reuse_addr(true);
    server_.set_socket_init_handler([](const connection_hdl&, asio::ip::tcp::socket& s) {
      asio::error_code ignored;
      s.set_option(asio::ip::tcp::no_delay(true), ignored);
    });
    server_.set_validate_handler([this](const connection_hdl& h) {
      bool valid = false;
      guarded([&] { valid = validate(h); });
      return valid;
    });
    server_.set_http_handler([this](const connection_hdl& h) { guarded([&] { answer_http(h); }); });
    server_.set_open_handler([this](const connection_hdl& h) { guarded([&] { open(h); }); });
    server_.set_close_handler([this](const connection_hdl& h) { gone(h); });
    server_.set_fail_handler([this](const connection_hdl& h) { gone(h); });
    server_.set_message_handler([this](const connection_hdl& h, const WsServer::message_ptr& m) {
      guarded([&] { receive(h, m); });
    });
    std::error_code ec;
    server_.listen(asio::ip::tcp::endpoint(asio::ip::tcp::v4(), port), ec);
    if (ec) throw LiveServerError(listen_error(port, ec.message()));
    asio::error_code local_ec;
    port_ = server_.get_local_endpoint(local_ec).port();
    server_.start_accept(ec);
    if (ec) throw LiveServerError(listen_error(port, ec.message()));
    session_ = std::to_string(std::chrono::duration_cast<Milliseconds>(
                                  std::chrono::system_clock::now().time_since_epoch())
                                  .count());
    thread_ = std::thread([this] { serve(); });
  }

  ~Impl() { close(Milliseconds(3000)); }

  std::uint16_t port() const { return port_; }

  void begin_run(const RunTopics& topics) {
    Update u;
    u.run.emplace();
    for (const TopicChannel& c : topics.channels()) {
      u.run->push_back({c.topic, topics.schemas()[c.schema].name, topics.schemas()[c.schema].data});
    }
    push(std::move(u));
  }

  void publish(std::vector<TopicMessage> messages) {
    Update u;
    for (const TopicMessage& m : messages) u.bytes += m.data.size();
    u.messages = std::move(messages);
    push(std::move(u));
  }

  void close(Milliseconds timeout) {
    if (closed_.exchange(true) || !thread_.joinable()) return;
    asio::post(server_.get_io_service(), [this] { guarded([&] { shut_down(); }); });
    if (stopped_.wait_for(timeout) != std::future_status::ready) {
      asio::post(server_.get_io_service(), [this] { server_.stop(); });
    }
    thread_.join();
    if (dropped_ > 0) {
      spdlog::warn("live view: {} messages dropped for clients that did not keep up",
                   dropped_.load());
    }
  }

  Stats stats() const { return {clients_count_, connections_, sent_, dropped_}; }

 private:
  void serve() {
    try {
      server_.run();
    } catch (const std::exception& e) {
      spdlog::error("live view: the server stopped: {}", e.what());
    }
    done_.set_value();
  }

  /// A handler's body: nothing escapes into websocketpp (a failure is logged, the server goes on).
  template <class F>
  void guarded(F&& body) {
    try {
      body();
    } catch (const std::exception& e) {
      spdlog::warn("live view: {}", e.what());
    }
  }

  // --- the run loop's side ---------------------------------------------------------------
  void push(Update u) {
    std::lock_guard<std::mutex> lock(inbox_mutex_);
    inbox_bytes_ += u.bytes;
    inbox_.push_back(std::move(u));
    // The server thread is behind: the oldest instants go (never a run's channels).
    while (inbox_bytes_ > limits_.pending_bytes) {
      const auto oldest = std::find_if(inbox_.begin(), inbox_.end(),
                                       [](const Update& x) { return !x.run && x.bytes > 0; });
      if (oldest == inbox_.end()) break;
      inbox_bytes_ -= oldest->bytes;
      dropped_ += oldest->messages.size();
      inbox_.erase(oldest);
    }
    if (!drain_posted_) {
      drain_posted_ = true;
      asio::post(server_.get_io_service(), [this] { guarded([&] { drain(); }); });
    }
  }

  // --- the server thread's side ----------------------------------------------------------
  void drain() {
    std::deque<Update> updates;
    {
      std::lock_guard<std::mutex> lock(inbox_mutex_);
      updates.swap(inbox_);
      inbox_bytes_ = 0;
      drain_posted_ = false;
    }
    for (Update& u : updates) {
      if (u.run) start_run(*u.run);
      for (TopicMessage& m : u.messages) dispatch(m);
    }
    pump_all();
  }

  /// The channel ids of `channels`: a known one keeps its id, a new one gets the next.
  std::vector<std::uint32_t> ids_of(const std::vector<KnownChannel>& channels) {
    std::vector<std::uint32_t> ids;
    for (const KnownChannel& c : channels) {
      auto it = std::find(known_.begin(), known_.end(), c);
      if (it == known_.end()) it = known_.insert(known_.end(), c);
      ids.push_back(static_cast<std::uint32_t>(it - known_.begin()) + 1);
    }
    return ids;
  }

  std::vector<foxglove::Channel> described(const std::set<std::uint32_t>& ids) const {
    std::vector<foxglove::Channel> out;
    for (const std::uint32_t id : ids) {
      const KnownChannel& c = known_[id - 1];
      out.push_back({id, c.topic, kMessageEncoding, c.schema_name, c.schema, kSchemaEncoding});
    }
    return out;
  }

  void start_run(const std::vector<KnownChannel>& channels) {
    const std::vector<std::uint32_t> ids = ids_of(channels);
    const std::set<std::uint32_t> before(current_.begin(), current_.end());
    const std::set<std::uint32_t> after(ids.begin(), ids.end());
    std::vector<std::uint32_t> removed;
    std::set<std::uint32_t> added;
    std::set_difference(before.begin(), before.end(), after.begin(), after.end(),
                        std::back_inserter(removed));
    std::set_difference(after.begin(), after.end(), before.begin(), before.end(),
                        std::inserter(added, added.end()));
    current_ = ids;
    advertised_ = after;
    latest_.clear();  // a late joiner gets this run's messages, not the last run's
    for (auto& [hdl, client] : clients_) {
      for (const std::uint32_t channel : removed) {
        if (const auto it = client.subscription_of.find(channel);
            it != client.subscription_of.end()) {
          forget(client, it->second);
        }
      }
      if (!removed.empty()) enqueue(client, {foxglove::unadvertise(removed), false, 0});
      if (!added.empty()) enqueue(client, {foxglove::advertise(described(added)), false, 0});
    }
  }

  void dispatch(TopicMessage& m) {
    if (m.channel >= current_.size()) return;  // no run has begun with that channel
    const std::uint32_t channel = current_[m.channel];
    Latest& latest = latest_[channel];
    latest = {m.log_time_ns, std::make_shared<const std::string>(std::move(m.data))};
    for (auto& [hdl, client] : clients_) {
      const auto it = client.subscription_of.find(channel);
      if (it == client.subscription_of.end()) continue;
      enqueue(client, {foxglove::message_data(it->second, latest.log_time_ns, *latest.payload),
                       true, it->second});
    }
  }

  /// Queues a frame; past the client's limit its oldest binary frames go.
  void enqueue(Client& client, Frame frame) {
    client.queued_bytes += frame.bytes.size();
    client.queue.push_back(std::move(frame));
    while (client.queued_bytes > limits_.client_queue_bytes) {
      const auto oldest = std::find_if(client.queue.begin(), client.queue.end(),
                                       [](const Frame& f) { return f.binary; });
      if (oldest == client.queue.end()) break;
      client.queued_bytes -= oldest->bytes.size();
      client.queue.erase(oldest);
      if (client.dropped++ == 0) {
        spdlog::warn(
            "live view: {} does not keep up; dropping its oldest messages (more than {} bytes "
            "queued)",
            client.name, limits_.client_queue_bytes);
      }
      ++dropped_;
    }
  }

  /// Ends subscription `id` of `client`, and what is queued for it.
  static void forget(Client& client, std::uint32_t id) {
    const auto it = client.channel_of.find(id);
    if (it == client.channel_of.end()) return;
    client.subscription_of.erase(it->second);
    client.channel_of.erase(it);
    for (auto f = client.queue.begin(); f != client.queue.end();) {
      if (f->binary && f->subscription == id) {
        client.queued_bytes -= f->bytes.size();
        f = client.queue.erase(f);
      } else {
        ++f;
      }
    }
  }

  /// Hands queued frames to the client's socket while it holds less than socket_bytes.
  /// Returns whether frames are left.
  bool pump(const connection_hdl& hdl, Client& client) {
    std::error_code ec;
    const auto con = server_.get_con_from_hdl(hdl, ec);
    if (ec || con->get_state() != websocketpp::session::state::open) return false;
    while (!client.queue.empty() && con->get_buffered_amount() < limits_.socket_bytes) {
      Frame& f = client.queue.front();
      const auto opcode =
          f.binary ? websocketpp::frame::opcode::binary : websocketpp::frame::opcode::text;
      if (con->send(f.bytes, opcode)) return false;  // closing: nothing more goes out
      if (f.binary) ++sent_;
      client.queued_bytes -= f.bytes.size();
      client.queue.pop_front();
    }
    return !client.queue.empty();
  }

  void pump_all() {
    bool left = false;
    for (auto& [hdl, client] : clients_) left = pump(hdl, client) || left;
    if (left && !pump_armed_ && !shutting_down_) {
      pump_armed_ = true;
      server_.set_timer(kPumpPeriodMs, [this](const std::error_code&) {
        pump_armed_ = false;
        guarded([&] { pump_all(); });
      });
    }
  }

  bool validate(const connection_hdl& hdl) {
    const auto con = server_.get_con_from_hdl(hdl);
    const auto& offered = con->get_requested_subprotocols();
    if (std::find(offered.begin(), offered.end(), foxglove::kSubprotocol) != offered.end()) {
      con->select_subprotocol(foxglove::kSubprotocol);
      return true;
    }
    con->set_status(websocketpp::http::status_code::bad_request);
    con->set_body(std::string("otaform live view: expected the WebSocket subprotocol ") +
                  foxglove::kSubprotocol + " (the Foxglove WebSocket protocol)\n");
    spdlog::warn("live view: refused {}: it did not offer the subprotocol {}",
                 con->get_remote_endpoint(), foxglove::kSubprotocol);
    return false;
  }

  void answer_http(const connection_hdl& hdl) {
    const auto con = server_.get_con_from_hdl(hdl);
    con->set_status(websocketpp::http::status_code::ok);
    con->append_header("Content-Type", "text/plain; charset=utf-8");
    con->set_body("otaform live view (" + name_ +
                  "): a Foxglove WebSocket server. In Foxglove: Open connection, Foxglove "
                  "WebSocket, ws://HOST:" +
                  std::to_string(port_) + "\n");
  }

  void open(const connection_hdl& hdl) {
    const auto con = server_.get_con_from_hdl(hdl);
    Client& client = clients_[hdl];
    client.name = con->get_remote_endpoint();
    clients_count_ = clients_.size();
    ++connections_;
    spdlog::info("live view: {} connected", client.name);
    enqueue(client, {foxglove::server_info(name_, session_), false, 0});
    // At least one Advertise, even before the first run has begun (spec.md).
    enqueue(client, {foxglove::advertise(described(advertised_)), false, 0});
    pump_all();
  }

  void gone(const connection_hdl& hdl) {
    const auto it = clients_.find(hdl);
    if (it == clients_.end()) return;
    spdlog::info("live view: {} disconnected{}", it->second.name,
                 it->second.dropped > 0
                     ? " (" + std::to_string(it->second.dropped) + " messages dropped)"
                     : std::string());
    clients_.erase(it);
    clients_count_ = clients_.size();
  }

  void say(Client& client, foxglove::StatusLevel level, const std::string& text) {
    enqueue(client, {foxglove::status(level, text), false, 0});
  }

  void receive(const connection_hdl& hdl, const WsServer::message_ptr& message) {
    const auto it = clients_.find(hdl);
    if (it == clients_.end()) return;
    Client& client = it->second;
    if (message->get_opcode() != websocketpp::frame::opcode::text) {
      say(client, foxglove::StatusLevel::kWarning,
          "binary messages from clients are not supported: otaform's live view only streams");
    } else {
      const foxglove::ClientMessage m = foxglove::parse_client_message(message->get_payload());
      switch (m.kind) {
        case foxglove::ClientMessage::Kind::kSubscribe:
          for (const foxglove::Subscription& s : m.subscriptions) subscribe(client, s);
          break;
        case foxglove::ClientMessage::Kind::kUnsubscribe:
          for (const std::uint32_t id : m.unsubscriptions) unsubscribe(client, id);
          break;
        case foxglove::ClientMessage::Kind::kUnsupported:
          say(client, foxglove::StatusLevel::kWarning, m.error);
          break;
        case foxglove::ClientMessage::Kind::kInvalid:
          say(client, foxglove::StatusLevel::kError, m.error);
          break;
      }
    }
    pump_all();
  }

  void subscribe(Client& client, const foxglove::Subscription& s) {
    if (client.channel_of.count(s.id) != 0) {
      say(client, foxglove::StatusLevel::kError,
          "subscription id " + std::to_string(s.id) + " is in use; subscription to channel " +
              std::to_string(s.channel) + " ignored");
    } else if (advertised_.count(s.channel) == 0) {
      say(client, foxglove::StatusLevel::kWarning,
          "channel " + std::to_string(s.channel) + " is not advertised; subscription " +
              std::to_string(s.id) + " ignored");
    } else if (client.subscription_of.count(s.channel) != 0) {
      say(client, foxglove::StatusLevel::kWarning,
          "already subscribed to channel " + std::to_string(s.channel) + "; subscription " +
              std::to_string(s.id) + " ignored");
    } else {
      client.channel_of[s.id] = s.channel;
      client.subscription_of[s.channel] = s.id;
      if (const auto latest = latest_.find(s.channel); latest != latest_.end()) {
        enqueue(client,
                {foxglove::message_data(s.id, latest->second.log_time_ns, *latest->second.payload),
                 true, s.id});
      }
    }
  }

  void unsubscribe(Client& client, std::uint32_t id) {
    if (client.channel_of.count(id) == 0) {
      say(client, foxglove::StatusLevel::kWarning,
          "subscription " + std::to_string(id) + " does not exist; unsubscribe ignored");
      return;
    }
    forget(client, id);
  }

  /// close(): no new connections; what is queued goes out, then every connection closes.
  void shut_down() {
    shutting_down_ = true;
    std::error_code ec;
    server_.stop_listening(ec);
    drain();
    for (auto& [hdl, client] : clients_) {
      std::error_code close_ec;
      const auto con = server_.get_con_from_hdl(hdl, close_ec);
      if (close_ec) continue;
      // Everything queued, whatever the socket holds: websocketpp sends it before the close frame.
      while (!client.queue.empty()) {
        Frame& f = client.queue.front();
        if (con->send(f.bytes, f.binary ? websocketpp::frame::opcode::binary
                                        : websocketpp::frame::opcode::text)) {
          break;
        }
        if (f.binary) ++sent_;
        client.queue.pop_front();
      }
      client.queued_bytes = 0;
      con->close(websocketpp::close::status::going_away, "otaform: the run is over", close_ec);
    }
  }

  WsServer server_;
  std::string name_;
  LiveServerLimits limits_;
  std::uint16_t port_ = 0;
  std::string session_;
  std::thread thread_;
  std::promise<void> done_;
  std::future<void> stopped_ = done_.get_future();
  std::atomic<bool> closed_{false};

  std::mutex inbox_mutex_;
  std::deque<Update> inbox_;
  std::size_t inbox_bytes_ = 0;
  bool drain_posted_ = false;

  // The server thread's own.
  std::vector<KnownChannel> known_;     ///< channel id i + 1 is known_[i]
  std::vector<std::uint32_t> current_;  ///< the run's channel index -> channel id
  std::set<std::uint32_t> advertised_;
  std::map<std::uint32_t, Latest> latest_;
  std::map<connection_hdl, Client, std::owner_less<connection_hdl>> clients_;
  bool pump_armed_ = false;
  bool shutting_down_ = false;

  std::atomic<std::size_t> clients_count_{0};
  std::atomic<std::uint64_t> connections_{0};
  std::atomic<std::uint64_t> sent_{0};
  std::atomic<std::uint64_t> dropped_{0};
};

LiveServer::LiveServer(std::uint16_t port, std::string name, LiveServerLimits limits)
    : impl_(std::make_unique<Impl>(port, std::move(name), limits)) {
  spdlog::info(
      "live view: serving the Foxglove WebSocket protocol on port {} (in Foxglove: Open "
      "connection, Foxglove WebSocket, ws://HOST:{})",
      impl_->port(), impl_->port());
}

LiveServer::~LiveServer() = default;

std::uint16_t LiveServer::port() const { return impl_->port(); }

void LiveServer::begin_run(const std::string& slug, const RunTopics& topics) {
  spdlog::debug("live view: run {} begins ({} channels)", slug, topics.channels().size());
  impl_->begin_run(topics);
}

void LiveServer::publish(std::vector<TopicMessage> messages) {
  impl_->publish(std::move(messages));
}

void LiveServer::close(std::chrono::milliseconds timeout) { impl_->close(timeout); }

LiveServer::Stats LiveServer::stats() const { return impl_->stats(); }

void LiveServer::check_port(std::uint16_t port) {
  asio::io_context io;
  asio::ip::tcp::acceptor acceptor(io);
  const asio::ip::tcp::endpoint at(asio::ip::tcp::v4(), port);
  asio::error_code ec;
  acceptor.open(at.protocol(), ec);
  if (!ec) acceptor.set_option(asio::ip::tcp::acceptor::reuse_address(true), ec);
  if (!ec) acceptor.bind(at, ec);
  if (!ec) acceptor.listen(asio::socket_base::max_listen_connections, ec);
  if (ec) throw LiveServerError(listen_error(port, ec.message()));
}

}  // namespace otaform::output
