#include "core/topology.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string_view>
#include <vector>

#include "core/random_stream.h"
#include "graph_reference.h"

namespace otaform::core {
namespace {

using reference::strongly_connected_by_squaring;

/// A topology of `kind` with edge probability `p` (the other fields at their defaults).
TopologySpec topology(TopologyKind kind, double p) {
  TopologySpec spec;
  spec.kind = kind;
  spec.edge_probability = p;
  return spec;
}

TopologySpec paper_topology() { return topology(TopologyKind::kErdosRenyi, 0.2); }

TEST(Topology, ErdosRenyiDrawsAreStronglyConnectedZeroOneWithSelfLoops) {
  for (int round = 0; round < 300; ++round) {
    const Matrix a = draw_topology(paper_topology(), 6, 42, round);

    ASSERT_EQ(a.rows(), 6);
    ASSERT_EQ(a.cols(), 6);
    EXPECT_TRUE(is_strongly_connected(a)) << "round " << round;
    EXPECT_TRUE(strongly_connected_by_squaring(a)) << "round " << round;
    EXPECT_TRUE((a.diagonal().array() == 1.0).all()) << "round " << round;
    EXPECT_TRUE((a.array() == 0.0 || a.array() == 1.0).all()) << "round " << round;
  }
}

/// The draw as the stream defines it: attempt by attempt, the whole matrix from the attempt's
/// stream read in order (row-major over the off-diagonal entries), kept once strongly connected
/// (by matrix power, not core's graph search).
Matrix erdos_renyi_by_definition(int n, double p, std::uint64_t seed, int round) {
  for (int attempt = 0;; ++attempt) {
    RandomStream rng(seed, StreamPurpose::kTopology, static_cast<std::uint64_t>(round),
                     static_cast<std::uint64_t>(attempt));
    Matrix a = Matrix::Identity(n, n);
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        if (i != j && rng.uniform() < p) a(i, j) = 1.0;
      }
    }
    if (strongly_connected_by_squaring(a)) return a;
  }
}

TEST(Topology, ErdosRenyiDrawIsTheStreamsFirstStronglyConnectedAttempt) {
  // The draw stops early at a receiver that hears nobody; what it keeps must be what reading
  // every attempt in full gives (sim = run and every recorded run depend on it).
  struct Case {
    int n;
    double p;
  };
  for (const Case c : {Case{1, 0.5}, Case{2, 0.3}, Case{3, 0.5}, Case{6, 0.2}, Case{12, 0.3},
                       Case{40, 0.1}, Case{100, 0.04}}) {
    for (std::uint64_t seed : {1ULL, 77ULL}) {
      for (int round = 0; round < (c.n < 100 ? 8 : 3); ++round) {
        ASSERT_EQ(Matrix(draw_topology(topology(TopologyKind::kErdosRenyi, c.p), c.n, seed, round)),
                  erdos_renyi_by_definition(c.n, c.p, seed, round))
            << "n " << c.n << " p " << c.p << " seed " << seed << " round " << round;
      }
    }
  }
}

TEST(Topology, SameSeedAndRoundGiveSameGraph) {
  for (int round : {0, 1, 17, 299}) {
    EXPECT_EQ(Matrix(draw_topology(paper_topology(), 6, 5, round)),
              Matrix(draw_topology(paper_topology(), 6, 5, round)));
  }
}

TEST(Topology, DifferentRoundsGiveDifferentGraphs) {
  // Two independent strongly connected draws (n = 6, p = 0.2) coincide with probability
  // sum_G P(G | SC)^2 = 2.9e-7 (exact enumeration of all 2^30 digraphs), so every consecutive
  // pair of 100 rounds must differ.
  int different = 0;
  for (int round = 0; round < 100; ++round) {
    different += Matrix(draw_topology(paper_topology(), 6, 9, round)) !=
                 Matrix(draw_topology(paper_topology(), 6, 9, round + 1));
  }
  EXPECT_EQ(different, 100);
}

TEST(Topology, DifferentSeedsGiveDifferentGraphs) {
  int different = 0;
  for (int round = 0; round < 100; ++round) {
    different += Matrix(draw_topology(paper_topology(), 6, 1, round)) !=
                 Matrix(draw_topology(paper_topology(), 6, 2, round));
  }
  EXPECT_EQ(different, 100);
}

TEST(Topology, ImpossibleErdosRenyiDrawThrows) {
  // p = 0: only self-loops, never strongly connected for n >= 2.
  EXPECT_THROW(draw_topology(topology(TopologyKind::kErdosRenyi, 0.0), 3, 1, 0, 50),
               std::runtime_error);
}

