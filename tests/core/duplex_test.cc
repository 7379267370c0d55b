#include "core/duplex.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/channel_model.h"
#include "core/modulation.h"
#include "core/stochastic.h"
#include "core/wmac.h"

namespace otaform::core {
namespace {

DuplexSpec half(int groups, GroupAssignment assignment = GroupAssignment::kRandom,
                double self_weight = 1.0) {
  DuplexSpec d;
  d.groups = groups;
  d.assignment = assignment;
  d.self_weight = self_weight;
  return d;
}

TEST(DuplexGroups, FullDuplexHasNoGroups) {
  EXPECT_TRUE(duplex_groups(DuplexSpec(), 1, 0, 6).empty());
  EXPECT_EQ(listening_subrounds(DuplexSpec()), 1);
  EXPECT_EQ(listening_subrounds(half(3)), 2);
}

TEST(DuplexGroups, RotatingShiftsEveryAgentByOneGroupARound) {
  EXPECT_EQ(duplex_groups(half(2, GroupAssignment::kRotating), 1, 0, 5),
            (std::vector<int>{0, 1, 0, 1, 0}));
  EXPECT_EQ(duplex_groups(half(2, GroupAssignment::kRotating), 1, 1, 5),
            (std::vector<int>{1, 0, 1, 0, 1}));
  EXPECT_EQ(duplex_groups(half(3, GroupAssignment::kRotating), 1, 4, 4),
            (std::vector<int>{1, 2, 0, 1}));
}

TEST(DuplexGroups, RandomGroupsAreBalancedDeterministicAndVaryByRound) {
  const int n = 23;
  int changed = 0;
  std::vector<int> before;
  for (int k = 0; k < 50; ++k) {
    const std::vector<int> groups = duplex_groups(half(4), 9, k, n);
    ASSERT_EQ(groups.size(), static_cast<std::size_t>(n));
    for (int g = 0; g < 4; ++g) {
      const auto size = std::count(groups.begin(), groups.end(), g);
      EXPECT_TRUE(size == 5 || size == 6) << "round " << k << " group " << g << ": " << size;
    }
    EXPECT_EQ(groups, duplex_groups(half(4), 9, k, n)) << "a function of (seed, round)";
    changed += groups != before;
    before = groups;
  }
  EXPECT_GE(changed, 45);
  EXPECT_NE(duplex_groups(half(4), 9, 3, n), duplex_groups(half(4), 10, 3, n));
}

TEST(DuplexGroups, EveryAgentIsInEveryGroupAboutEquallyOften) {
  const int n = 6, rounds = 3000;
  std::vector<std::vector<int>> count(n, std::vector<int>(3, 0));
  for (int k = 0; k < rounds; ++k) {
    const std::vector<int> groups = duplex_groups(half(3), 2, k, n);
    for (int i = 0; i < n; ++i) ++count[i][groups[i]];
  }
  for (int i = 0; i < n; ++i) {
    for (int g = 0; g < 3; ++g) EXPECT_NEAR(count[i][g] / double(rounds), 1.0 / 3.0, 0.03);
  }
}

/// Three agents, every link present; agents 0 and 2 in group 0, agent 1 in group 1.
ChannelRealisation hand_round(double w) {
  ChannelRealisation r;
  Matrix xi(3, 3);
  xi << 0.9, 0.5, 0.25,  //
      0.4, 0.7, 0.2,     //
      0.1, 0.8, 0.6;
  r.set_all_slots(xi);
  r.transmitted.assign(3, 1);
  r.groups = {0, 1, 0};
  r.self_weight = w;
  return r;
}

/// The three agents' broadcasts (the paper's code).
std::vector<SlotVector> hand_amplitudes() {
  return {SlotVector(1, 2, 1), SlotVector(-4, 8, 1), SlotVector(10, 0, 1)};
}

TEST(HalfDuplex, AReceiverHearsOnlyOtherGroupsAndAddsItselfLocally) {
  const ChannelRealisation r = hand_round(0.5);
  const std::vector<SlotVector> a = hand_amplitudes();
  std::vector<Aggregate> out;
  superpose(r, a, r.transmitted, out);

  // Receiver 0 (group 0) hears 1 (xi 0.5), not 2 (same group), not itself over the air.
  EXPECT_EQ(out[0].nu, SlotVector(0.5 * -4 + 0.5 * 1, 0.5 * 8 + 0.5 * 2, 0.5 + 0.5));
  // Receiver 1 (group 1) hears 0 and 2.
  EXPECT_EQ(out[1].nu,
            SlotVector(0.4 * 1 + 0.2 * 10 + 0.5 * -4, 0.4 * 2 + 0.5 * 8, 0.4 + 0.2 + 0.5));
  // Receiver 2 (group 0) hears 1 only.
  EXPECT_EQ(out[2].nu, SlotVector(0.8 * -4 + 0.5 * 10, 0.8 * 8, 0.8 + 0.5));
  EXPECT_EQ(out[0].contributors, 2);
  EXPECT_EQ(out[1].contributors, 3);
  EXPECT_DOUBLE_EQ(out[1].zeta.x(), (0.4 + 2.0 - 2.0) / 1.1);

  // H_k: h_ij = xi_ij / (w + sum heard), h_ii = w / (...).
  const Matrix h = realised_weights(r, r.transmitted);
  Matrix expected(3, 3);
  expected << 0.5 / 1.0, 0.5 / 1.0, 0.0,  //
      0.4 / 1.1, 0.5 / 1.1, 0.2 / 1.1,    //
      0.0, 0.8 / 1.3, 0.5 / 1.3;
  EXPECT_LE((h - expected).lpNorm<Eigen::Infinity>(), 1e-15);
  EXPECT_TRUE(is_row_stochastic(h, 1e-12));
  for (int i = 0; i < 3; ++i) {
    Vec2 combination = Vec2::Zero();
    for (int j = 0; j < 3; ++j) combination += h(i, j) * a[j].head<2>();
    EXPECT_LE((combination - out[i].zeta).lpNorm<Eigen::Infinity>(), 1e-14) << i;
  }
  // Links j -> i that carried something: 1->0, 0->1, 2->1, 1->2.
  EXPECT_EQ(delivered_links(r, r.transmitted), 4);
  EXPECT_LE(hull_excess(r, a, r.transmitted, out), 1e-14);
}

TEST(HalfDuplex, AnAbsentReceiverAddsNothingOfItsOwnAndAReceiverAloneRestsOnItself) {
  ChannelRealisation r = hand_round(2.0);
  std::vector<char> sent = {1, 0, 1};  // agent 1 missed the round
  const std::vector<SlotVector> a = hand_amplitudes();
  std::vector<Aggregate> out;
  superpose(r, a, sent, out);
  // Receivers 0 and 2 heard nobody of the other group: their own value, exactly.
  EXPECT_TRUE(out[0].valid);
  EXPECT_EQ(out[0].zeta, Vec2(1, 2));
  EXPECT_EQ(out[2].zeta, Vec2(10, 0));
  EXPECT_EQ(out[0].contributors, 1);
  // Receiver 1 hears 0 and 2 but has no broadcast of its own to add.
  EXPECT_EQ(out[1].nu(kNormalizationSlot), 0.4 + 0.2);
  const Matrix h = realised_weights(r, sent);
  EXPECT_EQ(h(1, 1), 0.0);
  EXPECT_EQ(h(0, 0), 1.0);
}

TEST(HalfDuplex, NodeToNodeDecodesTheSameLinksAndTheLocalValue) {
  const ChannelRealisation r = hand_round(0.75);
  const std::vector<SlotVector> a = hand_amplitudes();
  std::vector<Aggregate> ota;
  superpose(r, a, r.transmitted, ota);
  for (int i = 0; i < 3; ++i) {
    const Aggregate decoded = combine_decoded(decode_links(r, a, r.transmitted, i));
    EXPECT_LE((decoded.zeta - ota[i].zeta).lpNorm<Eigen::Infinity>(), 1e-14) << i;
    EXPECT_EQ(decoded.contributors, ota[i].contributors);
  }
}

TEST(HalfDuplex, TheModelDrawsTheRoundsGroupsAndH_kStaysRowStochastic) {
  ChannelSpec spec;
  spec.duplex = half(2, GroupAssignment::kRandom, 0.3);
  const int n = 8;
  const auto model = make_channel_model(spec, n, 4);
  for (int k = 0; k < 50; ++k) {
    ChannelRealisation r;
    model->realise(k, std::vector<Vec2>(n, Vec2::Zero()), r);
    EXPECT_EQ(r.groups, duplex_groups(spec.duplex, 4, k, n));
    EXPECT_EQ(r.self_weight, 0.3);
    const Matrix h = realised_weights(r, r.transmitted);
    EXPECT_TRUE(is_row_stochastic(h, 1e-12)) << "round " << k;
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        if (i != j && r.groups[i] == r.groups[j]) {
          EXPECT_EQ(h(i, j), 0.0) << "same group";
        }
      }
      EXPECT_GT(h(i, i), 0.0);
    }
  }
}

