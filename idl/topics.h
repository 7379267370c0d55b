#pragma once
/// The DDS topics of otaform, derived from the one list of message types (idl/message_types.h).
/// Every topic carries exactly one message type (idl/messages.h), and each message type names its
/// topic (`BroadcastMsg::kTopic`).

#include <array>
#include <cstddef>
#include <iterator>
#include <string_view>

#include "idl/message_types.h"

namespace otaform::idl {

/// The topics, in the order of idl/message_types.h:
///   kTick               orchestrator -> agents, channel: t_k, t_{k+1}
///   kBroadcast          agent -> channel, orchestrator: slot amplitudes (keyed by agent)
///   kAggregate          channel -> one receiver: nu, zeta (keyed by receiver, content-filtered)
///   kLink               channel -> one receiver: one node-to-node link message (keyed by receiver)
///   kChannelReport      channel -> orchestrator: links, slot uses, H_k
///   kStatus             every process: hello and state (keyed by process name)
///   kControl            orchestrator -> all: shutdown, abort
///   kAgentReport        agent -> orchestrator: end-of-interval report (keyed by agent)
///   kChannelCommand     otaform inject -> channel: a channel event for the running run
///   kChannelCommandAck  channel -> issuer: accepted (from round k) or refused (reason)
///   kAgentRestore       orchestrator -> a rejoining agent: the state to resume from
///   kChannelRestore     orchestrator -> a rejoining channel: the round and events to take over
enum class Topic : int {
#define OTAFORM_TOPIC_ENUMERATOR(Msg, Wire, topic, name) topic,
  OTAFORM_MESSAGE_TYPES(OTAFORM_TOPIC_ENUMERATOR)
#undef OTAFORM_TOPIC_ENUMERATOR
};

inline constexpr std::string_view kTopicNames[] = {
#define OTAFORM_TOPIC_NAME(Msg, Wire, topic, name) name,
    OTAFORM_MESSAGE_TYPES(OTAFORM_TOPIC_NAME)
#undef OTAFORM_TOPIC_NAME
};

constexpr std::size_t kTopicCount = std::size(kTopicNames);

constexpr std::string_view topic_name(Topic topic) {
  return kTopicNames[static_cast<std::size_t>(topic)];
}

constexpr std::size_t topic_index(Topic topic) { return static_cast<std::size_t>(topic); }

constexpr std::array<Topic, kTopicCount> kAllTopics = {
#define OTAFORM_TOPIC_VALUE(Msg, Wire, topic, name) Topic::topic,
    OTAFORM_MESSAGE_TYPES(OTAFORM_TOPIC_VALUE)
#undef OTAFORM_TOPIC_VALUE
};

}  // namespace otaform::idl
