#pragma once
/// The DDS topics of otaform, named in one place. Every topic carries exactly one message type
/// (idl/messages.h), and each message type names its topic (`BroadcastMsg::kTopic`).

#include <array>
#include <cstddef>
#include <string_view>

namespace otaform::idl {

enum class Topic : int {
  kTick = 0,        ///< orchestrator -> agents, channel: t_k, t_{k+1}
  kBroadcast,       ///< agent -> channel, orchestrator: slot amplitudes (keyed by agent)
  kAggregate,       ///< channel -> one receiver: nu, zeta (keyed by receiver, content-filtered)
  kLink,            ///< channel -> one receiver: one node-to-node link message (keyed by receiver)
  kChannelReport,   ///< channel -> orchestrator: links, slot uses, H_k
  kStatus,          ///< every process: hello and state (keyed by process name)
  kControl,         ///< orchestrator -> all: shutdown, abort
  kAgentReport,     ///< agent -> orchestrator: end-of-interval report (keyed by agent)
  kChannelCommand,  ///< otaform inject -> channel: a channel event for the running run
  kChannelCommandAck,  ///< channel -> issuer: accepted (from round k) or refused (reason)
  kAgentRestore,       ///< orchestrator -> a rejoining agent: the state to resume from
  kChannelRestore,     ///< orchestrator -> a rejoining channel: the round and events to take over
};

constexpr std::size_t kTopicCount = 12;

constexpr std::array<std::string_view, kTopicCount> kTopicNames = {
    "otaform/tick",
    "otaform/broadcast",
    "otaform/aggregate",
    "otaform/link",
    "otaform/channel_report",
    "otaform/status",
    "otaform/control",
    "otaform/agent_report",
    "otaform/channel_command",
    "otaform/channel_command_ack",
    "otaform/agent_restore",
    "otaform/channel_restore",
};

constexpr std::string_view topic_name(Topic topic) {
  return kTopicNames[static_cast<std::size_t>(topic)];
}

constexpr std::size_t topic_index(Topic topic) { return static_cast<std::size_t>(topic); }

constexpr std::array<Topic, kTopicCount> kAllTopics = {
    Topic::kTick,           Topic::kBroadcast,
    Topic::kAggregate,      Topic::kLink,
    Topic::kChannelReport,  Topic::kStatus,
    Topic::kControl,        Topic::kAgentReport,
    Topic::kChannelCommand, Topic::kChannelCommandAck,
    Topic::kAgentRestore,   Topic::kChannelRestore,
};

}  // namespace otaform::idl
