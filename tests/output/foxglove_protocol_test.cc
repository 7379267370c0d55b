#include "output/foxglove_protocol.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

namespace otaform::output::foxglove {
namespace {

using nlohmann::json;

TEST(FoxgloveProtocol,
     MessageDataIsTheOpcodeTheSubscriptionAndTheLogTimeLittleEndianThenThePayload) {
  const std::string frame = message_data(0x04030201u, 0x0c0b0a0908070605ull, "{\"k\":1}");
  const std::string header("\x01\x01\x02\x03\x04\x05\x06\x07\x08\x09\x0a\x0b\x0c", 13);
  ASSERT_EQ(frame.size(), kMessageDataHeaderBytes + 7);
  EXPECT_EQ(frame.substr(0, kMessageDataHeaderBytes), header);
  EXPECT_EQ(frame.substr(kMessageDataHeaderBytes), "{\"k\":1}");
}

TEST(FoxgloveProtocol, MessageDataCarriesTheLargestIdsAndTimesWhole) {
  const std::string frame = message_data(0xffffffffu, 0xffffffffffffffffull, "");
  EXPECT_EQ(frame, std::string(1, '\x01') + std::string(12, '\xff'));
}

TEST(FoxgloveProtocol, ServerInfoDeclaresNoCapabilities) {
  const json info = json::parse(server_info("otaform sim", "42"));
  EXPECT_EQ(info, json({{"op", "serverInfo"},
                        {"name", "otaform sim"},
                        {"capabilities", json::array()},
                        {"metadata", json::object()},
                        {"sessionId", "42"}}));
}

TEST(FoxgloveProtocol, AdvertiseDescribesEveryChannelWithItsSchema) {
  const json a = json::parse(
      advertise({{3, "/round", "json", "otaform.Round", "{\"type\":\"object\"}", "jsonschema"}}));
  EXPECT_EQ(a, json({{"op", "advertise"},
                     {"channels",
                      {{{"id", 3},
                        {"topic", "/round"},
                        {"encoding", "json"},
                        {"schemaName", "otaform.Round"},
                        {"schema", "{\"type\":\"object\"}"},
                        {"schemaEncoding", "jsonschema"}}}}}));
  EXPECT_EQ(json::parse(advertise({})), json({{"op", "advertise"}, {"channels", json::array()}}));
}

TEST(FoxgloveProtocol, UnadvertiseAndStatusAreTheSpecsMessages) {
  EXPECT_EQ(json::parse(unadvertise({1, 7})),
            json({{"op", "unadvertise"}, {"channelIds", {1, 7}}}));
  EXPECT_EQ(json::parse(status(StatusLevel::kWarning, "careful")),
            json({{"op", "status"}, {"level", 1}, {"message", "careful"}}));
  EXPECT_EQ(json::parse(status(StatusLevel::kError, "bad"))["level"], 2);
}

TEST(FoxgloveProtocol, ASubscribeListsEverySubscriptionWithItsChannel) {
  const ClientMessage m = parse_client_message(
      R"({"op": "subscribe", "subscriptions": [{"id": 0, "channelId": 3}, {"id": 9, "channelId": 1}]})");
  ASSERT_EQ(m.kind, ClientMessage::Kind::kSubscribe) << m.error;
  ASSERT_EQ(m.subscriptions.size(), 2u);
  EXPECT_EQ(m.subscriptions[0].id, 0u);
  EXPECT_EQ(m.subscriptions[0].channel, 3u);
  EXPECT_EQ(m.subscriptions[1].id, 9u);
  EXPECT_EQ(m.subscriptions[1].channel, 1u);
}

TEST(FoxgloveProtocol, AnUnsubscribeListsTheSubscriptionIds) {
  const ClientMessage m =
      parse_client_message(R"({"op": "unsubscribe", "subscriptionIds": [4, 4294967295]})");
  ASSERT_EQ(m.kind, ClientMessage::Kind::kUnsubscribe) << m.error;
  EXPECT_EQ(m.unsubscriptions, (std::vector<std::uint32_t>{4, 4294967295u}));
}

TEST(FoxgloveProtocol, ABadSubscriptionIsRefusedNamingTheFieldTheValueAndTheRange) {
  EXPECT_EQ(
      parse_client_message(
          R"({"op": "subscribe", "subscriptions": [{"id": 0, "channelId": 1}, {"id": 1, "channelId": -3}]})")
          .error,
      "subscribe.subscriptions[1].channelId = -3, expected an integer in 0..4294967295");
  EXPECT_EQ(
      parse_client_message(R"({"op": "subscribe", "subscriptions": [{"channelId": 1}]})").error,
      "subscribe.subscriptions[0].id = (missing), expected an integer in 0..4294967295");
  EXPECT_EQ(parse_client_message(R"({"op": "unsubscribe", "subscriptionIds": [4294967296]})").error,
            "unsubscribe.subscriptionIds[0] = 4294967296, expected an integer in 0..4294967295");
  EXPECT_EQ(parse_client_message(R"({"op": "subscribe", "subscriptions": {}})").error,
            "subscribe.subscriptions: expected an array");
  EXPECT_EQ(
      parse_client_message(R"({"op": "subscribe", "subscriptions": [{"id": 1.5, "channelId": 1}]})")
          .kind,
      ClientMessage::Kind::kInvalid);
}

TEST(FoxgloveProtocol, WhatIsNotAClientMessageIsInvalidAndSaysWhy) {
  EXPECT_EQ(parse_client_message("{\"op\": ").error,
            "not JSON, expected a JSON object with an \"op\"");
  EXPECT_EQ(parse_client_message("[1]").error, "expected a JSON object with a string \"op\"");
  EXPECT_EQ(parse_client_message(R"({"op": "dance"})").error,
            "op = \"dance\", expected subscribe or unsubscribe");
  EXPECT_EQ(parse_client_message(R"({"op": "dance"})").kind, ClientMessage::Kind::kInvalid);
}

TEST(FoxgloveProtocol, TheClientOpsTheLiveViewDoesNotServeAreUnsupportedNotInvalid) {
  for (const char* op : {"advertise", "setParameters", "fetchAsset", "subscribeConnectionGraph"}) {
    const ClientMessage m = parse_client_message(json{{"op", op}}.dump());
    EXPECT_EQ(m.kind, ClientMessage::Kind::kUnsupported) << op;
    EXPECT_NE(m.error.find(op), std::string::npos) << m.error;
  }
}

}  // namespace
}  // namespace otaform::output::foxglove
