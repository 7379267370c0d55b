#include "output/foxglove_protocol.h"

#include <limits>
#include <nlohmann/json.hpp>
#include <optional>

namespace otaform::output::foxglove {
namespace {

using nlohmann::json;

/// The ops a client may send (spec.md, "Sent by client") that the live view does not serve.
const char* const kUnsupportedOps[] = {"advertise",
                                       "unadvertise",
                                       "getParameters",
                                       "setParameters",
                                       "subscribeParameterUpdates",
                                       "unsubscribeParameterUpdates",
                                       "subscribeConnectionGraph",
                                       "unsubscribeConnectionGraph",
                                       "fetchAsset"};

/// `value` as a u32, nullopt when it is not an integer in range.
std::optional<std::uint32_t> u32(const json& value) {
  if (value.is_number_unsigned() &&
      value.get<std::uint64_t>() <= std::numeric_limits<std::uint32_t>::max()) {
    return value.get<std::uint32_t>();
  }
  return std::nullopt;
}

std::string text_of(const json& value) {
  return value.dump(-1, ' ', false, json::error_handler_t::replace);
}

std::string u32_error(const std::string& path, const json& value) {
  return path + " = " + (value.is_null() ? std::string("(missing)") : text_of(value)) +
         ", expected an integer in 0..4294967295";
}

ClientMessage invalid(std::string error) {
  ClientMessage m;
  m.kind = ClientMessage::Kind::kInvalid;
  m.error = std::move(error);
  return m;
}

ClientMessage read_subscribe(const json& message) {
  const json& list = message.contains("subscriptions") ? message["subscriptions"] : json();
  if (!list.is_array()) return invalid("subscribe.subscriptions: expected an array");
  ClientMessage m;
  m.kind = ClientMessage::Kind::kSubscribe;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string at = "subscribe.subscriptions[" + std::to_string(i) + "]";
    if (!list[i].is_object()) return invalid(at + ": expected an object {id, channelId}");
    const json id = list[i].value("id", json());
    const json channel = list[i].value("channelId", json());
    if (!u32(id)) return invalid(u32_error(at + ".id", id));
    if (!u32(channel)) return invalid(u32_error(at + ".channelId", channel));
    m.subscriptions.push_back({*u32(id), *u32(channel)});
  }
  return m;
}

ClientMessage read_unsubscribe(const json& message) {
  const json& list = message.contains("subscriptionIds") ? message["subscriptionIds"] : json();
  if (!list.is_array()) return invalid("unsubscribe.subscriptionIds: expected an array");
  ClientMessage m;
  m.kind = ClientMessage::Kind::kUnsubscribe;
  for (std::size_t i = 0; i < list.size(); ++i) {
    if (!u32(list[i])) {
      return invalid(u32_error("unsubscribe.subscriptionIds[" + std::to_string(i) + "]", list[i]));
    }
    m.unsubscriptions.push_back(*u32(list[i]));
  }
  return m;
}

}  // namespace

std::string server_info(const std::string& name, const std::string& session_id) {
  return json{{"op", "serverInfo"},
              {"name", name},
              {"capabilities", json::array()},
              {"metadata", json::object()},
              {"sessionId", session_id}}
      .dump();
}

std::string advertise(const std::vector<Channel>& channels) {
  json list = json::array();
  for (const Channel& c : channels) {
    list.push_back({{"id", c.id},
                    {"topic", c.topic},
                    {"encoding", c.encoding},
                    {"schemaName", c.schema_name},
                    {"schema", c.schema},
                    {"schemaEncoding", c.schema_encoding}});
  }
  return json{{"op", "advertise"}, {"channels", std::move(list)}}.dump();
}

std::string unadvertise(const std::vector<std::uint32_t>& channel_ids) {
  return json{{"op", "unadvertise"}, {"channelIds", channel_ids}}.dump();
}

std::string status(StatusLevel level, const std::string& message) {
  return json{{"op", "status"}, {"level", static_cast<int>(level)}, {"message", message}}.dump(
      -1, ' ', false, json::error_handler_t::replace);
}

std::string message_data(std::uint32_t subscription, std::uint64_t log_time_ns,
                         std::string_view payload) {
  std::string frame;
  frame.reserve(kMessageDataHeaderBytes + payload.size());
  frame.push_back(static_cast<char>(kMessageDataOpcode));
  for (int b = 0; b < 4; ++b) frame.push_back(static_cast<char>((subscription >> (8 * b)) & 0xffu));
  for (int b = 0; b < 8; ++b) frame.push_back(static_cast<char>((log_time_ns >> (8 * b)) & 0xffu));
  frame.append(payload);
  return frame;
}

ClientMessage parse_client_message(std::string_view text) {
  const json message = json::parse(text, nullptr, false);
  if (message.is_discarded()) return invalid("not JSON, expected a JSON object with an \"op\"");
  if (!message.is_object() || !message.contains("op") || !message["op"].is_string()) {
    return invalid("expected a JSON object with a string \"op\"");
  }
  const std::string op = message["op"].get<std::string>();
  if (op == "subscribe") return read_subscribe(message);
  if (op == "unsubscribe") return read_unsubscribe(message);
  for (const char* unsupported : kUnsupportedOps) {
    if (op == unsupported) {
      ClientMessage m;
      m.kind = ClientMessage::Kind::kUnsupported;
      m.error = "op \"" + op +
                "\" is not supported: otaform's live view only streams (subscribe, "
                "unsubscribe)";
      return m;
    }
  }
  return invalid("op = \"" + op + "\", expected subscribe or unsubscribe");
}

}  // namespace otaform::output::foxglove
