#include "idl/convert.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace otaform::idl {
namespace {

template <class Vec, std::size_t N>
void copy_out(const Vec& v, std::array<double, N>& out) {
  for (std::size_t s = 0; s < N; ++s) out[s] = v(static_cast<Eigen::Index>(s));
}

template <class Vec, std::size_t N>
void copy_in(const std::array<double, N>& in, Vec& v) {
  for (std::size_t s = 0; s < N; ++s) v(static_cast<Eigen::Index>(s)) = in[s];
}

std::uint16_t to_id(int id) { return static_cast<std::uint16_t>(id); }

std::vector<double> state_out(const core::State& x) { return {x.data(), x.data() + x.size()}; }

/// At most core::kMaxStateDim values: CheckedType drops a sample with more (wire::within_bounds).
core::State state_in(const std::vector<double>& v) {
  const auto size = static_cast<Eigen::Index>(std::min<std::size_t>(v.size(), core::kMaxStateDim));
  core::State x(size);
  for (Eigen::Index s = 0; s < size; ++s) x(s) = v[static_cast<std::size_t>(s)];
  return x;
}

template <class Vec>
void append(const Vec& v, std::vector<double>& out) {
  out.insert(out.end(), v.data(), v.data() + v.size());
}

template <class Vec>
void take(const std::vector<double>& in, std::size_t i, Vec& v) {
  for (Eigen::Index s = 0; s < v.size(); ++s) {
    v(s) = in[i * static_cast<std::size_t>(v.size()) + static_cast<std::size_t>(s)];
  }
}

/// The states of next entries, one after the other (their sizes in `sizes`).
template <class Msg>
void states_out(const std::vector<Msg>& next, std::vector<std::uint8_t>& sizes,
                std::vector<double>& values) {
  sizes.clear();
  values.clear();
  for (const Msg& m : next) {
    sizes.push_back(static_cast<std::uint8_t>(m.state.size()));
    append(m.state, values);
  }
}

/// CheckedType has checked that sizes has one entry per next one, each at most
/// core::kMaxStateDim, and that values holds their sum.
template <class Msg>
void states_in(const std::vector<std::uint8_t>& sizes, const std::vector<double>& values,
               std::vector<Msg>& next) {
  std::size_t at = 0;
  for (std::size_t i = 0; i < next.size() && i < sizes.size(); ++i) {
    const std::size_t size = std::min<std::size_t>(sizes[i], core::kMaxStateDim);
    next[i].state.resize(static_cast<Eigen::Index>(size));
    for (std::size_t s = 0; s < size && at < values.size(); ++s, ++at) {
      next[i].state(static_cast<Eigen::Index>(s)) = values[at];
    }
  }
}

}  // namespace

void to_wire(const TickMsg& msg, wire::Tick& out) {
  out.run(msg.run);
  out.round(msg.round);
  out.t(msg.t);
  out.t_next(msg.t_next);
  out.final(msg.final);
  out.slot_deadline(msg.slot_deadline);
  out.agent_lease(msg.agent_lease);
}

void from_wire(const wire::Tick& in, TickMsg& out) {
  out.run = in.run();
  out.round = in.round();
  out.t = in.t();
  out.t_next = in.t_next();
  out.final = in.final();
  out.slot_deadline = in.slot_deadline();
  out.agent_lease = in.agent_lease();
}

void to_wire(const BroadcastMsg& msg, wire::Broadcast& out) {
  out.agent(to_id(msg.agent));
  out.run(msg.run);
  out.round(msg.round);
  copy_out(msg.slots, out.slots());
  copy_out(msg.position, out.position());
  out.heading(msg.heading);
  copy_out(msg.reference, out.reference());
  out.state(state_out(msg.state));
  out.next_agent().clear();
  out.next_slots().clear();
  out.next_position().clear();
  out.next_heading().clear();
  out.next_reference().clear();
  for (const BroadcastMsg& m : msg.next) {
    out.next_agent().push_back(to_id(m.agent));
    append(m.slots, out.next_slots());
    append(m.position, out.next_position());
    out.next_heading().push_back(m.heading);
    append(m.reference, out.next_reference());
  }
  states_out(msg.next, out.next_state_size(), out.next_state());
}

