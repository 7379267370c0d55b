/// Fuzz target: wire samples. The bytes are taken as a received sample (encapsulation header +
/// CDR) of every message type in turn and deserialized by the TopicDataType that
/// idl::Participant registers; a sample that deserializes is converted (idl/convert.h) and checked
/// (idl/validate.h) in several receiving contexts. Properties:
///   - deserialization refuses (returns false) or succeeds; it never throws (it runs inside
///     DataReader::take_next_sample, on a DDS thread);
///   - converting back (to_wire) serializes to the same bytes as the sample received;
///   - a message that reject_reason accepts is what validate.h promises: ids < n, the receiver
///     asked for, not stale, every number finite (NaN and Inf rejected), t <= t_next, the
///     normalization slot 1, H_k none or the increasing nonzero entries of an n x n matrix with
///     weights in (0, 1], counts in range; for each agent's message of a sample of several
///     agents' broadcasts or reports (idl::entries_of) as for a sample of one.

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "fuzz/fuzz_target.h"
#include "fuzz/wire_samples.h"
#include "idl/validate.h"

namespace {

namespace idl = otaform::idl;
using otaform::fuzz::finding;

const idl::ReceiveContext kContexts[] = {
    {4, {0, 0}, -1},
    {4, {1, 3}, 2},
    {1, {0, 1}, 0},
    {65535, {0, 0}, -1},
};

template <class Vec>
bool finite(const Vec& v) {
  return v.allFinite();
}
bool finite(double v) { return std::isfinite(v); }

void expect(bool promise, const char* type, const char* what) {
  if (!promise) finding(std::string(type) + " accepted by reject_reason although " + what);
}

bool id_ok(int id, const idl::ReceiveContext& ctx) { return id >= 0 && id < ctx.swarm_size; }
bool receiver_ok(int id, const idl::ReceiveContext& ctx) {
  return id_ok(id, ctx) && (ctx.receiver < 0 || id == ctx.receiver);
}
template <class Msg>
bool fresh(const Msg& msg, const idl::ReceiveContext& ctx) {
  return !(idl::round_of(msg) < ctx.oldest);
}

void check_accepted(const idl::TickMsg& m, const idl::ReceiveContext& ctx) {
  expect(fresh(m, ctx), "Tick", "stale");
  expect(finite(m.t) && finite(m.t_next) && m.t <= m.t_next, "Tick", "t, t_next bad");
  expect(
      finite(m.slot_deadline) && m.slot_deadline >= 0.0 && m.slot_deadline <= idl::kMaxSlotDeadline,
      "Tick", "slot_deadline bad");
  expect(finite(m.agent_lease) && m.agent_lease >= 0.0 && m.agent_lease <= idl::kMaxSlotDeadline,
         "Tick", "agent_lease bad");
}

void check_accepted(const idl::BroadcastMsg& m, const idl::ReceiveContext& ctx) {
  expect(id_ok(m.agent, ctx) && fresh(m, ctx), "Broadcast", "id or round bad");
  expect(finite(m.slots) && finite(m.position) && finite(m.heading) && finite(m.reference) &&
             finite(m.state),
         "Broadcast", "not finite");
  expect(m.slots(otaform::core::kNormalizationSlot) == 1.0, "Broadcast", "normalization != 1");
}

void check_accepted(const idl::AgentReportMsg& m, const idl::ReceiveContext& ctx) {
  expect(id_ok(m.agent, ctx) && fresh(m, ctx), "AgentReport", "id or round bad");
  expect(finite(m.t) && finite(m.position) && finite(m.heading) && finite(m.reference) &&
             finite(m.flow_us) && finite(m.state),
         "AgentReport", "not finite");
}

void check_accepted(const idl::AgentRestoreMsg& m, const idl::ReceiveContext& ctx) {
  expect(id_ok(m.agent, ctx), "AgentRestore", "agent bad");
  expect(finite(m.t) && finite(m.state) && finite(m.reference), "AgentRestore", "not finite");
}

void check_accepted(const idl::AggregateMsg& m, const idl::ReceiveContext& ctx) {
  expect(receiver_ok(m.receiver, ctx) && fresh(m, ctx), "Aggregate", "receiver or round bad");
  expect(finite(m.t) && finite(m.t_next) && m.t <= m.t_next && finite(m.nu) && finite(m.zeta),
         "Aggregate", "not finite or t > t_next");
  expect(m.contributors >= 0 && m.contributors <= ctx.swarm_size, "Aggregate", "contributors bad");
  expect(m.valid || m.zeta.isZero(0.0), "Aggregate", "invalid with zeta != 0");
  expect(m.next.empty() || id_ok(m.last(), ctx), "Aggregate", "last receiver bad");
  for (const idl::AggregateValue& v : m.next) {
    expect(finite(v.nu) && finite(v.zeta), "Aggregate", "next value not finite");
    expect(v.contributors >= 0 && v.contributors <= ctx.swarm_size, "Aggregate",
           "next contributors bad");
    expect(v.valid || v.zeta.isZero(0.0), "Aggregate", "next invalid with zeta != 0");
  }
}

void check_accepted(const idl::LinkMsg& m, const idl::ReceiveContext& ctx) {
  expect(receiver_ok(m.receiver, ctx) && id_ok(m.transmitter, ctx) && fresh(m, ctx), "LinkMessage",
         "ids or round bad");
  expect(finite(m.t) && finite(m.t_next) && m.t <= m.t_next && finite(m.value) &&
             finite(m.weight) && m.weight >= 0.0,
         "LinkMessage", "not finite, t > t_next or weight < 0");
  expect(m.link_count >= 1 && m.link_count <= ctx.swarm_size, "LinkMessage", "link_count bad");
}

void check_accepted(const idl::ChannelReportMsg& m, const idl::ReceiveContext& ctx) {
  const long long n = ctx.swarm_size;
  expect(fresh(m, ctx), "ChannelReport", "stale");
  const auto& h = m.h;
  expect(h.side == 0 ? h.index.empty() && h.value.empty() : h.side == n, "ChannelReport",
         "h_side neither 0 (no entries) nor n");
  expect(h.value.size() == h.index.size(), "ChannelReport", "h_value not one per h_index");
  for (std::size_t s = 0; s < h.index.size() && s < h.value.size(); ++s) {
    expect(h.index[s] < static_cast<unsigned long long>(n * n) &&
               (s == 0 || h.index[s] > h.index[s - 1]),
           "ChannelReport", "h_index not increasing within n * n");
    expect(h.value[s] > 0.0 && h.value[s] <= 1.0, "ChannelReport", "h_value not in (0, 1]");
  }
  expect(finite(m.hull_excess) && m.hull_excess >= 0.0, "ChannelReport",
         "hull_excess not finite or < 0");
  expect(m.contributors_total <= n * n, "ChannelReport", "contributors_total > n * n");
  expect(m.transmitters <= n, "ChannelReport", "transmitters > n");
  for (const auto* ids : {&m.late, &m.held}) {
    std::vector<char> seen(static_cast<std::size_t>(n), 0);
    for (int id : *ids) {
      expect(id >= 0 && id < n, "ChannelReport", "late or held id out of 0..n-1");
      expect(!seen[static_cast<std::size_t>(id)]++, "ChannelReport", "late or held id twice");
    }
  }
}

/// What a receiver checks of a sample: the sample, or each agent's message of a sample of
/// several agents' broadcasts or reports (the channel and the orchestrator take them apart).
template <class Msg>
std::vector<Msg> checked_as(const Msg& msg) {
  return {msg};
}
std::vector<idl::BroadcastMsg> checked_as(const idl::BroadcastMsg& msg) {
  return idl::entries_of(msg);
}
std::vector<idl::AgentReportMsg> checked_as(const idl::AgentReportMsg& msg) {
  return idl::entries_of(msg);
}

/// Messages that validate.h does not check (Status, Control, commands: strings and counters).
template <class Msg>
auto check_received(const Msg& msg, int)
    -> decltype(idl::reject_reason(msg, kContexts[0]), void()) {
  for (const Msg& one : checked_as(msg)) {
    for (const idl::ReceiveContext& ctx : kContexts) {
      const idl::Rejection why = idl::reject_reason(one, ctx);
      if (why && why->empty()) finding("reject_reason gave an empty reason");
      if (!why) check_accepted(one, ctx);
    }
  }
}
template <class Msg>
void check_received(const Msg&, long) {}

template <class Msg>
void receive_as(const std::uint8_t* data, std::size_t size) {
  using Traits = idl::WireTraits<Msg>;
  static typename Traits::PubSub type;  // made once: the fuzzer runs millions of inputs
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(size));
  if (size > 0) std::memcpy(payload.data, data, size);
  payload.length = static_cast<std::uint32_t>(size);
  typename Traits::Wire sample;
  if (!type.deserialize(&payload, &sample)) return;  // refused, as DDS drops it
  (void)idl::serialized_size(sample);                // what the traffic counter adds
  Msg msg;
  idl::from_wire(sample, msg);
  typename Traits::Wire again;
  idl::to_wire(msg, again);
  if (otaform::fuzz::serialize_wire<Msg>(again) != otaform::fuzz::serialize_wire<Msg>(sample)) {
    finding(std::string(idl::topic_name(Msg::kTopic)) +
            ": from_wire then to_wire does not give the sample back");
  }
  check_received(msg, 0);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  otaform::fuzz::for_each_message_type([&](auto none) { receive_as<decltype(none)>(data, size); });
  return 0;
}
