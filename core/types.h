#pragma once
/// Basic types shared by every otaform law. Pure Eigen, no I/O.

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <cstdint>

namespace otaform::core {

/// Agents move in the plane.
constexpr int kDim = 2;
/// One orthogonal slot per position component plus the separate normalization slot.
constexpr int kSlots = kDim + 1;
/// Index of the normalization slot, in which every agent broadcasts the constant 1.
constexpr int kNormalizationSlot = kDim;
/// Largest state dimension of any dynamics model (keeps states on the stack).
constexpr int kMaxStateDim = 8;

using Vec2 = Eigen::Vector2d;
/// Amplitudes of one broadcast, one per slot: [p~_x, p~_y, 1].
using SlotVector = Eigen::Matrix<double, kSlots, 1>;
/// Dynamic-size state with a fixed upper bound: no heap allocation in the integrator.
using State = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxStateDim, 1>;
using Matrix = Eigen::MatrixXd;
/// A round's n x n link coefficients and weights, kept by rows as their nonzero entries
/// (compressed sparse rows, columns ascending): a realised graph has a few entries a row, so a
/// round costs O(nnz), not O(n^2). Entries may be stored zeros (a link gone out).
using SparseMatrix = Eigen::SparseMatrix<double, Eigen::RowMajor, int>;
// Instantiated here, before any other header: Fast DDS's types/TypesBase.h declares catch-all
// operator== / != templates that make the enum comparisons inside these classes ambiguous when
// they are first instantiated after it (sparse code in a TU that includes Fast DDS).
static_assert(sizeof(Eigen::Matrix<int, Eigen::Dynamic, 1>) > 0);
static_assert(sizeof(Eigen::Map<Eigen::Matrix<int, Eigen::Dynamic, 1>>) > 0);
static_assert(sizeof(Eigen::Map<const Eigen::Matrix<int, Eigen::Dynamic, 1>>) > 0);
/// The nonzeros of a dense matrix, by rows (exact zeros dropped, nothing else).
inline SparseMatrix sparse_of(const Matrix& dense) { return dense.sparseView(0.0, 0.0); }

}  // namespace otaform::core