TEST(Topology, ErdosRenyiWithCertainEdgesIsComplete) {
  EXPECT_EQ(Matrix(draw_topology(topology(TopologyKind::kErdosRenyi, 1.0), 4, 1, 0)),
            Matrix::Ones(4, 4));
}

TEST(Topology, DisconnectedGraphIsNotStronglyConnected) {
  Matrix two_islands = Matrix::Identity(4, 4);
  two_islands(0, 1) = two_islands(1, 0) = 1.0;
  two_islands(2, 3) = two_islands(3, 2) = 1.0;

  EXPECT_FALSE(is_strongly_connected(two_islands));
  EXPECT_FALSE(strongly_connected_by_squaring(two_islands));
}

TEST(Topology, OneWayPathIsNotStronglyConnected) {
  // 0 -> 1 -> 2: weakly connected, but nothing reaches 0.
  Matrix path = Matrix::Identity(3, 3);
  path(1, 0) = 1.0;
  path(2, 1) = 1.0;

  EXPECT_FALSE(is_strongly_connected(path));
  Matrix reversed = path.transpose();
  EXPECT_FALSE(is_strongly_connected(reversed));
}

TEST(Topology, RingLinksEachNodeToItsSuccessor) {
  const int n = 5;

  const Matrix ring = ring_topology(n);

  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const bool expected = i == j || i == (j + 1) % n;
      EXPECT_EQ(ring(i, j), expected ? 1.0 : 0.0) << "(" << i << ", " << j << ")";
    }
  }
  EXPECT_TRUE(is_strongly_connected(ring));
  EXPECT_EQ(Matrix(draw_topology(topology(TopologyKind::kRing, 0.2), n, 3, 7)), ring);
}

TEST(Topology, RingWithoutOneEdgeIsNotStronglyConnected) {
  Matrix broken = ring_topology(5);
  broken(3, 2) = 0.0;

  EXPECT_FALSE(is_strongly_connected(broken));
}

TEST(Topology, CompleteGraphHasEveryLinkAndSelfLoop) {
  const Matrix complete = complete_topology(4);

  EXPECT_EQ(complete, Matrix::Ones(4, 4));
  EXPECT_TRUE(is_strongly_connected(complete));
  EXPECT_EQ(Matrix(draw_topology(topology(TopologyKind::kComplete, 0.2), 4, 3, 7)), complete);
}

TEST(Topology, SingleNodeIsStronglyConnected) {
  EXPECT_TRUE(is_strongly_connected(Matrix::Ones(1, 1)));
  EXPECT_EQ(Matrix(ring_topology(1)), Matrix::Ones(1, 1));
}

/// What the table must say of each kind. The switch names every kind (-Werror=switch-enum): a new
/// kind is a compile error here until its row is checked too.
struct ExpectedRow {
  std::string_view name;
  TopologyParameter parameter;
  bool sparse;
};
ExpectedRow expected_row(TopologyKind kind) {
  switch (kind) {
    case TopologyKind::kErdosRenyi:
      return {"erdos_renyi", TopologyParameter::kEdgeProbability, false};
    case TopologyKind::kErdosRenyiSparse:
      return {"erdos_renyi_sparse", TopologyParameter::kEdgeProbability, true};
    case TopologyKind::kComplete:
      return {"complete", TopologyParameter::kNone, false};
    case TopologyKind::kRing:
      return {"ring", TopologyParameter::kNone, true};
    case TopologyKind::kGeometric:
      return {"geometric", TopologyParameter::kRadius, false};
    case TopologyKind::kSwitching:
      return {"switching", TopologyParameter::kPeriod, false};
  }
  return {};
}

TEST(TopologyTable, EveryKindHasOneRowWithItsNameParameterAndCost) {
  const std::vector<TopologyKind> kinds = {
      TopologyKind::kErdosRenyi, TopologyKind::kComplete,  TopologyKind::kRing,
      TopologyKind::kGeometric,  TopologyKind::kSwitching, TopologyKind::kErdosRenyiSparse};
  ASSERT_EQ(kTopologyKinds.size(), kinds.size());
  for (const TopologyKind kind : kinds) {
    int rows = 0;
    for (const TopologyEntry& entry : kTopologyKinds) rows += entry.kind == kind ? 1 : 0;
    EXPECT_EQ(rows, 1) << static_cast<int>(kind);
    const TopologyEntry& entry = topology_entry(kind);
    const ExpectedRow expected = expected_row(kind);
    EXPECT_EQ(entry.name, expected.name);
    EXPECT_EQ(entry.parameter, expected.parameter) << expected.name;
    EXPECT_EQ(entry.sparse, expected.sparse) << expected.name;
    EXPECT_NE(entry.draw, nullptr) << expected.name;
  }
  EXPECT_EQ(topology_names(true), "erdos_renyi_sparse or ring");
  EXPECT_EQ(topology_names(false),
            "erdos_renyi, erdos_renyi_sparse, complete, ring, geometric or switching");
}

