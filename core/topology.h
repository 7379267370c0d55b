#pragma once
/// Communication graphs per round, as 0/1 adjacency with self-loops: A(i, j) = 1 when receiver i
/// hears transmitter j, kept sparse by rows (core::SparseMatrix).

#include <cstdint>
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
