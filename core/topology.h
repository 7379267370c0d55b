#pragma once
/// Communication graphs per round, as 0/1 adjacency with self-loops: A(i, j) = 1 when receiver i
/// hears transmitter j, kept sparse by rows (core::SparseMatrix).

#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "core/scenario.h"
#include "core/types.h"

namespace otaform::core {

/// True when every node reaches every other along directed edges j -> i (A(i, j) != 0):
/// O(n + nnz), a search forwards and one backwards from node 0.
bool is_strongly_connected(const SparseMatrix& adjacency);
inline bool is_strongly_connected(const Matrix& adjacency) {
  return is_strongly_connected(sparse_of(adjacency));
}

/// An upper bound on the probability that a directed Erdos-Renyi graph of n nodes with edge
/// probability p is strongly connected: every node needs an in-neighbour, which happens with
/// probability (1 - (1 - p)^(n-1))^n (the in-edges of different nodes are independent). A p for
/// which it is small makes draw_topology resample for long and then throw.
double erdos_renyi_connectivity_bound(int n, double p);
/// The smallest p (to 1e-6) with erdos_renyi_connectivity_bound(n, p) >= bound.
double erdos_renyi_min_p(int n, double bound);

/// Round k's graph for agents at `positions` (geometric uses them; every other kind ignores
/// them). Erdos-Renyi: each directed edge j -> i (i != j) independently with probability
/// p, redrawn (attempt by attempt, from streams keyed by (round, attempt)) until strongly
/// connected; erdos_renyi draws one uniform per pair (O(n^2) an attempt), erdos_renyi_sparse the
/// same distribution by geometric skipping (O(n + m) an attempt, another stream: its graphs are
/// not erdos_renyi's). Throws std::runtime_error if no strongly connected draw appears in
/// max_attempts. Geometric: j -> i when ||p_i - p_j|| <= radius (symmetric; may be
/// disconnected). Switching: switching_topology. Throws std::invalid_argument for a geometric
/// spec without n positions.
SparseMatrix draw_topology(const TopologySpec& spec, const std::vector<Vec2>& positions,
                           std::uint64_t seed, int round, int max_attempts = 100000);
/// The same for kinds that do not depend on positions (throws std::invalid_argument for
/// geometric).
SparseMatrix draw_topology(const TopologySpec& spec, int n, std::uint64_t seed, int round,
                           int max_attempts = 100000);

/// How a topology kind is parametrised in a scenario file.
enum class TopologyParameter {
  kNone,             ///< complete, ring
  kEdgeProbability,  ///< "p" (or "mean_degree" = p (n - 1)): TopologySpec::edge_probability
  kRadius,           ///< "radius": TopologySpec::radius
  kPeriod,           ///< "period" and "graphs": TopologySpec::period and sequence
};

/// One row of the table of topology kinds.
struct TopologyEntry {
  TopologyKind kind;
  std::string_view name;  ///< the scenario file's "kind"
  TopologyParameter parameter;
  /// A round costs O(n + links) in time and memory: the kinds a swarm beyond config's
  /// kMaxDenseAgents may use (docs/limits.md).
  bool sparse;
  /// Round k's graph, self-loops included (draw_topology's contract).
  SparseMatrix (*draw)(const TopologySpec& spec, const std::vector<Vec2>& positions,
                       std::uint64_t seed, int round, int max_attempts);
  /// The expected number of links j -> i, i != j, of one round of n agents; nullptr when it
  /// depends on where the agents are (geometric: estimate it by drawing).
  double (*expected_links)(const TopologySpec& spec, double n);
};

namespace topology_draws {
// The rows' functions (core/topology.cc).
SparseMatrix erdos_renyi(const TopologySpec&, const std::vector<Vec2>&, std::uint64_t, int, int);
SparseMatrix erdos_renyi_sparse(const TopologySpec&, const std::vector<Vec2>&, std::uint64_t, int,
                                int);
SparseMatrix complete(const TopologySpec&, const std::vector<Vec2>&, std::uint64_t, int, int);
SparseMatrix ring(const TopologySpec&, const std::vector<Vec2>&, std::uint64_t, int, int);
SparseMatrix geometric(const TopologySpec&, const std::vector<Vec2>&, std::uint64_t, int, int);
SparseMatrix switching(const TopologySpec&, const std::vector<Vec2>&, std::uint64_t, int, int);
double erdos_renyi_links(const TopologySpec& spec, double n);
double complete_links(const TopologySpec& spec, double n);
double ring_links(const TopologySpec& spec, double n);
double switching_links(const TopologySpec& spec, double n);
}  // namespace topology_draws

/// The table of topology kinds, one row per TopologyKind, in the order the schema and the error
/// messages list them: config/ reads and writes a topology's fields by its row's parameter and
/// refuses a dense kind beyond kMaxDenseAgents by its `sparse`, output/ estimates a run's size
/// by its expected_links, and draw_topology draws through it. Adding a kind: its enumerator
/// (core/scenario.h), its row and draw here and in core/topology.cc, its branch of
/// config/scenario.schema.json (tests check the schema's enum against the names here).
inline constexpr std::array<TopologyEntry, 6> kTopologyKinds{{
    {TopologyKind::kErdosRenyi, "erdos_renyi", TopologyParameter::kEdgeProbability, false,
     topology_draws::erdos_renyi, topology_draws::erdos_renyi_links},
    {TopologyKind::kErdosRenyiSparse, "erdos_renyi_sparse", TopologyParameter::kEdgeProbability,
     true, topology_draws::erdos_renyi_sparse, topology_draws::erdos_renyi_links},
    {TopologyKind::kComplete, "complete", TopologyParameter::kNone, false, topology_draws::complete,
     topology_draws::complete_links},
    {TopologyKind::kRing, "ring", TopologyParameter::kNone, true, topology_draws::ring,
     topology_draws::ring_links},
    {TopologyKind::kGeometric, "geometric", TopologyParameter::kRadius, false,
     topology_draws::geometric, nullptr},
    {TopologyKind::kSwitching, "switching", TopologyParameter::kPeriod, false,
     topology_draws::switching, topology_draws::switching_links},
}};

/// The row of `kind`; throws std::invalid_argument for a kind without one (tests/core check that
/// every TopologyKind has one).
constexpr const TopologyEntry& topology_entry(TopologyKind kind) {
  for (const TopologyEntry& entry : kTopologyKinds) {
    if (entry.kind == kind) return entry;
  }
  throw std::invalid_argument("topology: a kind without a row in core::kTopologyKinds");
}

/// "a, b or c": the names of the kinds that are sparse (or, with sparse = false, of all kinds).
std::string topology_names(bool sparse_only);

/// Links within `radius` of each other's positions, self-loops included.
SparseMatrix geometric_topology(const std::vector<Vec2>& positions, double radius);
/// Round k of a switching sequence of period L = spec.period: spec.sequence[k mod L] if given,
/// else the generated graph in which receivers i = k (mod L) hear everyone and the others only
/// themselves. For 2 <= L <= n each graph is disconnected (tau_1(H_k) = 1) while every L
/// consecutive graphs together hold every link, so every backward product of L rounds' H_k is
/// positive (tau_1 < 1): Assumption 2 with window L.
SparseMatrix switching_topology(const TopologySpec& spec, int n, int round);

/// Directed ring j -> j+1 (mod n) with self-loops.
SparseMatrix ring_topology(int n);
/// All links, self-loops included.
SparseMatrix complete_topology(int n);

}  // namespace otaform::core
