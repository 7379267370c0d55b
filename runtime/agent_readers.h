#pragma once
/// Readers of what agents write (Broadcast, AgentReport: messages with an `agent` key) that bind
/// the key to the writer's authenticated identity under DDS Security: one reader per agent
/// identity's partition, taking a sample only when its `agent` is that identity's, so an
/// authenticated agent cannot speak for another (nor for others in a sample of several:
/// Msg::next). Without security: one plain reader. `take` gets the sample whole
/// (idl::entries_of takes it apart).

#include <spdlog/spdlog.h>

#include <algorithm>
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
          // A sample of several agents (Msg::next) is every one of them: all must be j.
          const auto other = std::find_if(m.next.begin(), m.next.end(),
                                          [j](const Msg& e) { return e.agent != j; });
          if (m.agent == j && other == m.next.end()) {
            take(m);
            return;
          }
          ++impostors;
          spdlog::warn(
              "rejected {} of agent {} written by identity agent-{}: an agent speaks "
              "only for itself",
              idl::topic_name(Msg::kTopic), m.agent != j ? m.agent : other->agent, j);
        },
        from);
  }
}

}  // namespace otaform::runtime
