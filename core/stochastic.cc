#include "core/stochastic.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <unordered_map>
#include <utility>

namespace otaform::core {

namespace {

/// Rows from which tau1_pairwise prunes pairs (below, every pair is compared).
constexpr Eigen::Index kPrunedRows = 64;
/// A pair is skipped only when its bound is below the farthest pair found so far by this much,
/// relative to the largest row's L1 norm: far above the rounding of the sums that make the bound
/// and the distance (about n u, 5e-13 at n = 2048), so a skipped pair cannot be the farthest.
constexpr double kMargin = 1e-9;
/// tau1_of_columns goes row by row while n^2 <= kRowsPerPair times the pairs of entries that
/// share a column: a map insertion costs about as much as that many accumulator steps.
constexpr double kRowsPerPair = 32.0;

/// The distance of two rows, columns i and j of `rows` (a transposed: contiguous rows), as the
/// definition sums it: the same bits either way round.
double row_distance(const Matrix& rows, Eigen::Index i, Eigen::Index j) {
  return (rows.col(i) - rows.col(j)).cwiseAbs().sum();
}

/// The farthest pair by the triangle inequality through the mean row c: d(i, j) <= d(i, c) +
/// d(c, j) (any c gives a bound; the entrywise median, nearer in L1, compares fewer pairs but
/// costs more than it saves). Rows by decreasing d(i, c); for each, its partners down the order
/// until even the bound cannot beat the farthest pair found. A mixed window product has a few
/// outlying rows and the rest near c: at n = 1000, 0.1-2 % of the pairs are compared for L >= 4,
/// 10-20 % at L = 3.
double farthest_through_center(const Matrix& rows, double margin) {
  const Eigen::Index n = rows.cols();
  const Eigen::VectorXd center = rows.rowwise().mean();
  Eigen::VectorXd radius(n);
  for (Eigen::Index i = 0; i < n; ++i) radius[i] = (rows.col(i) - center).cwiseAbs().sum();
  std::vector<Eigen::Index> order(static_cast<std::size_t>(n));
  std::iota(order.begin(), order.end(), Eigen::Index{0});
  std::sort(order.begin(), order.end(), [&radius](Eigen::Index x, Eigen::Index y) {
    return radius[x] > radius[y] || (radius[x] == radius[y] && x < y);
  });
  double worst = 0.0;
  for (std::size_t x = 0; x + 1 < order.size(); ++x) {
    const double rx = radius[order[x]];
    if (rx + radius[order[x + 1]] < worst - margin) break;  // nor any later pair
    for (std::size_t y = x + 1; y < order.size(); ++y) {
      if (rx + radius[order[y]] < worst - margin) break;
      worst = std::max(worst, row_distance(rows, order[x], order[y]));
    }
  }
  return worst;
}

/// A's nonzeros by columns: `columns[s]` holds column s's (row, value) by ascending row.
using Columns = std::vector<std::vector<std::pair<std::uint32_t, double>>>;

/// The overlaps sum_s min(A_xs, A_ys) of one row x with every later row y, a row at a time in a
/// dense accumulator: O(n + sum over x's columns of their entries below x) a row, O(n + nnz)
/// memory. Each pair's minima are added in ascending column order (as tau1_by_map adds them).
class LaterOverlaps {
 public:
  explicit LaterOverlaps(const Columns& columns, std::size_t n)
      : columns_(columns), entries_(n), shared_(n, 0.0), met_(n, 0) {
    for (std::size_t s = 0; s < columns.size(); ++s) {
      for (std::size_t at = 0; at < columns[s].size(); ++at) {
        entries_[columns[s][at].first].emplace_back(static_cast<std::uint32_t>(s),
                                                    static_cast<std::uint32_t>(at));
      }
    }
  }
  /// Row x's overlaps with the rows after it: shared(y) and met(y) (whether they share a
  /// column) for y > x, until the next call.
  void of(std::size_t x) {
    std::fill(shared_.begin() + static_cast<std::ptrdiff_t>(x) + 1, shared_.end(), 0.0);
    std::fill(met_.begin() + static_cast<std::ptrdiff_t>(x) + 1, met_.end(), 0);
    for (const auto& [s, at] : entries_[x]) {
      const auto& column = columns_[s];
      for (std::size_t y = at + 1; y < column.size(); ++y) {
        shared_[column[y].first] += std::min(column[at].second, column[y].second);
        met_[column[y].first] = 1;
      }
    }
  }
  double shared(std::size_t y) const { return shared_[y]; }
  bool met(std::size_t y) const { return met_[y] != 0; }

