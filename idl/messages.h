#pragma once
/// The messages of otaform as plain C++ structs: what the processes write and receive. The
/// generated wire types (idl/otaform.idl) stay inside otaform_idl; idl/convert.cc maps between
/// the two. Field meanings are those of the IDL; ids are 0-based agent indices < n.

#include <cstddef>
#include <cstdint>
#include <string>
#include <tuple>
#include <vector>

#include "core/schedule.h"
#include "core/types.h"
#include "idl/message_types.h"
#include "idl/sparse_weights.h"
#include "idl/topics.h"

namespace otaform::idl {

/// Round k of run `run` happens at t = t_k; the flow that follows lasts until t_next = t_{k+1}.
/// final = true at the last instant (no aggregation follows). Tick(run, 0) starts run `run`.
struct TickMsg {
  static constexpr Topic kTopic = Topic::kTick;
  std::uint32_t run = 0;
  std::uint32_t round = 0;
  double t = 0.0;
  double t_next = 0.0;
  bool final = false;
  /// Wall-clock seconds after its arrival that the channel closes the slot; 0: lockstep.
  double slot_deadline = 0.0;
  /// Wall-clock seconds without a broadcast after which an agent is gone; 0: abort policy.
  double agent_lease = 0.0;
};

/// Tick(run, round) as the schedule has it: t = t_round and t_next = t_{round+1}, final (and
/// t_next = t) at the last instant, with `slot_deadline` (0: lockstep) and no agent lease. What
/// the orchestrator sends, and what the channel service takes for a round whose tick never came
/// (the deadline clock's rounds lost while it was stopped or starved).
inline TickMsg scheduled_tick(std::uint32_t run, std::uint32_t round,
                              const core::Schedule& schedule, double slot_deadline) {
  TickMsg tick;
  tick.run = run;
  tick.round = round;
  tick.t = schedule.t(static_cast<int>(round));
  tick.final = round == static_cast<std::uint32_t>(schedule.rounds());
  tick.t_next = tick.final ? tick.t : schedule.t(static_cast<int>(round) + 1);
  tick.slot_deadline = slot_deadline;
  return tick;
}

/// Agent `agent`'s broadcast of round k: slots = [p~_x, p~_y, 1] (normalization slot last).
/// position, heading, reference: metadata for metrics and geometric channel models.
struct BroadcastMsg {
  static constexpr Topic kTopic = Topic::kBroadcast;
  int agent = 0;
  std::uint32_t run = 0;
  std::uint32_t round = 0;
  core::SlotVector slots = core::SlotVector::Zero();
  core::Vec2 position = core::Vec2::Zero();
  double heading = 0.0;
  core::Vec2 reference = core::Vec2::Zero();
  core::State state;  ///< the full dynamics state (up to core::kMaxStateDim values)
  /// The broadcasts of the same run and round of the further agents the writing process hosts,
  /// one a sample (their own `next` empty): one sample a process and round. Readers take them
  /// apart with entries_of().
  std::vector<BroadcastMsg> next;
};

/// Agent `agent`'s end-of-interval report: its state at t = t_round after the flow over
/// (t_{round-1}, t_round] (round 0: the initial state), the reference held over that interval,
/// the integrator steps and wall time of the flow, and how many messages it has rejected so far.
struct AgentReportMsg {
  static constexpr Topic kTopic = Topic::kAgentReport;
  int agent = 0;
  std::uint32_t run = 0;
  std::uint32_t round = 0;
  double t = 0.0;
  core::Vec2 position = core::Vec2::Zero();
  double heading = 0.0;
  core::Vec2 reference = core::Vec2::Zero();
  std::uint32_t steps = 0;
  double flow_us = 0.0;
  std::uint32_t rejected = 0;
  bool held = false;  ///< round - 1's aggregate came too late: the reference was held
  core::State state;  ///< the full dynamics state at t (what a rejoining agent resumes from)
  /// The reports of the same run and round of further agents of the writing process, as
  /// BroadcastMsg::next.
  std::vector<AgentReportMsg> next;
};

/// The messages one sample of several agents (BroadcastMsg, AgentReportMsg) carries, one agent
/// each, in order: the sample itself without its `next`, then each of `next` with the sample's
/// run and round.
template <class Msg>
std::vector<Msg> entries_of(Msg msg) {
  std::vector<Msg> entries;
  entries.reserve(1 + msg.next.size());
  std::vector<Msg> next = std::move(msg.next);
  msg.next.clear();
  entries.push_back(std::move(msg));
  for (Msg& m : next) {
    m.run = entries.front().run;
    m.round = entries.front().round;
    m.next.clear();
    entries.push_back(std::move(m));
  }
  return entries;
}

/// The inverse of entries_of: one sample per run and round of `messages` (one agent each), in
/// the order of their first message, each with the others of its run and round in `next`.
template <class Msg>
std::vector<Msg> batched(std::vector<Msg> messages) {
  std::vector<Msg> samples;
  std::vector<bool> taken(messages.size(), false);
  for (std::size_t first = 0; first < messages.size(); ++first) {
    if (taken[first]) continue;
    Msg sample = std::move(messages[first]);
    for (std::size_t i = first + 1; i < messages.size(); ++i) {
      if (!taken[i] && messages[i].run == sample.run && messages[i].round == sample.round) {
        sample.next.push_back(std::move(messages[i]));
        taken[i] = true;
      }
    }
    samples.push_back(std::move(sample));
  }
  return samples;
}

/// One receiver's aggregate in a round: nu = superposed slots (nu[kNormalizationSlot] = nu'),
/// zeta = nu[0..1] / nu'. valid = false when nu' = 0 (zeta is then zero).
struct AggregateValue {
  core::SlotVector nu = core::SlotVector::Zero();
  core::Vec2 zeta = core::Vec2::Zero();
  int contributors = 0;
  bool valid = false;
};

/// What receiver `receiver` gets in round k (its AggregateValue's fields), and with it the
/// aggregates of receivers receiver + 1 .. last, next[i] that of receiver + 1 + i: one sample
/// for the receivers one agent process hosts. A receiver alone: last = receiver, next empty.
struct AggregateMsg {
  static constexpr Topic kTopic = Topic::kAggregate;
  int receiver = 0;
  std::uint32_t run = 0;
  std::uint32_t round = 0;
  double t = 0.0;
  double t_next = 0.0;
  core::SlotVector nu = core::SlotVector::Zero();
  core::Vec2 zeta = core::Vec2::Zero();
  int contributors = 0;
  bool valid = false;
  std::vector<AggregateValue> next;

