#pragma once
/// What the channel service makes of a round, apart from DDS: the round's input from the
/// broadcasts that made its slot, and from core::ChannelRound's outcome the messages it
/// publishes (the Aggregate samples, or the node-to-node LinkMessages, and the ChannelReport).
/// Protocol: docs/runtime.md#otaform-channel.

#include <optional>
#include <utility>
#include <vector>

#include "channel/commands.h"
#include "core/channel_round.h"
#include "idl/messages.h"

namespace otaform::channel {

/// The round's input: every transmitter's slots and position from its broadcast; one whose
/// broadcast is not in (its slot closed without it: the deadline clock) is absent.
core::RoundInput round_input(const std::vector<std::optional<idl::BroadcastMsg>>& broadcasts);

/// The node-to-node messages of a round of n receivers, receiver by receiver: one per decoded
/// link, each with the count of its receiver's; a receiver that decoded nothing (its own
/// broadcast dropped, no neighbour heard) still gets one, of weight 0, so that it completes the
/// round holding its reference.
std::vector<idl::LinkMsg> link_messages(const idl::TickMsg& tick, const core::RoundOutcome& outcome,
                                        int n);

/// The Aggregate samples of a round of n receivers: one per group [first, last] of `groups`
/// (runtime::aggregate_samples), cut at n - 1 (a run may have fewer agents than the deployment);
/// a group wholly beyond the run has none.
std::vector<idl::AggregateMsg> aggregate_samples(const idl::TickMsg& tick,
                                                 const core::RoundOutcome& outcome,
                                                 const std::vector<std::pair<int, int>>& groups,
                                                 int n);

/// The ChannelReport of the round of `tick` (n agents): the outcome's counts and H_k, the late,
/// held and unnormalized agents, the clipped slots when a radio clipped any, and the
/// `injections` of the run that take effect in this round (as their records, a JSON array).
idl::ChannelReportMsg channel_report(const idl::TickMsg& tick, const core::RoundOutcome& outcome,
                                     int n, const std::vector<Injection>& injections);

}  // namespace otaform::channel
