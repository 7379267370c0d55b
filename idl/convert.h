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

/// Each message to and from its wire type (a ChannelReport's h travels as it is, its nonzero
/// entries: idl/sparse_weights.h; validate.h checks it).
#define OTAFORM_DECLARE_CONVERSIONS(Msg, Wire, topic, name) \
  void to_wire(const Msg& msg, wire::Wire& out);            \
  void from_wire(const wire::Wire& in, Msg& out);
OTAFORM_MESSAGE_TYPES(OTAFORM_DECLARE_CONVERSIONS)
#undef OTAFORM_DECLARE_CONVERSIONS

/// Serialized payload of a sample as it goes on the wire: CDR plus the 4-byte encapsulation header
/// (what the generated TopicDataType's getSerializedSizeProvider returns).
template <class Wire>
std::uint32_t serialized_size(const Wire& sample) {
  return static_cast<std::uint32_t>(Wire::getCdrSerializedSize(sample)) + 4U;
}

/// The generated wire type and its TopicDataType for each message (deserialize never throws).
template <class Msg>
struct WireTraits;
#define OTAFORM_WIRE_TRAITS(Msg, Wire_, topic, name)     \
  template <>                                            \
  struct WireTraits<Msg> {                               \
    using Wire = wire::Wire_;                            \
    using PubSub = CheckedType<wire::Wire_##PubSubType>; \
  };
OTAFORM_MESSAGE_TYPES(OTAFORM_WIRE_TRAITS)
#undef OTAFORM_WIRE_TRAITS

}  // namespace otaform::idl
