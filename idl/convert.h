#pragma once
/// Wire <-> message conversions, in one place. INTERNAL to otaform_idl: this header includes the
/// fastddsgen output, which is only on the target's private include path. Processes use the plain
/// structs of idl/messages.h through idl/participant.h.
///
/// Conversions write into an existing object so that a reused sample does not allocate (the
/// fixed-size types never do). Ids are narrowed to uint16 on the way out: Participant checks
/// n <= 65535 at start-up, and validate.h rejects ids >= n on the way in.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "idl/checked_type.h"
#include "idl/messages.h"
#include "otaform.h"
#include "otaformPubSubTypes.h"

namespace otaform::wire {

/// What Fast CDR does not check (idl/checked_type.h): the state sequences hold at most
/// core::kMaxStateDim values, an Aggregate's `last` agrees with its `next`, and the next_* of a
/// sample of several agents' broadcasts or reports agree with its next_agent.
template <class Wire>
bool within_bounds(const Wire&) {
  return true;
}
/// The states of a sample's further agents: one size each, at most core::kMaxStateDim, and as
/// many values as the sizes add up to.
inline bool states_within_bounds(std::size_t m, const std::vector<std::uint8_t>& sizes,
                                 const std::vector<double>& values) {
  if (sizes.size() != m) return false;
  std::size_t total = 0;
  for (const std::uint8_t size : sizes) {
    if (size > core::kMaxStateDim) return false;
    total += size;
  }
  return values.size() == total;
}
/// A Broadcast's or AgentReport's next_* hold one entry per next_agent (idl/otaform.idl).
inline bool within_bounds(const Broadcast& b) {
  const std::size_t m = b.next_agent().size();
  return b.state().size() <= core::kMaxStateDim && b.next_slots().size() == 3 * m &&
         b.next_position().size() == 2 * m && b.next_heading().size() == m &&
         b.next_reference().size() == 2 * m &&
         states_within_bounds(m, b.next_state_size(), b.next_state());
}
inline bool within_bounds(const AgentReport& r) {
  const std::size_t m = r.next_agent().size();
  return r.state().size() <= core::kMaxStateDim && r.next_t().size() == m &&
         r.next_position().size() == 2 * m && r.next_heading().size() == m &&
         r.next_reference().size() == 2 * m && r.next_steps().size() == m &&
         r.next_flow_us().size() == m && r.next_rejected().size() == m &&
         r.next_held().size() == m && states_within_bounds(m, r.next_state_size(), r.next_state());
}
inline bool within_bounds(const AgentRestore& r) { return r.state().size() <= core::kMaxStateDim; }
/// An Aggregate's last receiver is receiver + its next values (the filters deliver on it), each
/// of them complete.
inline bool within_bounds(const Aggregate& a) {
  if (a.last() < a.receiver()) return false;
  const std::size_t next = a.last() - a.receiver();
  return a.next_nu().size() == 3 * next && a.next_zeta().size() == 2 * next &&
         a.next_contributors().size() == next && a.next_valid().size() == next;
}

}  // namespace otaform::wire

namespace otaform::idl {

void to_wire(const TickMsg& msg, wire::Tick& out);
void from_wire(const wire::Tick& in, TickMsg& out);
void to_wire(const BroadcastMsg& msg, wire::Broadcast& out);
void from_wire(const wire::Broadcast& in, BroadcastMsg& out);
void to_wire(const AgentReportMsg& msg, wire::AgentReport& out);
void from_wire(const wire::AgentReport& in, AgentReportMsg& out);
void to_wire(const AggregateMsg& msg, wire::Aggregate& out);
void from_wire(const wire::Aggregate& in, AggregateMsg& out);
void to_wire(const LinkMsg& msg, wire::LinkMessage& out);
void from_wire(const wire::LinkMessage& in, LinkMsg& out);
/// h travels as it is (its nonzero entries, idl/sparse_weights.h); validate.h checks it.
void to_wire(const ChannelReportMsg& msg, wire::ChannelReport& out);
void from_wire(const wire::ChannelReport& in, ChannelReportMsg& out);
void to_wire(const StatusMsg& msg, wire::Status& out);
void from_wire(const wire::Status& in, StatusMsg& out);
void to_wire(const ControlMsg& msg, wire::Control& out);
void from_wire(const wire::Control& in, ControlMsg& out);
void to_wire(const ChannelCommandMsg& msg, wire::ChannelCommand& out);
void from_wire(const wire::ChannelCommand& in, ChannelCommandMsg& out);
void to_wire(const ChannelCommandAckMsg& msg, wire::ChannelCommandAck& out);
void from_wire(const wire::ChannelCommandAck& in, ChannelCommandAckMsg& out);
void to_wire(const AgentRestoreMsg& msg, wire::AgentRestore& out);
void from_wire(const wire::AgentRestore& in, AgentRestoreMsg& out);
void to_wire(const ChannelRestoreMsg& msg, wire::ChannelRestore& out);
void from_wire(const wire::ChannelRestore& in, ChannelRestoreMsg& out);

/// Serialized payload of a sample as it goes on the wire: CDR plus the 4-byte encapsulation header
/// (what the generated TopicDataType's getSerializedSizeProvider returns).
template <class Wire>
std::uint32_t serialized_size(const Wire& sample) {
  return static_cast<std::uint32_t>(Wire::getCdrSerializedSize(sample)) + 4U;
}

/// The generated wire type and its TopicDataType for each message (deserialize never throws).
template <class Msg>
struct WireTraits;
template <>
struct WireTraits<TickMsg> {
  using Wire = wire::Tick;
  using PubSub = CheckedType<wire::TickPubSubType>;
};
template <>
struct WireTraits<BroadcastMsg> {
  using Wire = wire::Broadcast;
  using PubSub = CheckedType<wire::BroadcastPubSubType>;
};
template <>
struct WireTraits<AgentReportMsg> {
  using Wire = wire::AgentReport;
  using PubSub = CheckedType<wire::AgentReportPubSubType>;
};
template <>
struct WireTraits<AggregateMsg> {
  using Wire = wire::Aggregate;
  using PubSub = CheckedType<wire::AggregatePubSubType>;
};
template <>
struct WireTraits<LinkMsg> {
  using Wire = wire::LinkMessage;
  using PubSub = CheckedType<wire::LinkMessagePubSubType>;
};
template <>
struct WireTraits<ChannelReportMsg> {
  using Wire = wire::ChannelReport;
  using PubSub = CheckedType<wire::ChannelReportPubSubType>;
};
template <>
struct WireTraits<StatusMsg> {
  using Wire = wire::Status;
  using PubSub = CheckedType<wire::StatusPubSubType>;
};
template <>
struct WireTraits<ControlMsg> {
  using Wire = wire::Control;
  using PubSub = CheckedType<wire::ControlPubSubType>;
};

template <>
struct WireTraits<ChannelCommandMsg> {
  using Wire = wire::ChannelCommand;
  using PubSub = CheckedType<wire::ChannelCommandPubSubType>;
};
template <>
struct WireTraits<ChannelCommandAckMsg> {
  using Wire = wire::ChannelCommandAck;
  using PubSub = CheckedType<wire::ChannelCommandAckPubSubType>;
};
template <>
struct WireTraits<AgentRestoreMsg> {
  using Wire = wire::AgentRestore;
  using PubSub = CheckedType<wire::AgentRestorePubSubType>;
};
template <>
struct WireTraits<ChannelRestoreMsg> {
  using Wire = wire::ChannelRestore;
  using PubSub = CheckedType<wire::ChannelRestorePubSubType>;
};

}  // namespace otaform::idl
