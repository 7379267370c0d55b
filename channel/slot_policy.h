#pragma once
/// The channel service's decisions about slots and lost agents, apart from DDS (the node,
/// channel/channel_node.h, feeds them what arrives and when; tests/channel test them alone):
///   - AgentLeases: who is out of a run (--on-fault continue, Tick.agent_lease > 0): an agent
///     silent for longer than the lease leaves from the next round, and is back from the round of
///     a broadcast of it that comes in time for its slot;
///   - slot_closed: when a round's slot closes (every broadcast of those still in, or, under the
///     deadline clock, its deadline or a later round's tick);
/// Protocol: docs/runtime.md#otaform-channel.

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/scenario.h"
#include "idl/messages.h"

namespace otaform::channel {

using SteadyClock = std::chrono::steady_clock;

/// The leases of the agents of one run: when each was last heard, and the rounds from which it
/// is out of the run and back.
class AgentLeases {
 public:
  /// A new run of `agents` agents, every one heard at `now` and in the run.
  void reset(std::size_t agents, SteadyClock::time_point now);
  std::size_t size() const { return last_heard_.size(); }

  /// A broadcast of `agent` came at `now` (in time or late: a late agent is not a lost one).
  /// Ignored for an id beyond the run's.
  void heard(std::size_t agent, SteadyClock::time_point now);

  /// An agent that leaves: out from round `from`, silent for `silent_s` seconds.
  struct Departure {
    std::size_t agent = 0;
    int from = 0;
    double silent_s = 0.0;
  };
  /// The slot of round `next - 1` closes at `now` with lease `lease_s`: every agent in the run
  /// not heard from for longer than the lease leaves from round `next`. Returns them, ascending.
  std::vector<Departure> expire(double lease_s, int next, SteadyClock::time_point now);

  /// Whether `agent` has left and not come back (as of the latest event).
  bool away(std::size_t agent) const;
  /// Whether `agent` is out of the run in `round` (it left by then and was not back by then).
  bool gone(std::size_t agent, int round) const;
  /// The round from which `agent` is out (-1: it never left).
  int departed_from(std::size_t agent) const;
  /// How many broadcasts the slot of `round` awaits: one per agent but those gone in it whose
  /// broadcast is not in. `has_broadcast(j)`: agent j's broadcast of the round is in. O(agents
  /// that ever left), not O(n).
  template <class HasBroadcast>
  int awaited(int round, HasBroadcast&& has_broadcast) const {
    int awaited = static_cast<int>(size());
    for (const std::size_t j : ever_departed_) {
      if (!has_broadcast(j) && gone(j, round)) --awaited;
    }
    return awaited;
  }

  /// `agent`, away, is back from `round` (its broadcast of it came at `now`, in time for the
  /// slot). Returns the seconds since it was last heard before it left.
  double take_back(std::size_t agent, int round, SteadyClock::time_point now);

  /// The process's loop ran at `last_pass` and again at `now`, stopped or starved in between:
  /// the agents' silence over the gap is not theirs (runtime::forgive_stopped_gap).
  void forgive_gap(SteadyClock::time_point last_pass, SteadyClock::time_point now);

  /// A rejoining channel service takes over the lost one's departures and returns (the timeline
  /// events it reported).
  void restore_departure(std::size_t agent, int from);
  void restore_return(std::size_t agent, int from);

 private:
  void note_departed(std::size_t agent);

  std::vector<SteadyClock::time_point> last_heard_;
  /// The last broadcast before the latest departure.
  std::vector<SteadyClock::time_point> heard_before_leaving_;
  std::vector<int> departed_from_;  ///< the round from which it is out of the run, -1
  /// The round from which it is back after its latest departure (when >= departed_from_), -1.
  std::vector<int> back_from_;
  std::vector<std::size_t> ever_departed_;  ///< agents that left at least once, each once
  std::vector<char> listed_;                ///< per agent: in ever_departed_
};

/// Whether a round's slot is closed at `now`: `received` of the `awaited` broadcasts are in
/// (AgentLeases::awaited), and, under the deadline clock (`closes_at` set), whether its
/// deadline has passed or a later round's tick has come (`later_tick`). Lockstep (no
/// `closes_at`) waits for every broadcast.
bool slot_closed(int received, int awaited, std::optional<SteadyClock::time_point> closes_at,
                 bool later_tick, SteadyClock::time_point now);

/// Whether a message of round `id` is further ahead of the channel's current round than it
/// buffers: `lookahead` rounds of the current run, or the first `lookahead` of the next. Lockstep
/// keeps at most the current and the next round in flight, so anything further is a faulty or
/// hostile sender; under a deadline clock the agents follow the ticks, not the channel, which may
/// lag behind by as many rounds as it was stopped or starved for: a wider, still bounded, window.
bool beyond_lookahead(idl::RoundId id, idl::RoundId current, std::uint32_t lookahead);

/// A timeline event the channel records of its own (an agent out of the run, or back), and why.
struct LeaseEvent {
  core::ChannelEvent event;
  std::string cause;
};
/// `departure` as the event that replays it (leave from its round) and its cause.
LeaseEvent departure_event(const AgentLeases::Departure& departure, double lease_s);
/// Agent `agent` back in the run from `round` (its broadcast of it came in time, `away_s` after
/// it was last heard; it left from `departed_from`): join, with the broadcast's state and
/// reference as its restore.
LeaseEvent return_event(int agent, std::uint32_t round, const core::State& state,
                        const core::Vec2& reference, double away_s, int departed_from);

}  // namespace otaform::channel
