#include "core/duplex.h"

#include <numeric>
#include <utility>

#include "core/random_stream.h"

namespace otaform::core {

std::vector<int> duplex_groups(const DuplexSpec& duplex, std::uint64_t seed, int round, int n) {
  if (!duplex.half() || n <= 0) return {};
  const int g = duplex.groups;
  std::vector<int> groups(static_cast<std::size_t>(n));
  switch (duplex.assignment) {
    case GroupAssignment::kRotating:
      for (int i = 0; i < n; ++i) groups[static_cast<std::size_t>(i)] = (i + round) % g;
      break;
    case GroupAssignment::kRandom: {
      // Fisher-Yates: order[m] is the agent at place m; place m goes to group m mod G.
      std::vector<int> order(static_cast<std::size_t>(n));
      std::iota(order.begin(), order.end(), 0);
      RandomStream rng(seed, StreamPurpose::kDuplexGroups, static_cast<std::uint64_t>(round));
      for (int m = n - 1; m > 0; --m) {
        const auto pick = static_cast<int>(rng.uniform() * (m + 1));
        std::swap(order[static_cast<std::size_t>(m)],
                  order[static_cast<std::size_t>(pick > m ? m : pick)]);
      }
      for (int m = 0; m < n; ++m)
        groups[static_cast<std::size_t>(order[static_cast<std::size_t>(m)])] = m % g;
      break;
    }
  }
  return groups;
}

}  // namespace otaform::core