void from_wire(const wire::Broadcast& in, BroadcastMsg& out) {
  out.agent = in.agent();
  out.run = in.run();
  out.round = in.round();
  copy_in(in.slots(), out.slots);
  copy_in(in.position(), out.position);
  out.heading = in.heading();
  copy_in(in.reference(), out.reference);
  out.state = state_in(in.state());
  // CheckedType has checked the next_* lengths against next_agent (wire::within_bounds).
  out.next.resize(in.next_agent().size());
  for (std::size_t i = 0; i < out.next.size(); ++i) {
    BroadcastMsg& m = out.next[i];
    m.agent = in.next_agent()[i];
    m.run = out.run;
    m.round = out.round;
    take(in.next_slots(), i, m.slots);
    take(in.next_position(), i, m.position);
    m.heading = in.next_heading()[i];
    take(in.next_reference(), i, m.reference);
  }
  states_in(in.next_state_size(), in.next_state(), out.next);
}

void to_wire(const AgentReportMsg& msg, wire::AgentReport& out) {
  out.agent(to_id(msg.agent));
  out.run(msg.run);
  out.round(msg.round);
  out.t(msg.t);
  copy_out(msg.position, out.position());
  out.heading(msg.heading);
  copy_out(msg.reference, out.reference());
  out.steps(msg.steps);
  out.flow_us(msg.flow_us);
  out.rejected(msg.rejected);
  out.held(msg.held);
  out.state(state_out(msg.state));
  out.next_agent().clear();
  out.next_t().clear();
  out.next_position().clear();
  out.next_heading().clear();
  out.next_reference().clear();
  out.next_steps().clear();
  out.next_flow_us().clear();
  out.next_rejected().clear();
  out.next_held().clear();
  for (const AgentReportMsg& m : msg.next) {
    out.next_agent().push_back(to_id(m.agent));
    out.next_t().push_back(m.t);
    append(m.position, out.next_position());
    out.next_heading().push_back(m.heading);
    append(m.reference, out.next_reference());
    out.next_steps().push_back(m.steps);
    out.next_flow_us().push_back(m.flow_us);
    out.next_rejected().push_back(m.rejected);
    out.next_held().push_back(m.held);
  }
  states_out(msg.next, out.next_state_size(), out.next_state());
}

void from_wire(const wire::AgentReport& in, AgentReportMsg& out) {
  out.agent = in.agent();
  out.run = in.run();
  out.round = in.round();
  out.t = in.t();
  copy_in(in.position(), out.position);
  out.heading = in.heading();
  copy_in(in.reference(), out.reference);
  out.steps = in.steps();
  out.flow_us = in.flow_us();
  out.rejected = in.rejected();
  out.held = in.held();
  out.state = state_in(in.state());
  // CheckedType has checked the next_* lengths against next_agent (wire::within_bounds).
  out.next.resize(in.next_agent().size());
  for (std::size_t i = 0; i < out.next.size(); ++i) {
    AgentReportMsg& m = out.next[i];
    m.agent = in.next_agent()[i];
    m.run = out.run;
    m.round = out.round;
    m.t = in.next_t()[i];
    take(in.next_position(), i, m.position);
    m.heading = in.next_heading()[i];
    take(in.next_reference(), i, m.reference);
    m.steps = in.next_steps()[i];
    m.flow_us = in.next_flow_us()[i];
    m.rejected = in.next_rejected()[i];
    m.held = in.next_held()[i];
  }
  states_in(in.next_state_size(), in.next_state(), out.next);
}

