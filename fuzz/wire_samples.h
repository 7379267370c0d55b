#pragma once
/// The wire types as the fuzzers see them: one sample of every message type (the wire seed
/// corpus), and serialization through the TopicDataType that idl::Participant registers, so the
/// bytes are exactly those a DataWriter puts on the wire (4-byte encapsulation header + CDR).

#include <cstdint>
#include <limits>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "idl/convert.h"

namespace otaform::fuzz {

using idl::AllMessages;
using idl::for_each_message_type;

/// The bytes a DataWriter of Msg sends for `sample`.
template <class Msg>
std::vector<std::uint8_t> serialize_wire(typename idl::WireTraits<Msg>::Wire& sample) {
  static typename idl::WireTraits<Msg>::PubSub type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&sample)());
  if (!type.serialize(&sample, &payload)) return {};
  return {payload.data, payload.data + payload.length};
}

template <class Msg>
std::vector<std::uint8_t> serialize_message(const Msg& msg) {
  typename idl::WireTraits<Msg>::Wire sample;
  idl::to_wire(msg, sample);
  return serialize_wire<Msg>(sample);
}

/// Named samples of one message type: an acceptable one and a few that validate.h rejects.
template <class Msg>
std::vector<std::pair<std::string, Msg>> sample_messages();

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
inline constexpr double kInf = std::numeric_limits<double>::infinity();

template <>
inline std::vector<std::pair<std::string, idl::TickMsg>> sample_messages() {
  return {{"ok", {0, 3, 0.3, 0.4, false}},
          {"deadline", {0, 4, 0.4, 0.5, false, 0.05, 2.0}},
          {"final", {1, 300, 30.0, 30.0, true}},
          {"nan", {0, 1, kNaN, 0.2, false}},
          {"backwards", {0, 1, 0.5, 0.2, false}}};
}

template <>
inline std::vector<std::pair<std::string, idl::BroadcastMsg>> sample_messages() {
  idl::BroadcastMsg ok;
  ok.agent = 2;
  ok.run = 0;
  ok.round = 5;
  ok.slots << 1.5, -2.0, 1.0;
  ok.position << 2.5, -1.0;
  ok.heading = 0.7;
  ok.reference << 1.0, 1.0;
  ok.state = core::State(3);
  ok.state << 2.5, -1.0, 0.7;
  idl::BroadcastMsg inf = ok;
  inf.position(1) = kInf;
  idl::BroadcastMsg slot = ok;
  slot.slots(2) = 0.5;
  idl::BroadcastMsg id = ok;
  id.agent = 65535;
  // The broadcasts of agents 2, 3 and 4 in one sample (a process hosting several agents).
  idl::BroadcastMsg several = ok;
  idl::BroadcastMsg other = ok;
  other.agent = 3;
  several.next.push_back(other);
  other.agent = 4;
  other.state = core::State(2);
  other.state << 0.5, -0.5;
  several.next.push_back(other);
  idl::BroadcastMsg several_nan = several;
  several_nan.next[1].reference(0) = kNaN;
  return {{"ok", ok}, {"inf", inf},         {"slot", slot},
          {"id", id}, {"several", several}, {"several_nan", several_nan}};
}

template <>
inline std::vector<std::pair<std::string, idl::AgentReportMsg>> sample_messages() {
  idl::AgentReportMsg ok;
  ok.agent = 1;
  ok.round = 7;
  ok.t = 0.7;
  ok.position << 0.1, 0.2;
  ok.heading = -3.0;
  ok.reference << 4.0, 5.0;
  ok.steps = 100;
  ok.flow_us = 12.5;
  ok.state = core::State(4);
  ok.state << 0.1, 0.2, -0.5, 0.25;
  idl::AgentReportMsg nan = ok;
  nan.flow_us = kNaN;
  idl::AgentReportMsg state = ok;
  state.state(3) = kInf;
  // The reports of agents 1 and 2 in one sample.
  idl::AgentReportMsg several = ok;
  idl::AgentReportMsg other = ok;
  other.agent = 2;
  other.held = true;
  other.state = core::State(3);
  other.state << 1.0, 2.0, 3.0;
  several.next.push_back(other);
  return {{"ok", ok}, {"nan", nan}, {"state", state}, {"several", several}};
}

