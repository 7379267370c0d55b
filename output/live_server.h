#pragma once
/// The live view (`--live PORT`): a Foxglove WebSocket server (subprotocol
/// foxglove.websocket.v1, output/foxglove_protocol.h) that streams a run's topics
/// (output/run_topics.h) as they are recorded, so that Foxglove connected to ws://HOST:PORT shows
/// the formation moving, the MSE and the channel's events. JSON messages with JSON schemas; each
/// message is logged at t_k (ns) of its run, like the MCAP recording.
///
/// Threads: the server runs on a thread of its own (websocketpp over standalone asio). The run
/// loop's begin_run and publish only put the update into an inbox under a mutex and wake that
/// thread: they never wait on a client. The inbox holds at most `pending_bytes` of messages (the
/// oldest instants go past it). The server thread gives every client its own queue of at most
/// `client_queue_bytes` beyond what its socket holds (`socket_bytes`): a client that does not
/// keep up loses the oldest of its queued messages (counted, logged once per client), never the
/// protocol's text messages, and sees the newest. A client that subscribes to a channel gets
/// that channel's latest message of the run in progress at once (a late joiner sees the
/// formation where it is), then every new one.
///
/// Runs: each run's channels are advertised when it begins; a channel of the next run with the
/// same topic and schema keeps its id (and its subscriptions), the others are unadvertised.

#include <chrono>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "output/run_topics.h"
#include "output/topic_sink.h"

namespace otaform::output {

/// The server could not listen on its port (the message names it and why).
class LiveServerError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct LiveServerLimits {
  std::size_t client_queue_bytes = std::size_t{8} << 20;  ///< per client, beyond its socket
  std::size_t socket_bytes = std::size_t{1} << 20;        ///< handed to a client's socket at a time
  std::size_t pending_bytes = std::size_t{64} << 20;  ///< published, not taken by the server yet
};

class LiveServer final : public TopicSink {
 public:
  /// Listens on TCP `port` of every interface (0: a free port the system picks, port() says
  /// which) and serves on a thread of its own. `name` is the serverInfo name Foxglove shows.
  /// Throws LiveServerError naming the port when it cannot listen there (e.g. in use).
  LiveServer(std::uint16_t port, std::string name, LiveServerLimits limits = {});
  /// close().
  ~LiveServer() override;
  LiveServer(const LiveServer&) = delete;
  LiveServer& operator=(const LiveServer&) = delete;

  /// The port it listens on.
  std::uint16_t port() const;
  void begin_run(const std::string& slug, const RunTopics& topics) override;
  void publish(std::vector<TopicMessage> messages) override;

  /// Sends what is still queued, closes every connection ("going away") and stops, within
  /// `timeout` (then connections that have not closed are cut). Idempotent.
  void close(std::chrono::milliseconds timeout = std::chrono::milliseconds(3000));

  struct Stats {
    std::size_t clients = 0;        ///< connected now
    std::uint64_t connections = 0;  ///< accepted so far
    std::uint64_t sent = 0;         ///< Message Data frames handed to sockets
    std::uint64_t dropped = 0;      ///< messages dropped: inbox or client queues full
  };
  Stats stats() const;

  /// Throws LiveServerError when nothing could listen on TCP `port` (1..65535) now: a check
  /// before a deployment starts its processes (the orchestrator listens later).
  static void check_port(std::uint16_t port);

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace otaform::output