void to_wire(const AggregateMsg& msg, wire::Aggregate& out) {
  out.receiver(to_id(msg.receiver));
  out.run(msg.run);
  out.round(msg.round);
  out.t(msg.t);
  out.t_next(msg.t_next);
  copy_out(msg.nu, out.nu());
  copy_out(msg.zeta, out.zeta());
  out.contributors(to_id(msg.contributors));
  out.valid(msg.valid);
  out.last(to_id(msg.last()));
  out.next_nu().clear();
  out.next_zeta().clear();
  out.next_contributors().clear();
  out.next_valid().clear();
  for (const AggregateValue& v : msg.next) {
    out.next_nu().insert(out.next_nu().end(), v.nu.data(), v.nu.data() + v.nu.size());
    out.next_zeta().insert(out.next_zeta().end(), v.zeta.data(), v.zeta.data() + v.zeta.size());
    out.next_contributors().push_back(to_id(v.contributors));
    out.next_valid().push_back(v.valid);
  }
}

void from_wire(const wire::Aggregate& in, AggregateMsg& out) {
  out.receiver = in.receiver();
  out.run = in.run();
  out.round = in.round();
  out.t = in.t();
  out.t_next = in.t_next();
  copy_in(in.nu(), out.nu);
  copy_in(in.zeta(), out.zeta);
  out.contributors = in.contributors();
  out.valid = in.valid();
  // CheckedType has checked that the next_* hold last - receiver values each; the shortest
  // decides all the same.
  out.next.resize(std::min({in.next_nu().size() / 3, in.next_zeta().size() / 2,
                            in.next_contributors().size(), in.next_valid().size()}));
  for (std::size_t i = 0; i < out.next.size(); ++i) {
    for (std::size_t s = 0; s < 3; ++s) {
      out.next[i].nu(static_cast<Eigen::Index>(s)) = in.next_nu()[3 * i + s];
    }
    for (std::size_t s = 0; s < 2; ++s) {
      out.next[i].zeta(static_cast<Eigen::Index>(s)) = in.next_zeta()[2 * i + s];
    }
    out.next[i].contributors = in.next_contributors()[i];
    out.next[i].valid = in.next_valid()[i];
  }
}

void to_wire(const LinkMsg& msg, wire::LinkMessage& out) {
  out.receiver(to_id(msg.receiver));
  out.transmitter(to_id(msg.transmitter));
  out.run(msg.run);
  out.round(msg.round);
  out.t(msg.t);
  out.t_next(msg.t_next);
  copy_out(msg.value, out.value());
  out.weight(msg.weight);
  out.link_count(to_id(msg.link_count));
}

void from_wire(const wire::LinkMessage& in, LinkMsg& out) {
  out.receiver = in.receiver();
  out.transmitter = in.transmitter();
  out.run = in.run();
  out.round = in.round();
  out.t = in.t();
  out.t_next = in.t_next();
  copy_in(in.value(), out.value);
  out.weight = in.weight();
  out.link_count = in.link_count();
}

void to_wire(const ChannelReportMsg& msg, wire::ChannelReport& out) {
  out.run(msg.run);
  out.round(msg.round);
  out.active_links(msg.active_links);
  out.slot_uses(msg.slot_uses);
  out.contributors_total(msg.contributors_total);
  out.hull_excess(msg.hull_excess);
  out.events(msg.events);
  out.injected(msg.injected);
  out.h_side(msg.h.side);
  out.h_index(msg.h.index);
  out.h_value(msg.h.value);
  out.transmitters(msg.transmitters);
  out.late().assign(msg.late.size(), 0);
  for (std::size_t i = 0; i < msg.late.size(); ++i) out.late()[i] = to_id(msg.late[i]);
  out.held().assign(msg.held.size(), 0);
  for (std::size_t i = 0; i < msg.held.size(); ++i) out.held()[i] = to_id(msg.held[i]);
  out.clipped().assign(msg.clipped.size(), 0);
  for (std::size_t i = 0; i < msg.clipped.size(); ++i) {
    out.clipped()[i] = static_cast<std::uint8_t>(std::clamp(msg.clipped[i], 0, 255));
  }
  out.unnormalized().assign(msg.unnormalized.size(), 0);
  for (std::size_t i = 0; i < msg.unnormalized.size(); ++i) {
    out.unnormalized()[i] = to_id(msg.unnormalized[i]);
  }
}

