#pragma once
/// Communication graphs per round, as 0/1 adjacency with self-loops: A(i, j) = 1 when receiver i
/// hears transmitter j.

#include <cstdint>

#include "core/scenario.h"
#include "core/types.h"

namespace otaform::core {

/// True when every node reaches every other along directed edges j -> i (A(i, j) != 0).
bool is_strongly_connected(const Matrix& adjacency);

/// Round k's graph. Erdos-Renyi: each directed edge j -> i (i != j) independently with probability
/// p, redrawn (attempt by attempt, from streams keyed by (round, attempt)) until strongly
/// connected. Throws std::runtime_error if no strongly connected draw appears in max_attempts.
Matrix draw_topology(const TopologySpec& spec, int n, std::uint64_t seed, int round,
                     int max_attempts = 100000);

/// Directed ring j -> j+1 (mod n) with self-loops.
Matrix ring_topology(int n);
/// All links, self-loops included.
Matrix complete_topology(int n);

}  // namespace otaform::core