 private:
  const Columns& columns_;
  std::vector<std::vector<std::pair<std::uint32_t, std::uint32_t>>> entries_;  // (column, at)
  std::vector<double> shared_;
  std::vector<char> met_;
};

/// tau1_of_columns's number (below) with the overlaps row by row (LaterOverlaps) instead of a
/// map over pairs; the disjoint pairs' best is the same maximum, so the result is the same to
/// the bit.
double tau1_by_rows(const Columns& columns, const std::vector<double>& sum) {
  const std::size_t n = sum.size();
  LaterOverlaps overlaps(columns, n);
  double worst = 0.0;     // over pairs that share a column
  double disjoint = 0.0;  // over pairs that share none: (s_i + s_j) / 2
  for (std::size_t x = 0; x < n; ++x) {
    overlaps.of(x);
    for (std::size_t y = x + 1; y < n; ++y) {
      const double half = 0.5 * (sum[x] + sum[y]);
      if (overlaps.met(y)) {
        worst = std::max(worst, half - overlaps.shared(y));
      } else {
        disjoint = std::max(disjoint, half);
      }
    }
  }
  return std::max(worst, disjoint);
}

/// For a nonnegative A, 1/2 sum_s |A_is - A_js| = (s_i + s_j)/2 - sum_s min(A_is, A_js) with s_i
/// the row sums: only pairs of rows that share a column need a sum of minima, and of the others
/// (disjoint rows) only the one with the largest s_i + s_j counts. With c_s entries in column s
/// that is O(sum_s c_s^2 + n log n) instead of O(n^3): a realised H_k has a few entries a row.
/// The overlaps are kept in a map over pairs: O(sum_s c_s^2) memory. `sum` holds the row sums.
double tau1_by_map(const Columns& columns, const std::vector<double>& sum) {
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

/// The pairs of entries that share a column, sum_s c_s (c_s - 1) / 2.
double column_pairs(const Columns& columns) {
  double pairs = 0.0;
  for (const auto& column : columns) {
    const auto c = static_cast<double>(column.size());
    pairs += 0.5 * c * (c - 1.0);
  }
  return pairs;
}

/// tau_1 of a nonnegative A from its overlaps: row by row while n^2 <= kRowsPerPair times the
/// pairs that share a column (a window product of two rounds, any H_k of a few thousand
/// agents), else by a map over the pairs (a large swarm's H_k: O(nnz)-ish memory, no n^2 scan).
double tau1_of_columns(const Columns& columns, const std::vector<double>& sum) {
  const auto n = static_cast<double>(sum.size());
  return n * n <= kRowsPerPair * column_pairs(columns) ? tau1_by_rows(columns, sum)
                                                       : tau1_by_map(columns, sum);
}

/// A's nonzeros by columns and its row sums (A nonnegative).
std::pair<Columns, std::vector<double>> columns_of(const Matrix& a) {
  const auto n = static_cast<std::size_t>(a.rows());
  std::pair<Columns, std::vector<double>> out{Columns(static_cast<std::size_t>(a.cols())),
                                              std::vector<double>(n, 0.0)};
  auto& [columns, sum] = out;
  for (Eigen::Index s = 0; s < a.cols(); ++s) {
    for (Eigen::Index i = 0; i < a.rows(); ++i) {
      const double v = a(i, s);
      if (v == 0.0) continue;
      columns[static_cast<std::size_t>(s)].emplace_back(static_cast<std::uint32_t>(i), v);
      sum[static_cast<std::size_t>(i)] += v;
    }
  }
  return out;
}

/// The farthest pair of a nonnegative A from its overlaps: d(i, j) = s_i + s_j - 2 sum_s
/// min(A_is, A_js) (s_i the row sums) up to rounding, from LaterOverlaps; only pairs whose
/// estimate comes within the margin of the farthest found are compared by the definition. A
/// window product of two sparse rounds (a fifth of its entries nonzero at n = 1000, every pair of
/// rows at about the same distance) compares a few pairs instead of all.
double farthest_from_overlaps(const Matrix& a, const Matrix& rows, double margin) {
  const auto [columns, sum] = columns_of(a);
  const std::size_t n = sum.size();
  LaterOverlaps overlaps(columns, n);
  double worst = 0.0;
  for (std::size_t x = 0; x + 1 < n; ++x) {
    overlaps.of(x);
    for (std::size_t y = x + 1; y < n; ++y) {
      if (sum[x] + sum[y] - 2.0 * overlaps.shared(y) < worst - margin) continue;
      worst = std::max(
          worst, row_distance(rows, static_cast<Eigen::Index>(x), static_cast<Eigen::Index>(y)));
    }
  }
  return worst;
}

/// The definition, max_ij of ||row_i - row_j||_1 / 2, over contiguous rows; O(n^3) for n rows.
/// From kPrunedRows rows on, pairs that cannot be the farthest are skipped (above): every pair
/// that could be is compared as the definition compares it, so the result is the definition's
/// number to the bit. A nonnegative A with at most a quarter of its entries in a column on
/// average goes by its overlaps, any other by the mean row.
double tau1_pairwise(const Matrix& a, bool nonnegative, Matrix& rows) {
  rows = a.transpose();  // column i is row i of a
  const Eigen::Index n = rows.cols();
  if (n < kPrunedRows) {
    double worst = 0.0;
    for (Eigen::Index i = 0; i < n; ++i) {
      for (Eigen::Index j = i + 1; j < n; ++j) worst = std::max(worst, row_distance(rows, i, j));
    }
    return 0.5 * worst;
  }
  const double margin = kMargin * std::max(1.0, rows.cwiseAbs().colwise().sum().maxCoeff());
  if (nonnegative) {
    double column_fill = 0.0;  // sum_s c_s^2
    for (Eigen::Index s = 0; s < a.cols(); ++s) {
      const auto c = static_cast<double>((a.col(s).array() != 0.0).count());
      column_fill += c * c;
    }
    if (column_fill <=
        0.25 * static_cast<double>(n) * static_cast<double>(n) * static_cast<double>(a.cols())) {
      return 0.5 * farthest_from_overlaps(a, rows, margin);
    }
  }
  return 0.5 * farthest_through_center(rows, margin);
}

double tau1_sparse(const Matrix& a) {
  const auto [columns, sum] = columns_of(a);
  return tau1_of_columns(columns, sum);
}

}  // namespace

namespace detail {

double tau1_from_overlaps(const Matrix& a, bool by_rows) {
  const auto [columns, sum] = columns_of(a);
  return by_rows ? tau1_by_rows(columns, sum) : tau1_by_map(columns, sum);
}

}  // namespace detail

double tau1(const Matrix& a) {
  Matrix rows;
  return tau1(a, rows);
}

double tau1(const Matrix& a, Matrix& rows) {
  if (a.rows() <= 1) return 0.0;
  // The sparse form needs A >= 0 and pays off while rows are short (H_k; not window products).
  const Eigen::Index nonzeros = (a.array() != 0.0).count();
  const bool nonnegative = !(a.array() < 0.0).any();
  if (!nonnegative || nonzeros > a.size() / 8) return tau1_pairwise(a, nonnegative, rows);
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

void left_multiply(const SparseRows& h, const Matrix& p, Matrix& out) { out.noalias() = h * p; }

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
