#pragma once
/// A round's realised H_k as it travels in a ChannelReport: its nonzero entries, row-major. A
/// realised H_k has a few entries a row (its receiver's neighbours), so at n = 1000 with mean
/// in-degree 2 ln n it is about 15 000 entries (180 kB) where the dense n x n is 8 MB.
///
/// value[s] = H(index[s] / side, index[s] % side); index strictly increasing (each entry once, in
/// row-major order); side = n, or 0 when no H_k is sent (then no entries). Conversions copy the
/// doubles unchanged, so dense_weights(sparse_weights(H)) == H bit for bit (H >= 0, no -0.0:
/// zeros are the entries left out). idl/validate.h checks a received one against n. Header-only,
/// like the messages (idl/messages.h): code without DDS (the orchestrator's assembler) uses it.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/types.h"

namespace otaform::idl {

/// The largest side whose entries i side + j fit the 32-bit index: a deployment's agents.
inline constexpr std::uint32_t kMaxSide = 65535;

struct SparseWeights {
  std::uint32_t side = 0;
  std::vector<std::uint32_t> index;  ///< i * side + j of each nonzero entry, increasing
  std::vector<double> value;         ///< H(i, j) of each entry
};

/// The nonzero entries of the square `h` (0 x 0: side 0, no entries). Entries that are not
/// exactly 0 are kept, NaN included (validation rejects them on arrival). Requires h square
/// with side * side < 2^32.
inline SparseWeights sparse_weights(const core::Matrix& h) {
  SparseWeights out;
  out.side = static_cast<std::uint32_t>(h.rows());
  const auto side = static_cast<std::uint64_t>(h.rows());
  for (Eigen::Index i = 0; i < h.rows(); ++i) {
    for (Eigen::Index j = 0; j < h.cols(); ++j) {
      const double v = h(i, j);
      if (v == 0.0) continue;
      out.index.push_back(static_cast<std::uint32_t>(static_cast<std::uint64_t>(i) * side +
                                                     static_cast<std::uint64_t>(j)));
      out.value.push_back(v);
    }
  }
  return out;
}

/// The same from a sparse H_k (entries exactly 0 left out).
inline SparseWeights sparse_weights(const core::SparseMatrix& h) {
  SparseWeights out;
  out.side = static_cast<std::uint32_t>(h.rows());
  const auto side = static_cast<std::uint64_t>(h.rows());
  for (Eigen::Index i = 0; i < h.outerSize(); ++i) {
    for (core::SparseMatrix::InnerIterator it(h, i); it; ++it) {
      if (it.value() == 0.0) continue;
      out.index.push_back(static_cast<std::uint32_t>(static_cast<std::uint64_t>(i) * side +
                                                     static_cast<std::uint64_t>(it.col())));
      out.value.push_back(it.value());
    }
  }
  return out;
}

/// The side x side matrix of `h` (0 x 0 for side 0), zero where no entry is listed. Meant for a
/// validated sample (side = n: idl/validate.h); an index >= side * side or an entry without a
/// value is ignored all the same, and a repeated index takes its last value.
inline core::Matrix dense_weights(const SparseWeights& h) {
  const auto side = static_cast<Eigen::Index>(h.side);
  core::Matrix out = core::Matrix::Zero(side, side);
  const std::size_t entries = std::min(h.index.size(), h.value.size());
  const auto size = static_cast<std::uint64_t>(h.side) * h.side;
  for (std::size_t s = 0; s < entries; ++s) {
    if (h.index[s] >= size) continue;
    out(static_cast<Eigen::Index>(h.index[s] / h.side),
        static_cast<Eigen::Index>(h.index[s] % h.side)) = h.value[s];
  }
  return out;
}

/// The same as a sparse matrix: O(entries), no side x side object.
inline core::SparseMatrix sparse_matrix(const SparseWeights& h) {
  const auto side = static_cast<Eigen::Index>(h.side);
  const std::size_t entries = std::min(h.index.size(), h.value.size());
  const auto size = static_cast<std::uint64_t>(h.side) * h.side;
  std::vector<Eigen::Triplet<double, int>> listed;
  listed.reserve(entries);
  for (std::size_t s = 0; s < entries; ++s) {
    if (h.index[s] >= size) continue;
    listed.emplace_back(static_cast<int>(h.index[s] / h.side),
                        static_cast<int>(h.index[s] % h.side), h.value[s]);
  }
  core::SparseMatrix out(side, side);
  out.setFromTriplets(listed.begin(), listed.end(), [](double, double last) { return last; });
  return out;
}

}  // namespace otaform::idl
