#pragma once
/// The half-duplex schedule of channel.duplex (core::DuplexSpec, docs/channels.md "Radio"): which
/// group of agents transmits in which sub-round of round k.

#include <cstdint>
#include <vector>

#include "core/scenario.h"

namespace otaform::core {

/// Round k's groups: n entries in 0..G-1, agent i transmits in sub-round groups[i] and listens
/// in the others. Empty for full duplex (G = 1). Random: a balanced partition (group sizes
/// differ by at most one) from the stream (kDuplexGroups, k); rotating: (i + k) mod G.
std::vector<int> duplex_groups(const DuplexSpec& duplex, std::uint64_t seed, int round, int n);

/// Sub-rounds a receiver listens in: 1 under full duplex (it hears itself), G - 1 under half
/// duplex. Receiver noise is drawn once per slot listened to.
inline int listening_subrounds(const DuplexSpec& duplex) {
  return duplex.half() ? duplex.groups - 1 : 1;
}

}  // namespace otaform::core