template <>
inline std::vector<std::pair<std::string, idl::AggregateMsg>> sample_messages() {
  idl::AggregateMsg ok;
  ok.receiver = 3;
  ok.round = 2;
  ok.t = 0.2;
  ok.t_next = 0.3;
  ok.nu << 1.0, 2.0, 2.0;
  ok.zeta << 0.5, 1.0;
  ok.contributors = 2;
  ok.valid = true;
  idl::AggregateMsg invalid = ok;
  invalid.valid = false;
  idl::AggregateMsg nan = ok;
  nan.zeta(0) = kNaN;
  // The aggregates of receivers 3..5 in one sample (a process hosting several agents).
  idl::AggregateMsg several = ok;
  several.next = {{ok.nu, ok.zeta, 1, true}, {ok.nu, ok.zeta, 2, true}};
  idl::AggregateMsg several_nan = several;
  several_nan.next[1].nu(1) = kNaN;
  return {{"ok", ok},
          {"invalid", invalid},
          {"nan", nan},
          {"several", several},
          {"several_nan", several_nan}};
}

template <>
inline std::vector<std::pair<std::string, idl::LinkMsg>> sample_messages() {
  idl::LinkMsg ok;
  ok.receiver = 1;
  ok.transmitter = 2;
  ok.round = 4;
  ok.t = 0.4;
  ok.t_next = 0.5;
  ok.value << -1.0, 3.0;
  ok.weight = 0.25;
  ok.link_count = 3;
  idl::LinkMsg negative = ok;
  negative.weight = -1.0;
  return {{"ok", ok}, {"negative", negative}};
}

template <>
inline std::vector<std::pair<std::string, idl::ChannelReportMsg>> sample_messages() {
  idl::ChannelReportMsg ok;
  ok.round = 9;
  ok.active_links = 5;
  ok.slot_uses = 3;
  ok.contributors_total = 9;
  ok.hull_excess = 0.0;
  ok.events = 1;
  ok.injected = R"([{"issuer":"inject-1","seq":1,"event":{"round":9,"leave":[1]}}])";
  ok.h = idl::sparse_weights(core::Matrix::Identity(4, 4));
  ok.transmitters = 3;
  ok.late = {2};
  ok.held = {0, 3};
  idl::ChannelReportMsg no_h = ok;
  no_h.h = {};
  no_h.injected.clear();
  idl::ChannelReportMsg wrong_side = ok;
  wrong_side.h.side = 5;
  idl::ChannelReportMsg unordered = ok;
  std::swap(unordered.h.index[1], unordered.h.index[2]);
  idl::ChannelReportMsg above_one = ok;
  above_one.h.value[3] = 1.5;
  idl::ChannelReportMsg unpaired = ok;
  unpaired.h.value.pop_back();
  return {{"ok", ok},
          {"no_h", no_h},
          {"wrong_side", wrong_side},
          {"unordered", unordered},
          {"above_one", above_one},
          {"unpaired", unpaired}};
}

template <>
inline std::vector<std::pair<std::string, idl::StatusMsg>> sample_messages() {
  return {{"ok", {"agent-3", idl::kRoleAgent, 3, "0123456789abcdef", 4242, "ready", "{}"}}};
}

template <>
inline std::vector<std::pair<std::string, idl::ControlMsg>> sample_messages() {
  return {{"ok", {7, "shutdown"}}};
}

template <>
inline std::vector<std::pair<std::string, idl::ChannelCommandMsg>> sample_messages() {
  return {{"ok", {"inject-1", 1, R"({"coefficients": {"kind": "rayleigh"}})"}}};
}

template <>
inline std::vector<std::pair<std::string, idl::ChannelCommandAckMsg>> sample_messages() {
  return {{"ok", {"inject-1", 1, true, "", 0, 131, 13.1, R"({"round":131,"leave":[3]})"}}};
}

template <>
inline std::vector<std::pair<std::string, idl::AgentRestoreMsg>> sample_messages() {
  idl::AgentRestoreMsg ok;
  ok.agent = 2;
  ok.nonce = 77;
  ok.accepted = true;
  ok.run = 0;
  ok.round = 40;
  ok.t = 4.0;
  ok.state = core::State(3);
  ok.state << 1.0, -2.0, 0.5;
  ok.reference << 1.5, -2.5;
  ok.at_next_tick = true;
  idl::AgentRestoreMsg refused;
  refused.agent = 2;
  refused.nonce = 78;
  refused.reason = "agent 2 is in the run";
  idl::AgentRestoreMsg nan = ok;
  nan.state(1) = kNaN;
  return {{"ok", ok}, {"refused", refused}, {"nan", nan}};
}

template <>
inline std::vector<std::pair<std::string, idl::ChannelRestoreMsg>> sample_messages() {
  return {{"ok",
           {9, true, "", 0, 120,
            R"([{"issuer":"inject-1","seq":1,"event":{"round":40,"leave":[3]}}])"}},
          {"refused", {10, false, "the channel service is in the run", 0, 0, ""}}};
}

}  // namespace otaform::fuzz
