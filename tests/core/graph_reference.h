#pragma once
/// References for the graph code in core/topology.cc, independent of its search.

#include "core/types.h"

namespace otaform::core::reference {

/// A digraph on n nodes is strongly connected iff (I + A)^(n-1) has no zero entry (by squaring,
/// kept 0/1: (I + A)^m for m >= n - 1 has the same zeros).
inline bool strongly_connected_by_squaring(const Matrix& a) {
  const auto n = a.rows();
  Matrix reach = Matrix::Identity(n, n) + (a.array() != 0.0).cast<double>().matrix();
  for (Eigen::Index power = 1; power + 1 < n; power *= 2) {
    reach = ((reach * reach).array() > 0.0).cast<double>().matrix();
  }
  return (reach.array() > 0.0).all();
}

}  // namespace otaform::core::reference
