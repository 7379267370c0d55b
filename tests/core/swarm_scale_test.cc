/// The sparse round at swarm scale (issue 31): erdos_renyi_sparse's draw, the O(n + m)
/// strong-connectivity check, tau_1 of a sparse H_k, the windows of a large swarm that are never
/// multiplied out, and a channel round of 20 000 agents (whose dense n x n objects alone would
/// be 3.2 GB each).

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "core/channel_round.h"
#include "core/metrics.h"
#include "core/random_stream.h"
#include "core/stochastic.h"
#include "core/theory.h"
#include "core/topology.h"
#include "graph_reference.h"

namespace otaform::core {
namespace {

TopologySpec erdos_renyi(TopologyKind kind, double p) {
  TopologySpec spec;
  spec.kind = kind;
  spec.edge_probability = p;
  return spec;
}

using reference::strongly_connected_by_squaring;

/// A random 0/1 digraph with self-loops, edge probability p.
Matrix random_graph(int n, double p, std::uint64_t seed) {
  RandomStream rng(seed, StreamPurpose::kTest);
  Matrix a = Matrix::Identity(n, n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      if (i != j && rng.uniform() < p) a(i, j) = 1.0;
    }
  }
  return a;
}

/// A row-stochastic H over `graph`'s entries with random weights.
Matrix random_weights(const Matrix& graph, std::uint64_t seed) {
  RandomStream rng(seed, StreamPurpose::kTest, 1);
  Matrix h = graph;
  for (Eigen::Index i = 0; i < h.rows(); ++i) {
    for (Eigen::Index j = 0; j < h.cols(); ++j) {
      if (h(i, j) != 0.0) h(i, j) = 0.1 + rng.uniform();
    }
    if (h.row(i).sum() > 0.0) h.row(i) /= h.row(i).sum();
  }
  return h;
}

TEST(SwarmScale, SparseErdosRenyiDrawsAreStronglyConnectedZeroOneWithSelfLoops) {
  for (int round = 0; round < 100; ++round) {
    const SparseMatrix a =
        draw_topology(erdos_renyi(TopologyKind::kErdosRenyiSparse, 0.3), 8, 42, round);
    const Matrix dense(a);
    ASSERT_EQ(dense.rows(), 8);
    EXPECT_TRUE(strongly_connected_by_squaring(dense)) << "round " << round;
    EXPECT_TRUE(((dense.array() == 0.0) || (dense.array() == 1.0)).all());
    EXPECT_TRUE((dense.diagonal().array() == 1.0).all());
    EXPECT_EQ(a.nonZeros(), (dense.array() != 0.0).count()) << "no stored zeros";
  }
}

TEST(SwarmScale, SparseErdosRenyiIsAFunctionOfSeedAndRoundAndDiffersFromTheDenseStream) {
  const TopologySpec sparse = erdos_renyi(TopologyKind::kErdosRenyiSparse, 0.2);
  const TopologySpec dense = erdos_renyi(TopologyKind::kErdosRenyi, 0.2);
  int differ_round = 0;
  int differ_kind = 0;
  for (int round = 0; round < 50; ++round) {
    const Matrix a(draw_topology(sparse, 20, 7, round));
    EXPECT_EQ(a, Matrix(draw_topology(sparse, 20, 7, round)));
    differ_round += a != Matrix(draw_topology(sparse, 20, 7, round + 1));
    differ_kind += a != Matrix(draw_topology(dense, 20, 7, round));
  }
  EXPECT_GT(differ_round, 45);
  EXPECT_GT(differ_kind, 45);  // another stream: the graphs are not erdos_renyi's
}

TEST(SwarmScale, SparseErdosRenyiHasTheDenseKindsEdgeDensity) {
  // p = 0.05 at n = 400 (mean in-degree ~20): practically every draw is strongly connected, so
  // both kinds' mean density is p; 30 rounds of 159 600 pairs: the standard error is 1e-4.
  constexpr int kN = 400;
  constexpr double kP = 0.05;
  for (const TopologyKind kind : {TopologyKind::kErdosRenyi, TopologyKind::kErdosRenyiSparse}) {
    double links = 0.0;
    double in_degree_variance = 0.0;
    constexpr int kRounds = 30;
    for (int round = 0; round < kRounds; ++round) {
      const SparseMatrix a = draw_topology(erdos_renyi(kind, kP), kN, 3, round);
      links += static_cast<double>(a.nonZeros() - kN);
      for (int i = 0; i < kN; ++i) {
        const double d = a.outerIndexPtr()[i + 1] - a.outerIndexPtr()[i] - 1 - kP * (kN - 1);
        in_degree_variance += d * d / (kN * kRounds);
      }
    }
    const double density = links / (kRounds * static_cast<double>(kN) * (kN - 1));
    EXPECT_NEAR(density, kP, 6e-4) << static_cast<int>(kind);
    // Binomial(n - 1, p): variance (n - 1) p (1 - p) = 18.95
    EXPECT_NEAR(in_degree_variance, (kN - 1) * kP * (1 - kP), 2.5) << static_cast<int>(kind);
  }
}

TEST(SwarmScale, SparseErdosRenyiEdgeCases) {
  EXPECT_EQ(Matrix(draw_topology(erdos_renyi(TopologyKind::kErdosRenyiSparse, 1.0), 5, 1, 0)),
            Matrix::Ones(5, 5));
  EXPECT_EQ(Matrix(draw_topology(erdos_renyi(TopologyKind::kErdosRenyiSparse, 0.5), 1, 1, 0)),
            Matrix::Ones(1, 1));
  EXPECT_THROW(draw_topology(erdos_renyi(TopologyKind::kErdosRenyiSparse, 1e-6), 50, 1, 0, 20),
               std::runtime_error);
}

TEST(SwarmScale, StronglyConnectedAgreesWithMatrixPowers) {
  int connected = 0;
  for (std::uint64_t seed = 1; seed <= 300; ++seed) {
    const int n = 2 + static_cast<int>(seed % 12);
    const Matrix a = random_graph(n, 0.15 + 0.002 * static_cast<double>(seed % 100), seed);
    const bool want = strongly_connected_by_squaring(a);
    connected += want;
    EXPECT_EQ(is_strongly_connected(sparse_of(a)), want) << "seed " << seed;
  }
  EXPECT_GT(connected, 30);  // both outcomes are exercised
  EXPECT_LT(connected, 270);
}

TEST(SwarmScale, Tau1OfASparseMatrixIsTheDenseFormsNumberToTheBit) {
  for (std::uint64_t seed = 1; seed <= 200; ++seed) {
    const int n = 20 + static_cast<int>(seed % 80);
    // Mean in-degree ~2..5: below the dense form's 1/8 fill, so both take the sparse route, or
    // above it for some (the pairwise one).
    const double p = (2.0 + static_cast<double>(seed % 4)) / n;
    const Matrix h = random_weights(random_graph(n, p, seed), seed);
    const double dense = tau1(h);
    const double sparse = tau1(sparse_of(h));
    EXPECT_EQ(sparse, dense) << "seed " << seed;
    EXPECT_NEAR(sparse, tau1_overlap(h), 1e-12);
  }
  // The two largest rows share a column: no shortcut, every overlap is summed.
  {
    Matrix h = random_weights(random_graph(60, 0.05, 9), 9);
    h.row(0).setZero();
    h.row(1).setZero();
    h(0, 5) = h(0, 7) = 0.5;
    h(1, 5) = h(1, 9) = 0.5;
    h.bottomRows(58) *= 0.99;
    EXPECT_EQ(tau1(sparse_of(h)), tau1(h));
  }
  // A zero row and the fully mixed case.
  Matrix h = Matrix::Constant(30, 30, 1.0 / 30);
  h.row(3).setZero();
  EXPECT_EQ(tau1(sparse_of(h)), tau1(h));
  EXPECT_EQ(tau1(sparse_of(Matrix::Constant(30, 30, 1.0 / 30))), 0.0);
}

TEST(SwarmScale, AnUnformedWindowCertifiesTau1OfOneExactlyWhenTheProductHasIt) {
  int certified = 0;
  int mixing = 0;
  for (std::uint64_t seed = 1; seed <= 120; ++seed) {
    const int n = 10 + static_cast<int>(seed % 50);
    const int length = 1 + static_cast<int>(seed % 4);
    std::vector<SparseMatrix> h;
    for (int k = 0; k < length; ++k) {
      const double p = 1.5 / n;  // sparse: products of a few rounds still have disjoint rows
      h.push_back(sparse_of(random_weights(random_graph(n, p, seed * 10 + k), seed * 10 + k)));
    }
    const double full = tau1(window_product(h, 0, static_cast<std::size_t>(length)));
    const double unformed = unformed_window_tau1(h, 0, static_cast<std::size_t>(length));
    if (std::isnan(unformed)) {
      EXPECT_LT(full, 1.0 - 1e-12) << "seed " << seed << ": every pair was tried";
      ++mixing;
    } else {
      EXPECT_EQ(unformed, 1.0);
      EXPECT_NEAR(full, 1.0, 1e-12) << "seed " << seed;
      ++certified;
    }
  }
  EXPECT_GT(certified, 10);
  EXPECT_GT(mixing, 3);
  // Out of budget: not computed.
  std::vector<SparseMatrix> mixed{sparse_of(Matrix::Constant(40, 40, 1.0 / 40))};
  EXPECT_TRUE(std::isnan(unformed_window_tau1(mixed, 0, 1, 100)));
}

TEST(SwarmScale, ALargeSwarmsMixingCurveStopsWhereNoWindowIsComputed) {
  // n = 3000 > kDenseWindowAgents, mean in-degree 2 ln n = 16: one round's H_k has disjoint rows
  // (tau_1 = 1); rows of longer products meet (256 entries a row already at L = 2), and no pair
  // is certified within the budget.
  constexpr int kN = 3000;
  std::vector<SparseMatrix> h;
  for (int k = 0; k < 8; ++k) {
    const SparseMatrix graph = draw_topology(
        erdos_renyi(TopologyKind::kErdosRenyiSparse, 2.0 * std::log(kN) / kN), kN, 11, k);
    SparseMatrix w = graph;
    for (int i = 0; i < kN; ++i) {
      const double row = graph.outerIndexPtr()[i + 1] - graph.outerIndexPtr()[i];
      for (SparseMatrix::InnerIterator it(w, i); it; ++it) it.valueRef() = 1.0 / row;
    }
    h.push_back(w);
  }
  const std::vector<MixingWindow> curve = mixing_curve(h, 8);
  ASSERT_GE(curve.size(), 1u);
  ASSERT_LT(curve.size(), 8u);
  // tau_1 = 1 up to the rows' sums' rounding (L = 1: the dense definition's number), exactly 1
  // where an unformed window certified it.
  for (const MixingWindow& w : curve) {
    EXPECT_NEAR(w.tau1_worst, 1.0, 1e-12) << "L = " << w.window;
    EXPECT_EQ(w.mu, 0.0);
  }
  const std::vector<double> first = window_tau1(h, 1);
  ASSERT_EQ(first.size(), 8u);
  for (double t : first) EXPECT_NEAR(t, 1.0, 1e-12);
}

TEST(SwarmScale, ARoundOfTwentyThousandAgentsIsSparse) {
  constexpr int kN = 20000;
  ChannelSpec spec;
  spec.topology = erdos_renyi(TopologyKind::kErdosRenyiSparse, 2.0 * std::log(kN) / kN);
  ChannelRound channel(spec, kN, 5);
  RoundInput input;
  for (int j = 0; j < kN; ++j) {
    input.amplitudes.push_back(SlotVector(0.001 * j, -0.002 * j, 1.0));
    input.positions.emplace_back(0.001 * j, -0.002 * j);
  }
  RoundOutcome out;
  channel.run(0, input, out);
  const SparseMatrix& h = out.weights;
  ASSERT_EQ(h.rows(), kN);
  EXPECT_LT(h.nonZeros(), 40L * kN);  // about 21 a row
  EXPECT_EQ(out.active_links, h.nonZeros() - kN);
  for (int i = 0; i < kN; ++i) {
    double sum = 0.0;
    Vec2 mean = Vec2::Zero();
    for (SparseMatrix::InnerIterator it(h, i); it; ++it) {
      sum += it.value();
      mean += it.value() * input.positions[static_cast<std::size_t>(it.col())];
    }
    ASSERT_NEAR(sum, 1.0, 1e-12) << "row " << i;
    ASSERT_TRUE(out.aggregates[static_cast<std::size_t>(i)].valid);
    // zeta_i = sum_j h_ij p~_j: the aggregate is the convex combination H_k records.
    ASSERT_LT((out.aggregates[static_cast<std::size_t>(i)].zeta - mean).norm(), 1e-12);
  }
  // Two rows share no column: tau_1 is half their row sums, 1 to rounding.
  EXPECT_NEAR(tau1(h), 1.0, 1e-12);
}

TEST(SwarmScale, ALargeSwarmsDisagreementIsItsFarthestPair) {
  // Beyond kPairwiseDisagreement agents the hull's calipers replace the n^2 pairs.
  RandomStream rng(4, StreamPurpose::kTest);
  std::vector<Vec2> x;
  for (std::size_t i = 0; i < kPairwiseDisagreement + 500; ++i) {
    x.emplace_back(rng.uniform(-3, 3), rng.uniform(-1, 1));
  }
  double pairwise = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    for (std::size_t j = i + 1; j < x.size(); ++j)
      pairwise = std::max(pairwise, (x[i] - x[j]).norm());
  }
  EXPECT_NEAR(disagreement(x), pairwise, 1e-12 * pairwise);
}

}  // namespace
}  // namespace otaform::core
