#include "orchestrator/rejoin_policy.h"

#include <fmt/format.h>

namespace otaform::orchestrator {

RejoinDecision decide_channel_rejoin(const RejoinFacts& facts) {
  if (!facts.continue_on_fault) {
    return {RejoinVerdict::kRefuse,
            "this deployment runs with --on-fault abort: a lost channel service ends the run"};
  }
  if (facts.reported_since_asked) {
    return {RejoinVerdict::kRefuse,
            fmt::format("the channel service reported {:.2f} s ago, after this rejoin asked: it "
                        "is not lost",
                        facts.silent_s)};
  }
  if (facts.silent_s < facts.lease_s) {
    return {RejoinVerdict::kWait,
            fmt::format("the channel service reported {:.2f} s ago: waiting for its lease of {} s "
                        "to run out",
                        facts.silent_s, facts.lease_s)};
  }
  return {RejoinVerdict::kAccept, ""};
}

RejoinDecision decide_agent_rejoin(const AgentRejoinFacts& facts) {
  if (!facts.continue_on_fault) {
    return {RejoinVerdict::kRefuse,
            "this deployment runs with --on-fault abort: a lost agent ends the run, it does not "
            "come back"};
  }
  if (!facts.reported) {
    return {RejoinVerdict::kRefuse,
            fmt::format("agent {} has reported nothing in this run yet", facts.agent)};
  }
  if (facts.reported_since_asked) {
    return {RejoinVerdict::kRefuse,
            fmt::format("agent {} reported {:.2f} s ago, after this rejoin asked: its process is "
                        "not lost",
                        facts.agent, facts.silent_s)};
  }
  if (facts.deadline && !facts.departed) {
    return {RejoinVerdict::kWait,
            fmt::format("agent {} is still in the run: waiting for the channel to take it out (no "
                        "broadcast for the agent lease of {} s)",
                        facts.agent, facts.lease_s)};
  }
  if (!facts.deadline && facts.silent_s < facts.lease_s) {
    return {
        RejoinVerdict::kWait,
        fmt::format("agent {} reported {:.2f} s ago: waiting for the agent lease of {} s to run "
                    "out",
                    facts.agent, facts.silent_s, facts.lease_s)};
  }
  return {RejoinVerdict::kAccept, ""};
}

}  // namespace otaform::orchestrator
