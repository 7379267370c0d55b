#include "core/stochastic.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/random_stream.h"

namespace otaform::core {
namespace {

/// Random row-stochastic n x n matrix; with `sparse`, about half the off-diagonal entries are 0
/// (as in a realised H_k), the diagonal always positive.
Matrix random_row_stochastic(int n, bool sparse, RandomStream& rng) {
  Matrix a(n, n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const bool link = i == j || !sparse || rng.uniform() < 0.5;
      a(i, j) = link ? rng.uniform_open_closed(0.0, 1.0) : 0.0;
    }
    a.row(i) /= a.row(i).sum();
  }
  return a;
}

const int kSizes[] = {2, 3, 4, 6, 10};

TEST(Stochastic, Tau1OfHandComputedMatrices) {
  Matrix a(2, 2);
  a << 1.0, 0.0,  //
      0.5, 0.5;
  Matrix b(3, 3);
  b << 0.5, 0.5, 0.0,  //
      0.0, 0.5, 0.5,   //
      0.5, 0.0, 0.5;

  // a: 1/2 (0.5 + 0.5); b: every pair of rows differs by 1/2 in two places.
  EXPECT_DOUBLE_EQ(tau1(a), 0.5);
  EXPECT_DOUBLE_EQ(tau1(b), 0.5);
  EXPECT_DOUBLE_EQ(tau1_overlap(a), 0.5);
  EXPECT_DOUBLE_EQ(tau1_overlap(b), 0.5);
}

TEST(Stochastic, BothTau1FormulasAgreeOnRandomStochasticMatrices) {
  RandomStream rng(1, StreamPurpose::kTest);
  for (int n : kSizes) {
    for (bool sparse : {false, true}) {
      for (int trial = 0; trial < 50; ++trial) {
        const Matrix a = random_row_stochastic(n, sparse, rng);

        const double t = tau1(a);

        EXPECT_NEAR(t, tau1_overlap(a), 1e-12) << "n " << n << ", sparse " << sparse;
        EXPECT_GE(t, 0.0);
        EXPECT_LE(t, 1.0 + 1e-12);
      }
    }
  }
}

/// 1/2 max_ij sum_s |A_is - A_js|, written out.
double tau1_by_definition(const Matrix& a) {
  double worst = 0.0;
  for (Eigen::Index i = 0; i < a.rows(); ++i) {
    for (Eigen::Index j = i + 1; j < a.rows(); ++j) {
      double d = 0.0;
      for (Eigen::Index s = 0; s < a.cols(); ++s) d += std::abs(a(i, s) - a(j, s));
      worst = std::max(worst, d);
    }
  }
  return 0.5 * worst;
}

/// Row-stochastic with `per_row` off-diagonal entries a row at random columns (a realised H_k
/// of a sparse graph), or with nonnegative rows that do not sum to 1 (`scale`).
Matrix random_sparse(int n, int per_row, bool scale, RandomStream& rng) {
  Matrix a = Matrix::Zero(n, n);
  for (int i = 0; i < n; ++i) {
    a(i, i) = rng.uniform_open_closed(0.0, 1.0);
    for (int e = 0; e < per_row; ++e) {
      a(i, static_cast<int>(rng.uniform() * n) % n) = rng.uniform_open_closed(0.0, 1.0);
    }
    a.row(i) /= a.row(i).sum();
    if (scale) a.row(i) *= 0.5 + rng.uniform();
  }
  return a;
}

TEST(Stochastic, SparseTau1EqualsTheDefinition) {
  RandomStream rng(3, StreamPurpose::kTest);
  for (int n : {2, 3, 7, 40, 120, 300}) {
    for (int per_row : {0, 1, 2, 4}) {
      for (bool scale : {false, true}) {
        const Matrix a = random_sparse(n, per_row, scale, rng);

        EXPECT_NEAR(tau1(a), tau1_by_definition(a), 1e-14)
            << "n " << n << ", " << per_row << " a row, scaled " << scale;
      }
    }
  }
  // Every pair of rows overlaps (a shared column): no disjoint pair decides it.
  Matrix shared = Matrix::Zero(50, 50);
  for (int i = 0; i < 50; ++i) {
    shared(i, 0) = 0.5 + 0.01 * i;
    shared(i, i) += 0.5 - 0.01 * i;
  }
  EXPECT_NEAR(tau1(shared), tau1_by_definition(shared), 1e-14);
  // Negative entries take the definition.
  Matrix signed_rows = random_sparse(30, 2, false, rng);
  signed_rows(3, 7) = -0.25;
  EXPECT_NEAR(tau1(signed_rows), tau1_by_definition(signed_rows), 1e-14);
  EXPECT_EQ(tau1(Matrix::Identity(1, 1)), 0.0);
}

/// The definition as tau1 sums each pair (over contiguous rows), every pair compared: the number
/// the pruned comparison must give to the bit.
double tau1_every_pair(const Matrix& a) {
  const Matrix rows = a.transpose();
  double worst = 0.0;
  for (Eigen::Index i = 0; i < rows.cols(); ++i) {
    for (Eigen::Index j = i + 1; j < rows.cols(); ++j) {
      worst = std::max(worst, (rows.col(i) - rows.col(j)).cwiseAbs().sum());
    }
  }
  return 0.5 * worst;
}

TEST(Stochastic, PrunedTau1IsEveryPairsNumberToTheBit) {
  RandomStream rng(4, StreamPurpose::kTest);
  for (int n : {64, 150, 300}) {
    // Window products of sparse rounds: a fifth nonzero after two (the overlaps decide which
    // pairs to compare), nearly every entry after three and mixed later (the mean row does).
    std::vector<SparseMatrix> h;
    for (int k = 0; k < 6; ++k) h.push_back(sparse_rows(random_sparse(n, 4, false, rng)));
    for (std::size_t length = 1; length <= h.size(); ++length) {
      const Matrix p = window_product(h, 0, length);
      if ((p.array() != 0.0).count() <= p.size() / 8) continue;  // the sparse form's (above)

      EXPECT_EQ(tau1(p), tau1_every_pair(p)) << "n " << n << ", L " << length;
    }
    // A mixed product with one outlying row; rows that are not stochastic; a signed entry.
    Matrix mixed = window_product(h, 0, h.size());
    mixed.row(n / 2) = random_sparse(n, n / 4, false, rng).row(0);
    Matrix scaled = random_sparse(n, n / 6, true, rng);
    Matrix full = random_row_stochastic(n, false, rng);
    Matrix signed_rows = full;
    signed_rows(1, 2) = -0.5;
    for (const Matrix* a : {&mixed, &scaled, &full, &signed_rows}) {
      EXPECT_EQ(tau1(*a), tau1_every_pair(*a)) << "n " << n;
    }
  }
}

TEST(Stochastic, OverlapsRowByRowAndByMapGiveTheSameBits) {
  RandomStream rng(5, StreamPurpose::kTest);
  for (int n : {2, 5, 40, 200}) {
    for (int per_row : {0, 1, 3, 12}) {
      for (bool scale : {false, true}) {
        Matrix a = random_sparse(n, per_row, scale, rng);
        if (per_row == 1) a.row(n - 1).setZero();  // a row where nothing arrived

        const double by_rows = detail::tau1_from_overlaps(a, true);

        EXPECT_EQ(by_rows, detail::tau1_from_overlaps(a, false)) << "n " << n << ", " << per_row;
        EXPECT_NEAR(by_rows, tau1_by_definition(a), 1e-14) << "n " << n << ", " << per_row;
      }
    }
  }
}

TEST(Stochastic, Tau1IsSubmultiplicative) {
  RandomStream rng(2, StreamPurpose::kTest);
  for (int n : kSizes) {
    for (int trial = 0; trial < 100; ++trial) {
      const Matrix p = random_row_stochastic(n, trial % 2 == 0, rng);
      const Matrix q = random_row_stochastic(n, trial % 3 == 0, rng);

      const Matrix pq = p * q;

      EXPECT_TRUE(is_row_stochastic(pq, 1e-12));
      EXPECT_LE(tau1(pq), tau1(p) * tau1(q) + 1e-12) << "n " << n;
    }
  }
}

TEST(Stochastic, Tau1OfIdentityIsOne) {
  for (int n : kSizes) {
    const Matrix identity = Matrix::Identity(n, n);

    EXPECT_EQ(tau1(identity), 1.0) << "n " << n;
    EXPECT_EQ(tau1_overlap(identity), 1.0) << "n " << n;
  }
}

TEST(Stochastic, Tau1OfRankOneStochasticMatrixIsZero) {
  RandomStream rng(3, StreamPurpose::kTest);
  for (int n : kSizes) {
    Eigen::RowVectorXd pi(n);
    for (int j = 0; j < n; ++j) pi(j) = rng.uniform_open_closed(0.0, 1.0);
    pi /= pi.sum();
    const Matrix a = Eigen::VectorXd::Ones(n) * pi;  // every row the same distribution

    EXPECT_NEAR(tau1(a), 0.0, 1e-15) << "n " << n;
    EXPECT_NEAR(tau1_overlap(a), 0.0, 1e-15) << "n " << n;
  }
}

TEST(Stochastic, IsRowStochasticAcceptsRandomStochasticMatrices) {
  RandomStream rng(4, StreamPurpose::kTest);
  for (int n : kSizes) EXPECT_TRUE(is_row_stochastic(random_row_stochastic(n, true, rng)));
}

TEST(Stochastic, IsRowStochasticRejectsWrongSumsNegativesAndEmpty) {
  Matrix sum_off(2, 2);
  sum_off << 0.5, 0.5,  //
      0.5, 0.6;
  Matrix negative(2, 2);
  negative << 1.2, -0.2,  //
      0.0, 1.0;
  Matrix slightly_off = Matrix::Identity(3, 3);
  slightly_off(1, 1) += 1e-9;

  EXPECT_FALSE(is_row_stochastic(sum_off));
  EXPECT_FALSE(is_row_stochastic(negative));
  EXPECT_FALSE(is_row_stochastic(Matrix()));
  EXPECT_FALSE(is_row_stochastic(slightly_off));
  EXPECT_TRUE(is_row_stochastic(slightly_off, 1e-8));
}

}  // namespace
}  // namespace otaform::core