double off_diagonal_links(const SparseMatrix& a) {
  double links = 0.0;
  for (int i = 0; i < a.outerSize(); ++i) {
    for (SparseMatrix::InnerIterator it(a, i); it; ++it) links += it.col() != i ? 1.0 : 0.0;
  }
  return links;
}

// A row's expected links are its draws' (exactly where the graph is fixed, on average where it is
// random): output/'s size estimate rests on them.
TEST(TopologyTable, ExpectedLinksAreTheDrawnGraphs) {
  const int n = 40;
  TopologySpec spec;
  for (const TopologyKind kind :
       {TopologyKind::kComplete, TopologyKind::kRing, TopologyKind::kSwitching}) {
    spec.kind = kind;
    spec.period = 4;
    for (int round = 0; round < 4; ++round) {
      EXPECT_EQ(off_diagonal_links(draw_topology(spec, n, 1, round)),
                topology_entry(kind).expected_links(spec, n))
          << topology_entry(kind).name << " round " << round;
    }
  }
  spec.kind = TopologyKind::kSwitching;
  spec.sequence = {Matrix::Identity(3, 3), Matrix::Ones(3, 3)};
  spec.period = 2;
  EXPECT_EQ(topology_entry(spec.kind).expected_links(spec, 3), 0.0);  // the first graph's
  spec.sequence.clear();
  for (const TopologyKind kind : {TopologyKind::kErdosRenyi, TopologyKind::kErdosRenyiSparse}) {
    spec.kind = kind;
    spec.edge_probability = 0.3;
    double total = 0.0;
    const int rounds = 200;
    for (int round = 0; round < rounds; ++round) {
      total += off_diagonal_links(draw_topology(spec, n, 7, round));
    }
    const double expected = topology_entry(kind).expected_links(spec, n);
    EXPECT_DOUBLE_EQ(expected, 0.3 * n * (n - 1));
    // 200 rounds of Binomial(1560, 0.3): the mean's standard deviation is 1.3 links.
    EXPECT_NEAR(total / rounds, expected, 6.0) << topology_entry(kind).name;
  }
  EXPECT_EQ(topology_entry(TopologyKind::kGeometric).expected_links, nullptr);
}

TEST(ErdosRenyiConnectivityBound, BoundsTheStronglyConnectedShareOfDraws) {
  // n = 2: strongly connected means both links, probability p^2: the bound is exact.
  EXPECT_DOUBLE_EQ(erdos_renyi_connectivity_bound(2, 0.3), 0.09);
  EXPECT_DOUBLE_EQ(erdos_renyi_connectivity_bound(5, 1.0), 1.0);
  EXPECT_DOUBLE_EQ(erdos_renyi_connectivity_bound(5, 0.0), 0.0);
  // An upper bound on what draw_topology meets: count the strongly connected among independent
  // draws of n = 6, p = 0.2 (a draw allowed one attempt throws when it is not).
  TopologySpec spec;
  spec.edge_probability = 0.2;
  int connected = 0;
  constexpr int kDraws = 4000;
  for (int k = 0; k < kDraws; ++k) {
    try {
      draw_topology(spec, 6, 7, k, 1);
      ++connected;
    } catch (const std::runtime_error&) {
    }
  }
  EXPECT_LE(static_cast<double>(connected) / kDraws, erdos_renyi_connectivity_bound(6, 0.2) + 0.01);
  EXPECT_GT(connected, 0);
}

TEST(ErdosRenyiConnectivityBound, TheSmallestPReachesTheBound) {
  const double p = erdos_renyi_min_p(6, 0.01);
  EXPECT_GE(erdos_renyi_connectivity_bound(6, p), 0.01);
  EXPECT_LT(erdos_renyi_connectivity_bound(6, p - 1e-5), 0.01);
}

}  // namespace
}  // namespace otaform::core
