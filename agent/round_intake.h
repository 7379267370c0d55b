#pragma once
/// What an agent does with the messages of a round, apart from DDS: whether an aggregate or a
/// node-to-node link message is taken for the round it is in, the link messages gathered until a
/// round's are all in, and what a deadline-clock rejoin does with the ticks before it is back.
/// The agent node (agent/agent_node.h) counts and logs what these decide.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/wmac.h"
#include "idl/messages.h"

namespace otaform::agent {

/// Where the agent is, as far as its intake of a round's messages goes.
struct IntakeState {
  bool resuming = false;  ///< a deadline-clock rejoin not yet back: in no round
  /// On a robot: it awaits the odometry of its round before it broadcasts (no aggregate of that
  /// round can be real yet).
  bool awaiting_odometry = false;
  std::optional<std::uint32_t> run;  ///< the run it is in (none yet: not started)
  std::uint32_t next_round = 0;      ///< the round whose aggregate it awaits
  int agents = 0;                    ///< the run's n (ids must be below it)
  int id = 0;                        ///< this agent (the messages' receiver)
};

enum class Intake {
  kTake,             ///< the aggregate or link of the round it awaits
  kResuming,         ///< dropped quietly: not back in a round yet
  kBeforeBroadcast,  ///< rejected: came before this agent's broadcast of the round (a robot)
  kLate,             ///< well-formed, of a round already over (it held: deadline clock)
  kRejected,         ///< malformed, hostile or stale (`reason` says which)
  kNotAwaited,       ///< another run or a later round: dropped quietly
};

struct IntakeVerdict {
  Intake intake = Intake::kTake;
  std::string reason;  ///< kRejected: idl::reject_reason's
};

IntakeVerdict intake_of(const idl::AggregateMsg& msg, const IntakeState& state);
IntakeVerdict intake_of(const idl::LinkMsg& msg, const IntakeState& state);

/// A round's node-to-node link messages (LinkMsg), gathered until all `link_count` are in.
class LinkCollector {
 public:
  enum class Added {
    kDuplicate,  ///< a second message of that transmitter in the round: dropped
    kWaiting,    ///< kept; more links to come
    kComplete,   ///< the round's last: `aggregate` is set and the collector is empty again
  };
  /// Adds the link from msg.transmitter (p~_j = msg.value, xi_ij = msg.weight) of a round with
  /// msg.link_count links; on kComplete, `aggregate` is core::combine_decoded of them all.
  Added add(const idl::LinkMsg& msg, core::Aggregate& aggregate);
  /// A new round (or run): the links gathered are dropped.
  void clear() { links_.clear(); }
  std::size_t size() const { return links_.size(); }

 private:
  std::vector<core::DecodedLink> links_;
};

/// A deadline-clock rejoin waits, with its restored state of round `restored`, for the first tick
/// after that round. What it does with tick `round`:
enum class Resumption {
  kWait,     ///< a tick of the restored round or before: not yet
  kRejoin,   ///< back at this round, with the restored state
  kRunOver,  ///< the final tick: no round left to take part in
};
Resumption resumption_at(std::uint32_t restored, std::uint32_t round, bool final);

}  // namespace otaform::agent
