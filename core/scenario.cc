#include "core/scenario.h"

#include <algorithm>

namespace otaform::core {
namespace {

bool same_agent(const AgentSpec& a, const AgentSpec& b) {
  return a.id == b.id && a.displacement == b.displacement && a.position == b.position &&
         a.heading == b.heading && same_model(a.dynamics, b.dynamics);
}

bool same_topology(const TopologySpec& a, const TopologySpec& b) {
  return a.kind == b.kind && a.edge_probability == b.edge_probability && a.radius == b.radius &&
         a.period == b.period && a.sequence == b.sequence;
}

bool same_impairments(const ImpairmentSpec& a, const ImpairmentSpec& b) {
  return a.outages.p_good_bad == b.outages.p_good_bad &&
         a.outages.p_bad_good == b.outages.p_bad_good && a.dropout == b.dropout &&
         a.slot_drift == b.slot_drift && a.noise == b.noise && a.snr_db == b.snr_db;
}

/// Exact equality of the values (a restore replays bit for bit).
bool same_restore(const StateRestore& a, const StateRestore& b) {
  return a.agent == b.agent && a.state.size() == b.state.size() && a.state == b.state &&
         a.reference == b.reference;
}

bool same_restores(const std::vector<StateRestore>& a, const std::vector<StateRestore>& b) {
  return std::equal(a.begin(), a.end(), b.begin(), b.end(), same_restore);
}

template <class T, class Same>
bool same_optional(const std::optional<T>& a, const std::optional<T>& b, Same same) {
  return a.has_value() == b.has_value() && (!a || same(*a, *b));
}

bool same_event(const ChannelEvent& a, const ChannelEvent& b) {
  return a.round == b.round && same_optional(a.topology, b.topology, same_topology) &&
         same_optional(a.coefficients, b.coefficients, same_model<CoefficientSpec>) &&
         same_optional(a.impairments, b.impairments, same_impairments) && a.leave == b.leave &&
         a.join == b.join && a.late == b.late && a.held == b.held &&
         same_restores(a.restore, b.restore);
}

bool same_radio(const RadioSpec& a, const RadioSpec& b) {
  return a.power == b.power && a.lo == b.lo && a.hi == b.hi && a.min_power == b.min_power;
}

bool same_duplex(const DuplexSpec& a, const DuplexSpec& b) {
  return a.groups == b.groups && a.assignment == b.assignment && a.self_weight == b.self_weight;
}

/// Everything of the channel but the protocol.
bool same_channel_model(const ChannelSpec& a, const ChannelSpec& b) {
  if (a.timeline.size() != b.timeline.size()) return false;
  for (std::size_t k = 0; k < a.timeline.size(); ++k) {
    if (!same_event(a.timeline[k], b.timeline[k])) return false;
  }
  return same_topology(a.topology, b.topology) && same_model(a.coefficients, b.coefficients) &&
         same_impairments(a.impairments, b.impairments) &&
         same_optional(a.radio, b.radio, same_radio) && same_duplex(a.duplex, b.duplex);
}

}  // namespace

bool same_system(const RunSpec& a, const RunSpec& b) {
  if (a.seed != b.seed || a.agents.size() != b.agents.size()) return false;
  for (std::size_t i = 0; i < a.agents.size(); ++i) {
    if (!same_agent(a.agents[i], b.agents[i])) return false;
  }
  return a.timing.T_min == b.timing.T_min && a.timing.T_max == b.timing.T_max &&
         a.timing.horizon == b.timing.horizon && a.integrator.method == b.integrator.method &&
         a.integrator.dt == b.integrator.dt && same_channel_model(a.channel, b.channel);
}

}  // namespace otaform::core
