#pragma once
/// Checks on received messages, for the processes to call before using a sample. Each returns
/// std::nullopt when the message is acceptable, otherwise the reason, naming the field, what
/// arrived and what was expected: "Broadcast.agent = 12, expected < n = 12". Nothing throws:
/// these run in DDS callbacks and the round loop (count, log, drop).
///
/// Freshness: a message of a round older than ReceiveContext::oldest is stale and rejected.
/// Newer rounds are accepted, because samples of different writers are not ordered across topics
/// (a Broadcast(k+1) may overtake Tick(k+1)); buffer them and compare with round_of().

#include <cstdint>
#include <optional>
#include <string>
#include <tuple>

#include "idl/messages.h"
#include "idl/ros2_messages.h"

namespace otaform::idl {

/// (run, round), ordered lexicographically: run 1's round 0 comes after run 0's last round.
struct RoundId {
  std::uint32_t run = 0;
  std::uint32_t round = 0;
};

inline bool operator<(RoundId a, RoundId b) {
  return std::tie(a.run, a.round) < std::tie(b.run, b.round);
}
inline bool operator==(RoundId a, RoundId b) { return a.run == b.run && a.round == b.round; }
inline bool operator!=(RoundId a, RoundId b) { return !(a == b); }
inline bool operator<=(RoundId a, RoundId b) { return !(b < a); }

/// The round a message belongs to (any message with run and round fields).
template <class Msg>
RoundId round_of(const Msg& msg) {
  return RoundId{msg.run, msg.round};
}

/// What the receiving process expects.
struct ReceiveContext {
  int swarm_size = 0;  ///< n: agent ids must be < n
  RoundId oldest;      ///< rounds before this one are stale
  int receiver = -1;   ///< the receiving agent's id for Aggregate and Link messages (-1: any)
  /// The run's radio budget P (channel.radio) for Broadcasts: their slots are powers in [0, P]
  /// and the normalization slot carries P. 0: no radio (it carries 1).
  double power = 0.0;
};

using Rejection = std::optional<std::string>;

/// The longest slot deadline a Tick may carry (seconds of wall clock).
inline constexpr double kMaxSlotDeadline = 86400.0;

/// t, t_next finite and t <= t_next; slot_deadline and agent_lease 0 or in
/// (0, kMaxSlotDeadline].
Rejection reject_reason(const TickMsg& msg, const ReceiveContext& ctx);
/// agent < n, every field finite, slots[kNormalizationSlot] = 1; with a radio (ctx.power > 0)
/// slots[kNormalizationSlot] = P and every component slot a power in [0, P].
Rejection reject_reason(const BroadcastMsg& msg, const ReceiveContext& ctx);
/// agent < n, every field finite, t >= 0.
Rejection reject_reason(const AgentReportMsg& msg, const ReceiveContext& ctx);
/// receiver = ctx.receiver (if set) and < n, last() < n, finite, t <= t_next, and for its own
/// value and each of next: 0 <= contributors <= n, zeta = 0 when !valid.
Rejection reject_reason(const AggregateMsg& msg, const ReceiveContext& ctx);
/// receiver = ctx.receiver (if set), ids < n, finite, weight >= 0, 1 <= link_count <= n.
Rejection reject_reason(const LinkMsg& msg, const ReceiveContext& ctx);
/// agent < n, t, state and reference finite (the state's size is the agent's to check: it
/// knows its dynamics).
Rejection reject_reason(const AgentRestoreMsg& msg, const ReceiveContext& ctx);
/// h none (side 0, no entries) or side n with one value per index, indices strictly increasing
/// and < n * n, values finite in (0, 1]; contributors_total <= n * n, hull_excess finite and
/// >= 0, transmitters <= n, late and held: ids < n, each once.
Rejection reject_reason(const ChannelReportMsg& msg, const ReceiveContext& ctx);

/// Positions a robot's odometry may report: those a scenario may hold (its coordinates are within
/// +-1e9, config/scenario.schema.json), so that no sum of them overflows.
inline constexpr double kMaxOdometryCoordinate = 1e9;
/// How far |q| of an odometry's orientation may be from 1 (a float32 quaternion normalised by
/// its driver is well within).
inline constexpr double kUnitQuaternionTolerance = 1e-3;

/// A robot's odometry for agent `agent` (docs/ros2.md): header.frame_id = "world",
/// child_frame_id = "agent_<agent>", header.stamp.nanosec < 1e9, every number finite (the
/// covariances too), the position within +-kMaxOdometryCoordinate, the orientation a unit
/// quaternion (within kUnitQuaternionTolerance).
Rejection reject_reason(const ros2::OdometryMsg& msg, int agent);

}  // namespace otaform::idl