TEST(HalfDuplex, NoiseIsDrawnOnceForEverySubRoundAReceiverListensIn) {
  // Variance per slot: (G - 1) sigma^2, sigma = P 10^(-snr/10) with a radio.
  for (const int groups : {2, 4}) {
    ChannelSpec spec;
    spec.duplex = half(groups);
    spec.radio = RadioSpec();
    spec.radio->power = 2.0;
    spec.impairments.noise = true;
    spec.impairments.snr_db = 10.0;
    const int n = 8, rounds = 3000;
    const auto model = make_channel_model(spec, n, 17);
    double sum2 = 0.0;
    for (int k = 0; k < rounds; ++k) {
      ChannelRealisation r;
      model->realise(k, std::vector<Vec2>(n, Vec2::Zero()), r);
      sum2 += r.noise.squaredNorm();
    }
    const double sigma = 2.0 * 0.1;
    const double expected = (groups - 1) * sigma * sigma;
    EXPECT_NEAR(sum2 / (rounds * n * kSlots) / expected, 1.0, 0.04) << "G = " << groups;
  }
}

TEST(HalfDuplex, UnderTwoGroupsTheNoiseIsTheFullDuplexDrawScaled) {
  // G = 2: one sub-round listened to, the same normals as full duplex; only sigma differs.
  ChannelSpec full;
  full.impairments.noise = true;
  full.impairments.snr_db = 20.0;
  ChannelSpec two = full;
  two.duplex = half(2);
  two.radio = RadioSpec();
  two.radio->power = 5.0;
  ChannelRealisation a, b;
  make_channel_model(full, 6, 3)->realise(7, std::vector<Vec2>(6, Vec2::Zero()), a);
  make_channel_model(two, 6, 3)->realise(7, std::vector<Vec2>(6, Vec2::Zero()), b);
  const double ratio = Modulation(two.radio).noise_sigma(20.0) / Modulation().noise_sigma(20.0);
  EXPECT_LE((b.noise - ratio * a.noise).lpNorm<Eigen::Infinity>(), 1e-15);
}

}  // namespace
}  // namespace otaform::core