void from_wire(const wire::ChannelReport& in, ChannelReportMsg& out) {
  out.run = in.run();
  out.round = in.round();
  out.active_links = in.active_links();
  out.slot_uses = in.slot_uses();
  out.contributors_total = in.contributors_total();
  out.hull_excess = in.hull_excess();
  out.events = in.events();
  out.injected = in.injected();
  out.h.side = in.h_side();
  out.h.index = in.h_index();
  out.h.value = in.h_value();
  out.transmitters = in.transmitters();
  out.late.assign(in.late().begin(), in.late().end());
  out.held.assign(in.held().begin(), in.held().end());
  out.clipped.assign(in.clipped().begin(), in.clipped().end());
  out.unnormalized.assign(in.unnormalized().begin(), in.unnormalized().end());
}

void to_wire(const StatusMsg& msg, wire::Status& out) {
  out.name(msg.name);
  out.role(msg.role);
  out.id(msg.id);
  out.scenario_hash(msg.scenario_hash);
  out.pid(msg.pid);
  out.state(msg.state);
  out.detail(msg.detail);
}

void from_wire(const wire::Status& in, StatusMsg& out) {
  out.name = in.name();
  out.role = in.role();
  out.id = in.id();
  out.scenario_hash = in.scenario_hash();
  out.pid = in.pid();
  out.state = in.state();
  out.detail = in.detail();
}

void to_wire(const ControlMsg& msg, wire::Control& out) {
  out.seq(msg.seq);
  out.command(msg.command);
}

void from_wire(const wire::Control& in, ControlMsg& out) {
  out.seq = in.seq();
  out.command = in.command();
}

void to_wire(const ChannelCommandMsg& msg, wire::ChannelCommand& out) {
  out.issuer(msg.issuer);
  out.seq(msg.seq);
  out.body(msg.body);
}

void from_wire(const wire::ChannelCommand& in, ChannelCommandMsg& out) {
  out.issuer = in.issuer();
  out.seq = in.seq();
  out.body = in.body();
}

void to_wire(const ChannelCommandAckMsg& msg, wire::ChannelCommandAck& out) {
  out.issuer(msg.issuer);
  out.seq(msg.seq);
  out.accepted(msg.accepted);
  out.reason(msg.reason);
  out.run(msg.run);
  out.applied_round(msg.applied_round);
  out.applied_t(msg.applied_t);
  out.event(msg.event);
}

void from_wire(const wire::ChannelCommandAck& in, ChannelCommandAckMsg& out) {
  out.issuer = in.issuer();
  out.seq = in.seq();
  out.accepted = in.accepted();
  out.reason = in.reason();
  out.run = in.run();
  out.applied_round = in.applied_round();
  out.applied_t = in.applied_t();
  out.event = in.event();
}

void to_wire(const AgentRestoreMsg& msg, wire::AgentRestore& out) {
  out.agent(to_id(msg.agent));
  out.nonce(msg.nonce);
  out.accepted(msg.accepted);
  out.reason(msg.reason);
  out.run(msg.run);
  out.round(msg.round);
  out.t(msg.t);
  out.state(state_out(msg.state));
  copy_out(msg.reference, out.reference());
  out.at_next_tick(msg.at_next_tick);
}

void from_wire(const wire::AgentRestore& in, AgentRestoreMsg& out) {
  out.agent = in.agent();
  out.nonce = in.nonce();
  out.accepted = in.accepted();
  out.reason = in.reason();
  out.run = in.run();
  out.round = in.round();
  out.t = in.t();
  out.state = state_in(in.state());
  copy_in(in.reference(), out.reference);
  out.at_next_tick = in.at_next_tick();
}

void to_wire(const ChannelRestoreMsg& msg, wire::ChannelRestore& out) {
  out.nonce(msg.nonce);
  out.accepted(msg.accepted);
  out.reason(msg.reason);
  out.run(msg.run);
  out.round(msg.round);
  out.events(msg.events);
}

void from_wire(const wire::ChannelRestore& in, ChannelRestoreMsg& out) {
  out.nonce = in.nonce();
  out.accepted = in.accepted();
  out.reason = in.reason();
  out.run = in.run();
  out.round = in.round();
  out.events = in.events();
}

}  // namespace otaform::idl