namespace otaform::core {
namespace {

TEST(StochasticWindow, ProductMultipliesLaterRoundsOnTheLeft) {
  Matrix a(2, 2), b(2, 2), c(2, 2);
  a << 1, 0, 0.5, 0.5;
  b << 0.25, 0.75, 0, 1;
  c << 0, 1, 1, 0;
  const std::vector<Matrix> h = {a, b, c};
  EXPECT_TRUE(window_product(h, 0, 1).isApprox(a, 1e-15));
  EXPECT_TRUE(window_product(h, 0, 3).isApprox(c * b * a, 1e-15));
  EXPECT_TRUE(window_product(h, 1, 2).isApprox(c * b, 1e-15));
  EXPECT_TRUE(is_row_stochastic(window_product(h, 0, 3)));
}

TEST(StochasticWindow, SparseLeftProductEqualsTheDenseOne) {
  RandomStream rng(7, StreamPurpose::kTest);
  for (int n : {1, 2, 9, 120}) {
    for (int per_row : {0, 2, 5}) {
      const Matrix h = random_sparse(n, per_row, false, rng);
      const Matrix p = random_row_stochastic(n, false, rng);
      const Matrix product = left_multiply(sparse_rows(h), p);
      EXPECT_TRUE(product.isApprox(h * p, 1e-14)) << "n " << n << ", " << per_row << " a row";
      EXPECT_TRUE(is_row_stochastic(product));
      EXPECT_EQ(sparse_rows(h).nonZeros(), (h.array() != 0.0).count());
    }
  }
}

TEST(StochasticWindow, ReusedBuffersGiveTheSameBits) {
  RandomStream rng(8, StreamPurpose::kTest);
  Matrix out = Matrix::Constant(3, 5, 7.0);  // another size, then reused at each size
  Matrix rows = Matrix::Constant(2, 2, -1.0);
  for (int n : {2, 9, 70, 120}) {
    const SparseRows h = sparse_rows(random_sparse(n, 4, false, rng));
    const Matrix p = random_row_stochastic(n, false, rng);

    left_multiply(h, p, out);

    EXPECT_EQ(out, left_multiply(h, p)) << "n " << n;
    EXPECT_EQ(tau1(out, rows), tau1(out)) << "n " << n;
    EXPECT_EQ(tau1(p, rows), tau1(p)) << "n " << n;
  }
}

TEST(StochasticWindow, MixingOnlyOverTheWindow) {
  // Two permutation-like rounds never mix alone (tau1 = 1) but their product can.
  Matrix p(2, 2), q(2, 2);
  p << 1, 0, 1, 0;  // everyone copies agent 0: tau1 = 0
  q << 0, 1, 1, 0;  // swap: tau1 = 1
  EXPECT_DOUBLE_EQ(tau1(q), 1.0);
  EXPECT_DOUBLE_EQ(tau1(window_product({q, p}, 0, 2)), 0.0);
  EXPECT_THROW(window_product({q}, 0, 2), std::out_of_range);
}

}  // namespace
}  // namespace otaform::core
