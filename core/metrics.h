#pragma once
/// Formation metrics and transmission accounting.

#include <cstddef>
#include <vector>

#include "core/types.h"

namespace otaform::core {

/// MSE_k = (1/n) sum_i ||p~_i - mean_j p~_j||^2  (formation error of the shifted positions).
double formation_mse(const std::vector<Vec2>& shifted);
/// Swarms up to which disagreement() compares every pair (as it always did: the same bits);
/// beyond, the convex hull's rotating calipers give the same maximum in O(n log n).
constexpr std::size_t kPairwiseDisagreement = 2048;
/// Delta(x) = max_ij ||x_i - x_j||.
double disagreement(const std::vector<Vec2>& x);
/// Directed links j -> i with i != j and a nonzero coefficient.
int active_links(const SparseMatrix& links);
inline int active_links(const Matrix& links) { return active_links(sparse_of(links)); }

/// Orthogonal transmissions of one round.
struct TransmissionCount {
  /// one slot per component plus the normalization slot: kSlots, in each of the G sub-rounds of
  /// a half-duplex round (core::DuplexSpec)
  long long ota = 0;
  long long node_to_node = 0;  ///< kDim per active directed link j -> i, j != i
  TransmissionCount& operator+=(const TransmissionCount& o) {
    ota += o.ota;
    node_to_node += o.node_to_node;
    return *this;
  }
};
/// The round's count with `active_link_count` links and `groups` half-duplex sub-rounds (1: full
/// duplex).
TransmissionCount round_transmissions(int active_link_count, int groups = 1);

}  // namespace otaform::core
