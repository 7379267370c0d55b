#pragma once
/// What the orchestrator answers a process that asks to take the place of a lost one
/// (otaform-agent / otaform-channel --rejoin), apart from DDS: accept, refuse, or wait. A
/// supervisor (systemd's Restart=always, Kubernetes) restarts a killed process well within the
/// lease that would declare it lost; such a replacement waits until the lease runs out, and is
/// refused only when the process it would replace shows it is alive: it reports again after the
/// replacement asked (docs/runtime.md, "Lost agents").

#include <string>

namespace otaform::orchestrator {

enum class RejoinVerdict {
  kAccept,
  kRefuse,
  kWait,  ///< not yet: ask again (the answer is decided once the lease runs out)
};

struct RejoinDecision {
  RejoinVerdict verdict = RejoinVerdict::kWait;
  std::string reason;  ///< why it is refused, or what it waits for
};

/// What the orchestrator knows about the process a rejoin would replace.
struct RejoinFacts {
  bool continue_on_fault = false;  ///< --on-fault continue (else a lost process ends the run)
  double lease_s = 0.0;            ///< --agent-lease: silence that makes a process lost
  double silent_s = 0.0;           ///< since its last report (the channel: its last ChannelReport)
  /// It reported after the replacement first asked: it is alive, nothing is to be replaced.
  bool reported_since_asked = false;
};

/// The channel service's replacement.
RejoinDecision decide_channel_rejoin(const RejoinFacts& facts);

/// Agent `agent`'s replacement. `reported`: it has reported in the run (there is a state to
/// resume from). Deadline clock (`deadline`): the run went on without it, so it comes back once
/// the channel has taken it out (`departed`); lockstep and paced clocks wait for it, and it comes
/// back once its silence reaches the lease.
struct AgentRejoinFacts : RejoinFacts {
  int agent = 0;
  bool reported = false;
  bool deadline = false;
  bool departed = false;
};
RejoinDecision decide_agent_rejoin(const AgentRejoinFacts& facts);

}  // namespace otaform::orchestrator
