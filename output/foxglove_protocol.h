#pragma once
/// The messages of the Foxglove WebSocket protocol (subprotocol foxglove.websocket.v1,
/// github.com/foxglove/ws-protocol, docs/spec.md) that the live view (output/live_server.h)
/// exchanges, apart from any socket: what the server sends as JSON text (Server Info, Advertise,
/// Unadvertise, Status) and as binary (Message Data), and what it reads from a client (Subscribe,
/// Unsubscribe; anything else is answered with a Status).

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace otaform::output::foxglove {

inline constexpr const char* kSubprotocol = "foxglove.websocket.v1";
/// The opcode of a binary Message Data frame (server to client).
inline constexpr std::uint8_t kMessageDataOpcode = 0x01;
/// Message Data's header: opcode, u32 subscription id, u64 log time (both little-endian).
inline constexpr std::size_t kMessageDataHeaderBytes = 1 + 4 + 8;

/// A channel as Advertise describes it.
struct Channel {
  std::uint32_t id = 0;
  std::string topic;
  std::string encoding;  ///< of its messages, e.g. "json"
  std::string schema_name;
  std::string schema;           ///< the schema text
  std::string schema_encoding;  ///< e.g. "jsonschema"
};

enum class StatusLevel { kInfo = 0, kWarning = 1, kError = 2 };

/// {"op": "serverInfo", "name", "capabilities": [], "metadata": {}, "sessionId"}: the live view
/// only streams (no client publishing, parameters, services or time messages).
std::string server_info(const std::string& name, const std::string& session_id);
/// {"op": "advertise", "channels": [{"id", "topic", "encoding", "schemaName", "schema",
/// "schemaEncoding"}, ...]}.
std::string advertise(const std::vector<Channel>& channels);
/// {"op": "unadvertise", "channelIds": [...]}.
std::string unadvertise(const std::vector<std::uint32_t>& channel_ids);
/// {"op": "status", "level": 0 | 1 | 2, "message"}.
std::string status(StatusLevel level, const std::string& message);
/// Message Data: 0x01, the subscription id (u32 LE), the log time in ns (u64 LE), the payload.
std::string message_data(std::uint32_t subscription, std::uint64_t log_time_ns,
                         std::string_view payload);

/// A client's subscription `id` (its own number) to the server's channel `channel`.
struct Subscription {
  std::uint32_t id = 0;
  std::uint32_t channel = 0;
};

/// A text message from a client, read.
struct ClientMessage {
  enum class Kind {
    kSubscribe,    ///< `subscriptions`
    kUnsubscribe,  ///< `unsubscriptions`
    kUnsupported,  ///< a valid op the live view does not serve (`error` says which)
    kInvalid,      ///< not a message of the protocol (`error` says where and what was expected)
  };
  Kind kind = Kind::kInvalid;
  std::vector<Subscription> subscriptions;
  std::vector<std::uint32_t> unsubscriptions;
  std::string error;
};

/// Reads one text message of a client; never throws: what is wrong comes back as kInvalid with
/// e.g. "subscribe.subscriptions[1].channelId = -3, expected an integer in 0..4294967295".
ClientMessage parse_client_message(std::string_view text);

}  // namespace otaform::output::foxglove
