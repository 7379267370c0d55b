#pragma once
/// Tools on (row-)stochastic matrices.

#include <Eigen/SparseCore>
#include <cstddef>
#include <vector>

#include "core/types.h"

namespace otaform::core {

/// tau_1(A) = 1/2 max_ij sum_s |A_is - A_js|  (coefficient of ergodicity, A row-stochastic).
/// A sparse nonnegative A (a round's H_k: a few entries a row) takes O(n d^2) for d entries a
/// column instead of the definition's O(n^3); 0 for n <= 1.
double tau1(const Matrix& a);
/// The same, with `rows` as the workspace for A's rows laid out contiguously (A transposed): a
/// caller that computes many (the mixing curve) reuses one instead of a fresh n x n matrix each.
double tau1(const Matrix& a, Matrix& rows);
/// The same number for a sparse A, in O(sum_s c_s^2 + n log n) time and O(nnz) memory (no n x n
/// object unless more than 1/8 of A's entries are nonzero).
double tau1(const SparseMatrix& a);
/// tau_1(A) = 1 - min_ij sum_s min(A_is, A_js): the same number for row-stochastic A.
double tau1_overlap(const Matrix& a);
/// A round's H_k (n x n) kept as its nonzero entries, for products: a realised H_k has a few
/// entries a row.
using SparseRows = SparseMatrix;
SparseRows sparse_rows(const Matrix& h);
/// Each of a run's H_k so.
std::vector<SparseRows> sparse_rows(const std::vector<Matrix>& h);
/// H P (H n x n, P n x m) over H's nonzero entries only: (H P)_ic = sum_{j: H_ij != 0} H_ij P_jc,
/// O(m nnz(H)) instead of the dense product's O(n^2 m): at n = 1000 with 15 entries a row,
/// 70x fewer multiplications. Equal to H * P up to rounding (the terms are summed in another
/// order).
Matrix left_multiply(const SparseRows& h, const Matrix& p);
/// The same into `out` (its storage reused when it has the size already; `out` is not `p`).
void left_multiply(const SparseRows& h, const Matrix& p, Matrix& out);
/// Backward product H_{k+L-1} ... H_{k+1} H_k of consecutive rounds' weights (Assumption 2's
/// window of length L starting at round k), each factor applied with left_multiply. Requires
/// k + L <= h.size() and L >= 1.
Matrix window_product(const std::vector<SparseMatrix>& h, std::size_t k, std::size_t length);
Matrix window_product(const std::vector<Matrix>& h, std::size_t k, std::size_t length);
/// Every entry >= -tol and every row sums to 1 within tol.
bool is_row_stochastic(const Matrix& a, double tol = 1e-12);

namespace detail {
/// tau_1 of a nonnegative square A from the overlaps of its rows, row by row or by a map over the
/// pairs (tau1 picks by size): exposed for the test that both give the same bits.
double tau1_from_overlaps(const Matrix& a, bool by_rows);
}  // namespace detail

}  // namespace otaform::core
