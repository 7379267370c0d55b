#include "core/gilbert_elliott.h"

#include <gtest/gtest.h>

#include <vector>

#include "core/channel_model.h"
#include "test_constants.h"

namespace otaform::core {
namespace {

using testing::kN;

TEST(GilbertElliott, OutageRateAndBurstLengthMatchTheChain) {
  // p = 0.05, r = 0.25: pi_bad = p / (p + r) = 1/6, mean burst 1 / r = 4 rounds.
  const OutageSpec spec{0.05, 0.25};
  GilbertElliott chain(spec, kN, 9);
  const int rounds = 6000;
  long long bad = 0;
  long long samples = 0;
  long long bursts = 0;
  long long burst_rounds = 0;
  std::vector<char> previous(kN * kN, 0);
  for (int k = 0; k < rounds; ++k) {
    chain.advance_to(k);
    for (int i = 0; i < kN; ++i) {
      for (int j = 0; j < kN; ++j) {
        if (i == j) {
          EXPECT_FALSE(chain.out(i, j));
          continue;
        }
        const bool out = chain.out(i, j);
        bad += out;
        ++samples;
        if (out) {
          ++burst_rounds;
          if (!previous[i * kN + j]) ++bursts;
        }
        previous[i * kN + j] = out;
      }
    }
  }
  EXPECT_DOUBLE_EQ(chain.stationary_outage(), 1.0 / 6.0);
  EXPECT_DOUBLE_EQ(chain.mean_burst(), 4.0);
  // 180000 correlated samples (~ 1/r + 1/p rounds per cycle): s.e. of the rate ~ 0.003.
  EXPECT_NEAR(static_cast<double>(bad) / samples, 1.0 / 6.0, 0.01);
  EXPECT_NEAR(static_cast<double>(burst_rounds) / bursts, 4.0, 0.15);
}

TEST(GilbertElliott, StateDependsOnTheRoundNotOnTheCallHistory) {
  const OutageSpec spec{0.1, 0.3};
  GilbertElliott stepped(spec, kN, 4);
  for (int k = 0; k <= 80; ++k) stepped.advance_to(k);
  GilbertElliott jumped(spec, kN, 4);
  jumped.advance_to(80);
  GilbertElliott rewound(spec, kN, 4);
  rewound.advance_to(120);
  rewound.advance_to(80);  // earlier round: recomputed from the first round

  for (int i = 0; i < kN; ++i) {
    for (int j = 0; j < kN; ++j) {
      EXPECT_EQ(stepped.out(i, j), jumped.out(i, j));
      EXPECT_EQ(stepped.out(i, j), rewound.out(i, j));
    }
  }
}

TEST(GilbertElliott, OutagesRemoveLinksFromTheRealisationButNeverSelfLoops) {
  ChannelSpec spec;
  spec.topology.kind = TopologyKind::kComplete;
  spec.impairments.outages = {0.2, 0.2};
  const SettingChannel channel(spec, kN, 5);
  GilbertElliott chain(spec.impairments.outages, kN, 5);
  const std::vector<Vec2> positions(kN, Vec2::Zero());
  int removed = 0;
  for (int k = 0; k < 50; ++k) {
    ChannelRealisation out;
    channel.realise(k, positions, out);
    chain.advance_to(k);
    for (int i = 0; i < kN; ++i) {
      EXPECT_GT(out.links().coeff(i, i), 0.0);
      for (int j = 0; j < kN; ++j) {
        EXPECT_EQ(out.links().coeff(i, j) == 0.0, chain.out(i, j)) << k << " " << i << " " << j;
        removed += out.links().coeff(i, j) == 0.0;
      }
    }
  }
  EXPECT_GT(removed, 0);
}

}  // namespace
}  // namespace otaform::core
