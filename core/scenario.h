#pragma once
/// The resolved description of a run: every generator expanded, every default applied.
/// config/ builds it from a scenario file; sim/ and the processes consume it. Pure data.

#include <algorithm>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "core/coefficient_models.h"
#include "core/dynamics_models.h"
#include "core/types.h"

namespace otaform::core {

/// The models of a platform's dynamics (DynamicsSpec) and of the channel's coefficients
/// (CoefficientSpec) are in their tables, core/dynamics_models.h and core/coefficient_models.h.

struct AgentSpec {
  int id = 0;
  Vec2 displacement = Vec2::Zero();  ///< d_i
  Vec2 position = Vec2::Zero();      ///< p_i(0)
  double heading = 0.0;              ///< th_i(0), radians
  DynamicsSpec dynamics;
};

/// Communication instants: t_{k+1} - t_k = T_k ~ U[T_min, T_max] (fixed when T_min == T_max).
struct TimingSpec {
  double T_min = 0.1;
  double T_max = 0.1;
  double horizon = 30.0;
  bool fixed() const { return T_min == T_max; }
};

enum class IntegratorMethod { kRk4, kEuler };
struct IntegratorSpec {
  IntegratorMethod method = IntegratorMethod::kRk4;
  double dt = 1e-3;
};

/// kErdosRenyiSparse: the same distribution as kErdosRenyi drawn in O(n + m) (core/topology.h).
enum class TopologyKind {
  kErdosRenyi,
  kComplete,
  kRing,
  kGeometric,
  kSwitching,
  kErdosRenyiSparse
};
struct TopologySpec {
  TopologyKind kind = TopologyKind::kErdosRenyi;
  /// directed Erdos-Renyi (both kinds), resampled until strongly connected
  double edge_probability = 0.2;
  double radius = 1.0;  ///< geometric: j -> i when ||p_i - p_j|| <= radius
  int period = 3;       ///< switching: L, round k uses graph k mod L
  /// switching: the L graphs (0/1 adjacency with self-loops); empty = the generated sequence in
  /// which, in round k, receivers i = k (mod L) hear every transmitter and the others only
  /// themselves (core/topology.h).
  std::vector<Matrix> sequence;
};

/// Gilbert-Elliott outages: per directed link j -> i (i != j) a two-state Markov chain,
/// P(good -> bad) = p_good_bad, P(bad -> good) = p_bad_good; a link in the bad state is out.
struct OutageSpec {
  double p_good_bad = 0.0;
  double p_bad_good = 1.0;
  bool enabled() const { return p_good_bad > 0.0; }
};

/// Impairments on top of any coefficient model.
struct ImpairmentSpec {
  OutageSpec outages;
  double dropout = 0.0;     ///< P(a transmitter misses a round), i.i.d. per (round, agent)
  double slot_drift = 0.0;  ///< component-slot xi = min(1, xi (1 + drift u)), u ~ U[-1, 1)
  bool noise = false;       ///< additive receiver noise on every slot listened to
  /// noise: sigma^2 = 10^(-snr_db / 10) (a unit amplitude with unit xi); with a radio
  /// sigma = P 10^(-snr_db / 10) (the budget's power received with xi = 1, core/modulation.h)
  double snr_db = 30.0;
};

/// A rejoining agent's state from round `round` of its event on: its dynamics state and the
/// reference it holds (what its process resumed from, docs/runtime.md "Lost agents").
struct StateRestore {
  int agent = 0;
  State state;  ///< size = the agent's dynamics state_dim()
  Vec2 reference = Vec2::Zero();
};

/// A timeline event at round `round`: replace the topology, coefficient model or impairments
/// from that round on, and take agents out of the channel or bring them back. `late` and `held`
/// are slot outcomes of that one round (what a deadline-mode deployment records, so that the
/// simulator replays it): they change no later round and are not counted as channel events.
/// `restore` is recorded by a deployment too, when an agent process rejoins.
struct ChannelEvent {
  int round = 0;
  std::optional<TopologySpec> topology;
  std::optional<CoefficientSpec> coefficients;
  std::optional<ImpairmentSpec> impairments;
  std::vector<int> leave;  ///< out: neither transmit nor receive until they join
  std::vector<int> join;
  /// Transmitters whose broadcast missed this round's slot: in no sum and not in the
  /// normalization slot, exactly as if they had been silent.
  std::vector<int> late;
  /// Receivers whose aggregate of this round did not reach them in time: they hold their
  /// reference (the round's metrics are those of what the channel delivered).
  std::vector<int> held;
  /// Agents' states set at the start of this round, before they broadcast (FormationAgent::
  /// restore). Not a change of the channel: not in changes_channel(), not a channel event.
  std::vector<StateRestore> restore;
  /// True when the event changes the channel (not only this round's slot outcomes or states).
  bool changes_channel() const {
    return topology || coefficients || impairments || !leave.empty() || !join.empty();
  }
};

/// channel.radio: the slots are power-modulated within a budget every agent knows
/// (core/modulation.h, docs/channels.md "Radio"). Agent j transmits
/// q_jc = clip(P (p~_jc - lo_c) / (hi_c - lo_c), 0, P) in component slot c and P in the
/// normalization slot; receiver i inverts zeta_ic = lo_c + (hi_c - lo_c) nu_ic / nu'_i.
struct RadioSpec {
  double power = 1.0;          ///< P > 0: the budget, sent in the normalization slot
  Vec2 lo = Vec2(-1.0, -1.0);  ///< the range [lo_c, hi_c] of each component, metres (lo < hi)
  Vec2 hi = Vec2(1.0, 1.0);
  /// Detection threshold of the normalization slot: a receiver whose nu' is not above it holds
  /// its reference (0: only nu' <= 0 does), in the units of P.
  double min_power = 0.0;
};

/// How a half-duplex round splits the agents into its sub-rounds' transmitter groups.
enum class GroupAssignment {
  kRandom,    ///< a balanced random partition from the round's stream (kDuplexGroups, k)
  kRotating,  ///< agent i in group (i + k) mod G
};

/// channel.duplex: G = 1 is full duplex (every receiver hears itself through xi_ii, the paper's
/// channel). G >= 2: round k has G sub-rounds; in sub-round g the agents of group g transmit
/// their slots and every other agent listens, so no agent receives while it transmits. A
/// receiver hears its in-neighbours of the other groups and adds its own transmission locally
/// with weight self_weight: h_ii = w / (w + sum_j xi_ij).
struct DuplexSpec {
  int groups = 1;  ///< G, 1 <= G <= n
  GroupAssignment assignment = GroupAssignment::kRandom;
  double self_weight = 1.0;  ///< w > 0
  bool half() const { return groups > 1; }
};

enum class Protocol { kOverTheAir, kNodeToNode };
struct ChannelSpec {
  Protocol protocol = Protocol::kOverTheAir;
  TopologySpec topology;
  CoefficientSpec coefficients;
  ImpairmentSpec impairments;
  std::optional<RadioSpec> radio;  ///< none: the paper's amplitudes [p~_x, p~_y, 1]
  DuplexSpec duplex;
  std::vector<ChannelEvent> timeline;  ///< sorted by round (stable: same-round events in order)
};

struct RunSpec {
  std::string label;  ///< human label, e.g. "mu = 0, T = 0.1"
  std::string slug;   ///< file-system name of the run's output folder
  std::uint64_t seed = 1;
  std::vector<AgentSpec> agents;
  TimingSpec timing;
  IntegratorSpec integrator;
  ChannelSpec channel;
};

struct Scenario {
  std::string name;
  std::string hash;  ///< digest of the resolved runs (and trace contents); processes compare it
  std::uint64_t seed = 1;
  std::vector<RunSpec> runs;
};

/// The largest swarm of the scenario's runs: how many agent processes a deployment has.
inline int max_agents(const Scenario& scenario) {
  std::size_t n = 0;
  for (const RunSpec& run : scenario.runs) n = std::max(n, run.agents.size());
  return static_cast<int>(n);
}

/// True when some run of the scenario uses node-to-node transmissions (link messages).
inline bool any_node_to_node(const Scenario& scenario) {
  return std::any_of(scenario.runs.begin(), scenario.runs.end(), [](const RunSpec& run) {
    return run.channel.protocol == Protocol::kNodeToNode;
  });
}

}  // namespace otaform::core

namespace otaform::core {

/// True when the two runs describe the same system (agents, timing, integrator, channel model,
/// seed) and may differ only in protocol, label and slug: their trajectories must be identical.
bool same_system(const RunSpec& a, const RunSpec& b);

}  // namespace otaform::core
