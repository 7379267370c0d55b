#pragma once
/// Tools on (row-)stochastic matrices.

#include <cstddef>
#include <vector>

#include "core/types.h"

namespace otaform::core {

/// tau_1(A) = 1/2 max_ij sum_s |A_is - A_js|  (coefficient of ergodicity, A row-stochastic).
/// A sparse nonnegative A (a round's H_k: a few entries a row) takes O(n d^2) for d entries a
/// column instead of the definition's O(n^3); 0 for n <= 1.
double tau1(const Matrix& a);
/// tau_1(A) = 1 - min_ij sum_s min(A_is, A_js): the same number for row-stochastic A.
double tau1_overlap(const Matrix& a);
/// Backward product H_{k+L-1} ... H_{k+1} H_k of consecutive rounds' weights (Assumption 2's
/// window of length L starting at round k). Requires k + L <= h.size() and L >= 1.
Matrix window_product(const std::vector<Matrix>& h, std::size_t k, std::size_t length);
/// Every entry >= -tol and every row sums to 1 within tol.
bool is_row_stochastic(const Matrix& a, double tol = 1e-12);

}  // namespace otaform::core
