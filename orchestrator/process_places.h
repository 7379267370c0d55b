#pragma once
/// The orchestrator's fault policy as one state machine per place of a run: the channel service
/// and each agent. Apart from DDS and unit-tested (tests/orchestrator/process_places_test.cc),
/// it decides what a process asking to take a place (otaform-agent / otaform-channel --rejoin)
/// is answered, from the place's state and orchestrator/rejoin_policy.h:
///
///            report                 silent for the lease (lockstep, paced) or
///   +-----> kInRun ---------------> taken out by the channel (deadline)
///   |         ^                          |
///   |         | the replacement's        v
///   |         | first report          kLost <-------------------------------+
///   |         |                          | a replacement asks: accepted     | the replacement
///   |       kReplacing <-----------------+ (asked earlier: it waited)       | silent for the
///   |         |                                                             | lease since it
///   +---------+-------------------------------------------------------------+ was accepted
///     (a report of the process that was lost, or of its replacement)
///
/// Overlapping faults are sequences of these: a replacement that asks before the lease runs out
/// waits (kInRun, then accepted once kLost); a replacement that dies while it waits never
/// reports and the next one is decided alone; a replacement that dies after it was accepted
/// leaves the place kReplacing until it has been silent for the lease since its acceptance, and
/// the next one is accepted then (never two live replacements of one place); the process that
/// was lost reporting after a replacement asked refuses that replacement; the channel's place
/// and an agent's are independent (an agent lost while the channel is down is decided as any
/// other).

#include <chrono>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "orchestrator/rejoin_policy.h"

namespace otaform::orchestrator {

enum class PlaceState {
  kInRun,      ///< its process reports (or has been silent for less than the lease)
  kLost,       ///< silent for the lease, or taken out of the run by the channel (deadline)
  kReplacing,  ///< a replacement was accepted; its first report brings the place back
};

const char* place_state_name(PlaceState state);

/// Which place: the channel service, or agent `agent`.
struct Place {
  bool channel = false;
  int agent = -1;
  static Place of_channel() { return {true, -1}; }
  static Place of_agent(int i) { return {false, i}; }
  bool operator<(const Place& o) const {
    return std::pair(channel, agent) < std::pair(o.channel, o.agent);
  }
};

/// A replacement: its participant's name and the nonce of its Status "rejoining".
using ReplacementKey = std::pair<std::string, std::uint32_t>;

struct PlacePolicy {
  bool continue_on_fault = false;
  double lease_s = 0.0;   ///< --agent-lease
  bool deadline = false;  ///< the deadline clock (the channel takes lost agents out)
};

class ProcessPlaces {
 public:
  using Clock = std::chrono::steady_clock;

  /// The places of a run of `agents` agents that starts at `start` (every place kInRun, nothing
  /// reported yet, silent since `start`).
  ProcessPlaces(int agents, PlacePolicy policy, Clock::time_point start);

  /// A report from the place's process (an AgentReport, a ChannelReport) at `now`. True when it
  /// is the first since a replacement was accepted: the replacement holds the place now (a
  /// restart to record; one accepted that never reported is none).
  bool reported(Place place, Clock::time_point now);
  /// Deadline clock: whether the channel has agent `agent` out of the run now.
  void set_departed(int agent, bool departed);

  /// The place's state at `now`.
  PlaceState state(Place place, Clock::time_point now) const;
  /// Whether the place's process has reported at all in this run.
  bool has_reported(Place place) const;

  /// Replacement `key` asks for `place` at `now` (again and again until answered): accept,
  /// refuse or wait, with the reason. An accepted one makes the place kReplacing. Unknown agents
  /// are refused.
  RejoinDecision ask(Place place, const ReplacementKey& key, Clock::time_point now);

 private:
  struct Slot {
    bool reported = false;
    Clock::time_point last_report;
    bool departed = false;                         ///< deadline: the channel has it out of the run
    std::optional<Clock::time_point> accepted_at;  ///< kReplacing since
    std::optional<ReplacementKey> accepted;        ///< the replacement accepted
  };
  Slot* slot(Place place);
  const Slot* slot(Place place) const;
  /// Seconds the place's holder has been silent at `now`: since its last report, or since its
  /// replacement was accepted.
  double silent_s(const Slot& s, Clock::time_point now) const;

  PlacePolicy policy_;
  Slot channel_;
  std::vector<Slot> agents_;
  std::map<ReplacementKey, Clock::time_point> asked_;  ///< when each replacement first asked
};

}  // namespace otaform::orchestrator
