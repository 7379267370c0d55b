#pragma once
/// Readers of what agents write (Broadcast, AgentReport: messages with an `agent` key) that bind
/// the key to the writer's authenticated identity under DDS Security: one reader per agent
/// identity's partition, taking a sample only when its `agent` is that identity's, so an
/// authenticated agent cannot speak for another. Without security: one plain reader.

#include <spdlog/spdlog.h>

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>

#include "idl/participant.h"

namespace otaform::runtime {

template <class Msg>
void read_agents(idl::Participant& node, int n, std::function<void(const Msg&)> take,
                 std::atomic<std::uint64_t>& impostors) {
  if (!node.secure()) {
    node.create_reader<Msg>(std::move(take));
    return;
  }
  for (int j = 0; j < n; ++j) {
    idl::ReaderOptions from;
    from.from_identity = "agent-" + std::to_string(j);
    node.create_reader<Msg>(
        [take, j, &impostors](const Msg& m) {
          if (m.agent == j) {
            take(m);
            return;
          }
          ++impostors;
          spdlog::warn("rejected {} of agent {} written by identity agent-{}: an agent speaks "
                       "only for itself",
                       idl::topic_name(Msg::kTopic), m.agent, j);
        },
        from);
  }
}

}  // namespace otaform::runtime
