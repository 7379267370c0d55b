#include "core/stochastic.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <unordered_map>
#include <utility>

namespace otaform::core {

namespace {

/// Rows from which tau1_pairwise prunes pairs (below, every pair is compared).
constexpr Eigen::Index kPrunedRows = 64;
/// Pivot rows of the pruning.
constexpr int kPivots = 12;

/// The definition, pair by pair over contiguous rows: O(n^3) for n rows, max_ij of
/// ||row_i - row_j||_1 / 2. From kPrunedRows rows on, pairs that cannot be the farthest are
/// skipped: with d(i, p) the distances to a few pivot rows p (each a farthest row from the
/// pivots before it), d(i, j) <= d(i, p) + d(p, j), so a pair whose bound is below the farthest
/// pair found by a margin far above the rounding of these sums (1e-9 against ~1e-13) is not the
/// maximum. Every pair that could be is compared as the definition compares it, so the result is
/// the definition's number to the bit; a window product whose rows have mixed is all but a few
/// pairs pruned.
double tau1_pairwise(const Matrix& a) {
  const Matrix rows = a.transpose();  // column i is row i of a
  const Eigen::Index n = rows.cols();
  const auto distance = [&rows](Eigen::Index i, Eigen::Index j) {
    return (rows.col(i) - rows.col(j)).cwiseAbs().sum();  // the same bits either way round
  };
  double worst = 0.0;
  if (n < kPrunedRows) {
    for (Eigen::Index i = 0; i < n; ++i) {
      for (Eigen::Index j = i + 1; j < n; ++j) worst = std::max(worst, distance(i, j));
    }
    return 0.5 * worst;
  }
  Matrix to_pivot(n, kPivots);  // to_pivot(i, t): distance of row i from pivot t
  Eigen::VectorXd nearest = Eigen::VectorXd::Constant(n, std::numeric_limits<double>::infinity());
  Eigen::Index pivot = 0;
  for (int t = 0; t < kPivots; ++t) {
    for (Eigen::Index i = 0; i < n; ++i) to_pivot(i, t) = i == pivot ? 0.0 : distance(pivot, i);
    worst = std::max(worst, to_pivot.col(t).maxCoeff());
    nearest = nearest.cwiseMin(to_pivot.col(t));
    nearest.maxCoeff(&pivot);  // the row farthest from every pivot so far
  }
  constexpr double kMargin = 1e-9;
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = i + 1; j < n; ++j) {
      if ((to_pivot.row(i) + to_pivot.row(j)).minCoeff() < worst - kMargin) continue;
      worst = std::max(worst, distance(i, j));
    }
  }
  return 0.5 * worst;
}

/// For a nonnegative A, 1/2 sum_s |A_is - A_js| = (s_i + s_j)/2 - sum_s min(A_is, A_js) with s_i
/// the row sums: only pairs of rows that share a column need a sum of minima, and of the others
/// (disjoint rows) only the one with the largest s_i + s_j counts. With c_s entries in column s
/// that is O(sum_s c_s^2 + n log n) instead of O(n^3): a realised H_k has a few entries a row.
/// `columns[s]` holds column s's nonzeros (row, value) by ascending row, `sum` the row sums.
double tau1_of_columns(const std::vector<std::vector<std::pair<std::uint32_t, double>>>& columns,
                       const std::vector<double>& sum) {
  const std::size_t n = sum.size();
  std::unordered_map<std::uint64_t, double> overlap;  // key i * n + j, i < j
  for (const auto& column : columns) {
    for (std::size_t x = 0; x < column.size(); ++x) {
      for (std::size_t y = x + 1; y < column.size(); ++y) {
        overlap[column[x].first * static_cast<std::uint64_t>(n) + column[y].first] +=
            std::min(column[x].second, column[y].second);
      }
    }
  }
  double worst = 0.0;
  for (const auto& [key, shared] : overlap) {
    worst = std::max(worst, 0.5 * (sum[key / n] + sum[key % n]) - shared);
  }
  // Disjoint rows: by decreasing row sum, the first partner of i that shares no column with it
  // is i's best; stop once no pair of the rest can beat what is found.
  std::vector<std::uint32_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = static_cast<std::uint32_t>(i);
  std::sort(order.begin(), order.end(),
            [&sum](std::uint32_t x, std::uint32_t y) { return sum[x] > sum[y]; });
  for (std::size_t x = 0; x + 1 < n; ++x) {
    if (0.5 * (sum[order[x]] + sum[order[x + 1]]) <= worst) break;
    for (std::size_t y = x + 1; y < n; ++y) {
      const double bound = 0.5 * (sum[order[x]] + sum[order[y]]);
      if (bound <= worst) break;
      const std::uint32_t i = std::min(order[x], order[y]);
      const std::uint32_t j = std::max(order[x], order[y]);
      if (overlap.count(i * static_cast<std::uint64_t>(n) + j) == 0) {
        worst = bound;
        break;
      }
    }
  }
  return worst;
}