  /// The last receiver of the sample (on the wire as `last`; CheckedType drops a sample whose
  /// `last` is not this).
  int last() const { return receiver + static_cast<int>(next.size()); }
};

/// A message to `receiver` (an AggregateMsg, a LinkMsg) of the round `of` is of (a TickMsg, or a
/// message of that round): its run and round, t and t_next (the flow interval that follows).
template <class Msg, class Of>
Msg addressed(int receiver, const Of& of) {
  Msg m;
  m.receiver = receiver;
  m.run = of.run;
  m.round = of.round;
  m.t = of.t;
  m.t_next = of.t_next;
  return m;
}

/// Receiver `receiver`'s own message out of `msg`, whose receiver..last() must hold it (no
/// next).
inline AggregateMsg aggregate_of(const AggregateMsg& msg, int receiver) {
  AggregateMsg own = addressed<AggregateMsg>(receiver, msg);
  const AggregateValue value =
      receiver == msg.receiver ? AggregateValue{msg.nu, msg.zeta, msg.contributors, msg.valid}
                               : msg.next.at(static_cast<std::size_t>(receiver - msg.receiver - 1));
  own.nu = value.nu;
  own.zeta = value.zeta;
  own.contributors = value.contributors;
  own.valid = value.valid;
  return own;
}

/// One sample for receivers first..first + values.size() - 1 (values non-empty), of the run,
/// round and interval of `header`.
inline AggregateMsg aggregates_for(int first, const std::vector<AggregateValue>& values,
                                   const AggregateMsg& header) {
  AggregateMsg msg = header;
  msg.receiver = first;
  msg.nu = values.front().nu;
  msg.zeta = values.front().zeta;
  msg.contributors = values.front().contributors;
  msg.valid = values.front().valid;
  msg.next.assign(values.begin() + 1, values.end());
  return msg;
}

/// Node-to-node baseline: the message of one active link transmitter -> receiver in round k.
/// The receiver combines sum(weight * value) / sum(weight) once it holds link_count of them.
struct LinkMsg {
  static constexpr Topic kTopic = Topic::kLink;
  int receiver = 0;
  int transmitter = 0;
  std::uint32_t run = 0;
  std::uint32_t round = 0;
  double t = 0.0;
  double t_next = 0.0;
  core::Vec2 value = core::Vec2::Zero();
  double weight = 0.0;
  int link_count = 0;
};

/// The channel's account of round k. h = realised H_k as its nonzero entries (side n), or side 0
/// when not sent (idl/sparse_weights.h: sparse_weights, dense_weights).
/// hull_excess = core::hull_excess of the round; events = timeline events (scheduled or
/// injected) that took effect in it; injected = JSON array of the injected ones
/// ([{"issuer", "seq", "event"}]), empty when none.
struct ChannelReportMsg {
  static constexpr Topic kTopic = Topic::kChannelReport;
  std::uint32_t run = 0;
  std::uint32_t round = 0;
  std::uint32_t active_links = 0;
  std::uint32_t slot_uses = 0;
  std::uint32_t contributors_total = 0;
  double hull_excess = 0.0;
  std::uint32_t events = 0;
  std::string injected;
  SparseWeights h;
  std::uint32_t transmitters = 0;  ///< transmitters in the sums
  std::vector<int> late;           ///< transmitters whose broadcast missed the slot
  std::vector<int> held;           ///< receivers the timeline holds in this round
  /// per transmitter (n entries, or none when nothing was clipped): the component slots its
  /// radio's budget clipped, 0..kDim
  std::vector<int> clipped;
  std::vector<int> unnormalized;  ///< receivers whose nu' was not positive (they held)
};

/// Process roles, as carried in StatusMsg::role.
inline constexpr const char* kRoleAgent = "agent";
inline constexpr const char* kRoleChannel = "channel";
inline constexpr const char* kRoleOrchestrator = "orchestrator";
/// `otaform inject`'s participants (runtime/channel_command_client.h): passers-by, not a
/// deployment's processes; its scout, which looks for the deployment to talk to, has an id of
/// its own and is not another deployment either.
inline constexpr const char* kRoleInject = "inject";

/// Hello / status of a process. name is the key (unique per process, e.g. "agent-3");
/// id = agent id, -1 for the channel and the orchestrator; state e.g. "ready", "failed", "done".
struct StatusMsg {
  static constexpr Topic kTopic = Topic::kStatus;
  std::string name;
  std::string role;
  int id = -1;
  std::string scenario_hash;
  std::uint32_t pid = 0;
  std::string state;
  std::string detail;
};

/// Orchestrator -> all: command e.g. "shutdown", "abort"; seq increases per command.
struct ControlMsg {
  static constexpr Topic kTopic = Topic::kControl;
  std::uint32_t seq = 0;
  std::string command;
};

/// otaform inject -> channel: one timeline event as JSON (config/channel_command.h), applied to
/// the run in progress. (issuer, seq) identifies it: a repeat is answered again, not re-applied.
struct ChannelCommandMsg {
  static constexpr Topic kTopic = Topic::kChannelCommand;
  std::string issuer;
  std::uint32_t seq = 0;
  std::string body;
};

/// channel -> issuer: accepted (the event takes effect from round applied_round of run `run`,
/// at t = applied_t; event = the resolved event as a timeline entry) or refused with a reason.
struct ChannelCommandAckMsg {
  static constexpr Topic kTopic = Topic::kChannelCommandAck;
  std::string issuer;
  std::uint32_t seq = 0;
  bool accepted = false;
  std::string reason;
  std::uint32_t run = 0;
  std::uint32_t applied_round = 0;
  double applied_t = 0.0;
  std::string event;
};

/// orchestrator -> a rejoining agent: the answer to its Status "rejoining" (detail {"nonce": N}).
/// accepted: resume run `run` from `state` and `reference`, its report of round `round` at t, at
/// once (awaiting round `round`'s aggregate) or, when at_next_tick, at the round of the next Tick
/// after `round`. Refused: reason says why (the agent exits).
struct AgentRestoreMsg {
  static constexpr Topic kTopic = Topic::kAgentRestore;
  int agent = 0;
  std::uint32_t nonce = 0;
  bool accepted = false;
  std::string reason;
  std::uint32_t run = 0;
  std::uint32_t round = 0;
  double t = 0.0;
  core::State state;
  core::Vec2 reference = core::Vec2::Zero();
  bool at_next_tick = false;
};

/// orchestrator -> a rejoining channel service: the answer to its Status "rejoining" (detail
/// {"nonce": N}). accepted: take over run `run` at round `round` with `events`, the JSON array of
/// the timeline events the lost channel reported (as ChannelReportMsg::injected has them).
/// Refused: reason says why (the channel service exits).
struct ChannelRestoreMsg {
  static constexpr Topic kTopic = Topic::kChannelRestore;
  std::uint32_t nonce = 0;
  bool accepted = false;
  std::string reason;
  std::uint32_t run = 0;
  std::uint32_t round = 0;
  std::string events;
};

// Each struct names the topic the list gives it.
#define OTAFORM_CHECK_TOPIC(Msg, Wire, topic, name) \
  static_assert(Msg::kTopic == Topic::topic, #Msg " must carry Topic::" #topic);
OTAFORM_MESSAGE_TYPES(OTAFORM_CHECK_TOPIC)
#undef OTAFORM_CHECK_TOPIC

namespace detail {
template <class First, class... Rest>
struct TupleOfRest {
  using type = std::tuple<Rest...>;
};
}  // namespace detail

/// Every message type, in the order of idl/message_types.h.
#define OTAFORM_MESSAGE_TYPE(Msg, Wire, topic, name) , Msg
using AllMessages = detail::TupleOfRest<void OTAFORM_MESSAGE_TYPES(OTAFORM_MESSAGE_TYPE)>::type;
#undef OTAFORM_MESSAGE_TYPE

/// Calls f(Msg{}) for every message type, in that order.
template <class F>
void for_each_message_type(F&& f) {
  std::apply([&](auto... none) { (f(none), ...); }, AllMessages{});
}

}  // namespace otaform::idl
