#include "core/metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "core/topology.h"

namespace otaform::core {
namespace {

TEST(Metrics, FormationMseOfSquareCornersIsTwo) {
  // Mean (1, 1); every corner is at squared distance 2 from it.
  const std::vector<Vec2> corners = {Vec2(0, 0), Vec2(2, 0), Vec2(0, 2), Vec2(2, 2)};

  EXPECT_DOUBLE_EQ(formation_mse(corners), 2.0);
}

TEST(Metrics, FormationMseOfUnevenPoints) {
  const std::vector<Vec2> points = {Vec2(0, 0), Vec2(0, 0), Vec2(3, 0)};

  // Mean (1, 0); squared distances 1, 1, 4; MSE = 6 / 3.
  EXPECT_DOUBLE_EQ(formation_mse(points), 2.0);
}

TEST(Metrics, FormationMseIsZeroWhenAllAgree) {
  EXPECT_EQ(formation_mse({Vec2(1.5, -2.0), Vec2(1.5, -2.0), Vec2(1.5, -2.0)}), 0.0);
  EXPECT_EQ(formation_mse({Vec2(3.0, 4.0)}), 0.0);
  EXPECT_EQ(formation_mse({}), 0.0);
}

TEST(Metrics, FormationMseIgnoresCommonTranslation) {
  const std::vector<Vec2> a = {Vec2(0, 1), Vec2(2, -1), Vec2(5, 3)};
  std::vector<Vec2> b = a;
  for (Vec2& p : b) p += Vec2(100.0, -40.0);

  EXPECT_NEAR(formation_mse(a), formation_mse(b), 1e-10);
}

TEST(Metrics, DisagreementIsLargestPairwiseDistance) {
  const std::vector<Vec2> points = {Vec2(0, 0), Vec2(3, 4), Vec2(1, 1), Vec2(-1, 0)};

  // Largest pair: (3, 4) and (-1, 0), distance sqrt(16 + 16).
  EXPECT_DOUBLE_EQ(disagreement(points), std::sqrt(32.0));
  EXPECT_EQ(disagreement({Vec2(1, 1)}), 0.0);
  EXPECT_EQ(disagreement({}), 0.0);
}

TEST(Metrics, ActiveLinksCountOffDiagonalNonzeros) {
  Matrix links(3, 3);
  links << 0.9, 0.0, 0.3,  //
      0.2, 0.5, 0.0,       //
      0.0, 0.7, 1.0;

  EXPECT_EQ(active_links(links), 3);
  EXPECT_EQ(active_links(Matrix::Identity(4, 4)), 0);
  EXPECT_EQ(active_links(complete_topology(6)), 30);
}

TEST(Metrics, RoundCostsThreeOtaSlotsAndTwoTransmissionsPerLink) {
  const TransmissionCount idle = round_transmissions(0);
  const TransmissionCount busy = round_transmissions(10);

  EXPECT_EQ(idle.ota, 3);
  EXPECT_EQ(idle.node_to_node, 0);
  EXPECT_EQ(busy.ota, 3);
  EXPECT_EQ(busy.node_to_node, 20);
}

TEST(Metrics, TransmissionCountsAccumulate) {
  TransmissionCount total;

  for (int k = 0; k < 300; ++k) total += round_transmissions(k % 4);

  EXPECT_EQ(total.ota, 900);
  EXPECT_EQ(total.node_to_node, 2 * 75 * (0 + 1 + 2 + 3));
}

TEST(Metrics, PaperChannelGivesAboutThreeThousandLinksIn300Rounds) {
  // Exact enumeration of all 2^30 digraphs on 6 nodes (734,774,776 strongly connected, OEIS
  // A003030) gives, for p = 0.2 conditioned on strong connectivity, 10.263 links per round with
  // standard deviation 1.617: over 300 independent rounds 3079 +- 28. The asserted range
  // [2940, 3220] is +-5 sigma; the paper's 6018 node-to-node transmissions (3009 links) lie in it.
  TopologySpec paper;
  paper.kind = TopologyKind::kErdosRenyi;
  paper.edge_probability = 0.2;
  for (std::uint64_t seed : {1u, 2u, 3u, 4u, 5u}) {
    TransmissionCount total;
    int links = 0;

    for (int round = 0; round < 300; ++round) {
      const int active = active_links(draw_topology(paper, 6, seed, round));
      links += active;
      total += round_transmissions(active);
    }

    EXPECT_GE(links, 2940) << "seed " << seed;
    EXPECT_LE(links, 3220) << "seed " << seed;
    EXPECT_EQ(total.ota, 900);
    EXPECT_EQ(total.node_to_node, 2 * links);
  }
}

}  // namespace
}  // namespace otaform::core