using Columns = std::vector<std::vector<std::pair<std::uint32_t, double>>>;

double tau1_sparse(const Matrix& a) {
  const auto n = static_cast<std::size_t>(a.rows());
  std::vector<double> sum(n, 0.0);
  Columns columns(n);
  for (Eigen::Index s = 0; s < a.cols(); ++s) {
    for (Eigen::Index i = 0; i < a.rows(); ++i) {
      const double v = a(i, s);
      if (v == 0.0) continue;
      columns[static_cast<std::size_t>(s)].emplace_back(static_cast<std::uint32_t>(i), v);
      sum[static_cast<std::size_t>(i)] += v;
    }
  }
  return tau1_of_columns(columns, sum);
}

}  // namespace

double tau1(const Matrix& a) {
  if (a.rows() <= 1) return 0.0;
  // The sparse form needs A >= 0 and pays off while rows are short (H_k; not window products).
  const Eigen::Index nonzeros = (a.array() != 0.0).count();
  if ((a.array() < 0.0).any() || nonzeros > a.size() / 8) return tau1_pairwise(a);
  return tau1_sparse(a);
}

double tau1(const SparseMatrix& a) {
  if (a.rows() <= 1) return 0.0;
  const auto n = static_cast<std::size_t>(a.rows());
  Eigen::Index nonzeros = 0;
  bool negative = false;
  for (Eigen::Index k = 0; k < a.nonZeros(); ++k) {
    nonzeros += a.valuePtr()[k] != 0.0;
    negative = negative || a.valuePtr()[k] < 0.0;
  }
  if (negative || nonzeros > a.size() / 8) return tau1(Matrix(a));  // as the dense form decides
  std::vector<double> sum(n, 0.0);
  for (Eigen::Index i = 0; i < a.rows(); ++i) {
    for (SparseMatrix::InnerIterator it(a, i); it; ++it) {
      if (it.value() != 0.0) sum[static_cast<std::size_t>(i)] += it.value();
    }
  }
  // The two largest rows (in tau1_of_columns's order) sharing no column: every pair's value is at
  // most theirs, so it is the answer, without the O(sum_s c_s^2) overlaps. A large H_k's rows
  // rarely meet (d^2 / n).
  std::vector<std::uint32_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = static_cast<std::uint32_t>(i);
  std::sort(order.begin(), order.end(),
            [&sum](std::uint32_t x, std::uint32_t y) { return sum[x] > sum[y]; });
  {
    std::vector<Eigen::Index> first;
    for (SparseMatrix::InnerIterator it(a, order[0]); it; ++it) {
      if (it.value() != 0.0) first.push_back(it.col());
    }
    bool meet = false;
    for (SparseMatrix::InnerIterator it(a, order[1]); it && !meet; ++it) {
      meet = it.value() != 0.0 && std::binary_search(first.begin(), first.end(), it.col());
    }
    if (!meet) return 0.5 * (sum[order[0]] + sum[order[1]]);
  }
  Columns columns(n);  // the row sums are those above (the same additions, in the same order)
  for (Eigen::Index i = 0; i < a.rows(); ++i) {  // by rows: each column's rows ascend
    for (SparseMatrix::InnerIterator it(a, i); it; ++it) {
      if (it.value() == 0.0) continue;
      columns[static_cast<std::size_t>(it.col())].emplace_back(static_cast<std::uint32_t>(i),
                                                               it.value());
    }
  }
  return tau1_of_columns(columns, sum);
}

double tau1_overlap(const Matrix& a) {
  if (a.rows() <= 1) return 0.0;
  double least = 1.0;
  for (Eigen::Index i = 0; i < a.rows(); ++i) {
    for (Eigen::Index j = i + 1; j < a.rows(); ++j) {
      least = std::min(least, a.row(i).cwiseMin(a.row(j)).sum());
    }
  }
  return 1.0 - least;
}

SparseRows sparse_rows(const Matrix& h) { return h.sparseView(0.0, 0.0); }

Matrix left_multiply(const SparseRows& h, const Matrix& p) { return h * p; }

Matrix window_product(const std::vector<SparseMatrix>& h, std::size_t k, std::size_t length) {
  Matrix p(h.at(k));
  for (std::size_t s = 1; s < length; ++s) p = left_multiply(h.at(k + s), p);
  return p;
}

std::vector<SparseRows> sparse_rows(const std::vector<Matrix>& h) {
  std::vector<SparseRows> sparse;
  sparse.reserve(h.size());
  for (const Matrix& hk : h) sparse.push_back(sparse_rows(hk));
  return sparse;
}

Matrix window_product(const std::vector<Matrix>& h, std::size_t k, std::size_t length) {
  return window_product(sparse_rows(h), k, length);
}

bool is_row_stochastic(const Matrix& a, double tol) {
  if (a.size() == 0 || (a.array() < -tol).any()) return false;
  return ((a.rowwise().sum().array() - 1.0).abs() <= tol).all();
}

}  // namespace otaform::core
