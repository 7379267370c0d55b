#pragma once
/// Tools on (row-)stochastic matrices.

#include "core/types.h"

namespace otaform::core {

/// tau_1(A) = 1/2 max_ij sum_s |A_is - A_js|  (coefficient of ergodicity, A row-stochastic).
double tau1(const Matrix& a);
/// tau_1(A) = 1 - min_ij sum_s min(A_is, A_js): the same number for row-stochastic A.
double tau1_overlap(const Matrix& a);
/// Every entry >= -tol and every row sums to 1 within tol.
bool is_row_stochastic(const Matrix& a, double tol = 1e-12);

}  // namespace otaform::core
