#include "core/wmac.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "core/random_stream.h"
#include "core/stochastic.h"

namespace otaform::core {
namespace {

constexpr int kExampleAgents = 5;

/// A directed graph with self-loops (receiver i hears transmitter j where A(i, j) = 1) and
/// coefficients drawn in (0, 1].
Matrix example_coefficients() {
  Matrix links(kExampleAgents, kExampleAgents);
  links << 1, 1, 0, 0, 1,  //
      0, 1, 1, 0, 0,       //
      1, 0, 1, 1, 0,       //
      0, 1, 1, 1, 1,       //
      1, 0, 0, 1, 1;
  RandomStream rng(7, StreamPurpose::kTest);
  for (int i = 0; i < kExampleAgents; ++i) {
    for (int j = 0; j < kExampleAgents; ++j) links(i, j) *= rng.uniform_open_closed(0.0, 1.0);
  }
  return links;
}

std::vector<Vec2> example_shifted_positions() {
  RandomStream rng(8, StreamPurpose::kTest);
  std::vector<Vec2> p;
  p.reserve(kExampleAgents);
  for (int j = 0; j < kExampleAgents; ++j)
    p.emplace_back(rng.uniform(-5.0, 5.0), rng.uniform(-5.0, 5.0));
  return p;
}

std::vector<SlotVector> broadcasts(const std::vector<Vec2>& shifted) {
  std::vector<SlotVector> out;
  out.reserve(shifted.size());
  for (const Vec2& p : shifted) out.emplace_back(p.x(), p.y(), 1.0);
  return out;
}

/// H p~ row by row.
Vec2 weighted_sum(const Matrix& h, int i, const std::vector<Vec2>& p) {
  Vec2 sum = Vec2::Zero();
  for (int j = 0; j < static_cast<int>(p.size()); ++j) sum += h(i, j) * p[static_cast<size_t>(j)];
  return sum;
}

class Wmac : public ::testing::Test {
 protected:
  Wmac() : shifted_(example_shifted_positions()), amplitudes_(broadcasts(shifted_)) {
    channel_.set_all_slots(example_coefficients());
  }

  ChannelRealisation channel_;
  std::vector<Vec2> shifted_;
  std::vector<SlotVector> amplitudes_;
  std::vector<char> all_sent_ = std::vector<char>(kExampleAgents, 1);
};

TEST_F(Wmac, SetAllSlotsPutsSameCoefficientsInEverySlot) {
  for (int s = 0; s < kSlots; ++s) EXPECT_EQ(Matrix(channel_.xi[s]), example_coefficients());
  EXPECT_EQ(channel_.size(), kExampleAgents);
}

TEST_F(Wmac, RealisedWeightRowsSumToOne) {
  const Matrix h = realised_weights(channel_, all_sent_);

  for (int i = 0; i < kExampleAgents; ++i) {
    double sum = 0.0;
    for (int j = 0; j < kExampleAgents; ++j) sum += h(i, j);
    EXPECT_NEAR(sum, 1.0, 1e-15) << "row " << i;
  }
  EXPECT_TRUE(is_row_stochastic(h));
}

TEST_F(Wmac, RealisedWeightsAreCoefficientsOverTheirRowSum) {
  const Matrix xi = example_coefficients();

  const Matrix h = realised_weights(channel_, all_sent_);

  for (int i = 0; i < kExampleAgents; ++i) {
    const double row = xi.row(i).sum();
    for (int j = 0; j < kExampleAgents; ++j) EXPECT_NEAR(h(i, j), xi(i, j) / row, 1e-15);
  }
}

TEST_F(Wmac, NormalizationSlotReceivesSumOfCoefficients) {
  std::vector<Aggregate> out;

  superpose(channel_, amplitudes_, all_sent_, out);

  const Matrix xi = example_coefficients();
  ASSERT_EQ(out.size(), static_cast<size_t>(kExampleAgents));
  for (int i = 0; i < kExampleAgents; ++i)
    EXPECT_NEAR(out[i].normalization(), xi.row(i).sum(), 1e-15);
}

TEST_F(Wmac, ZetaEqualsRealisedWeightsTimesBroadcasts) {
  std::vector<Aggregate> out;

  superpose(channel_, amplitudes_, all_sent_, out);

  const Matrix h = realised_weights(channel_, all_sent_);
  for (int i = 0; i < kExampleAgents; ++i) {
    EXPECT_TRUE(out[i].valid);
    EXPECT_LT((out[i].zeta - weighted_sum(h, i, shifted_)).norm(), 1e-12) << "receiver " << i;
  }
}

TEST_F(Wmac, ContributorsCountIncomingLinksIncludingSelf) {
  std::vector<Aggregate> out;

  superpose(channel_, amplitudes_, all_sent_, out);

  const int expected[kExampleAgents] = {3, 2, 3, 4, 3};  // nonzeros per row of the example graph
  for (int i = 0; i < kExampleAgents; ++i)
    EXPECT_EQ(out[i].contributors, expected[i]) << "receiver " << i;
}

TEST_F(Wmac, MissingTransmitterDropsOutOfEverySumAndOfH) {
  std::vector<char> sent = all_sent_;
  sent[3] = 0;
  amplitudes_[3] << 1e9, -1e9, 1.0;  // whatever it would have sent must not matter
  ChannelRealisation without = channel_;
  Matrix xi = example_coefficients();
  xi.col(3).setZero();
  without.set_all_slots(xi);
  std::vector<Aggregate> out;
  std::vector<Aggregate> reference;

  superpose(channel_, amplitudes_, sent, out);
  superpose(without, amplitudes_, all_sent_, reference);
  const Matrix h = realised_weights(channel_, sent);

  EXPECT_TRUE(h.col(3).isZero(0.0));
  EXPECT_TRUE(is_row_stochastic(h));
  EXPECT_EQ(h, Matrix(realised_weights(without, all_sent_)));
  const int expected[kExampleAgents] = {3, 2, 2, 3, 2};
  for (int i = 0; i < kExampleAgents; ++i) {
    EXPECT_EQ(out[i].contributors, expected[i]) << "receiver " << i;
    EXPECT_EQ(out[i].nu, reference[i].nu) << "receiver " << i;
    EXPECT_NEAR(out[i].normalization(), xi.row(i).sum(), 1e-15);
    EXPECT_LT((out[i].zeta - weighted_sum(h, i, shifted_)).norm(), 1e-12) << "receiver " << i;
  }
}

TEST_F(Wmac, ReceiverHearingNobodyIsInvalidWithZeroWeights) {
  std::vector<char> sent = all_sent_;
  sent[1] = 0;
  sent[2] = 0;  // receiver 1 hears only 1 and 2
  std::vector<Aggregate> out;

  superpose(channel_, amplitudes_, sent, out);
  const Matrix h = realised_weights(channel_, sent);

  EXPECT_FALSE(out[1].valid);
  EXPECT_EQ(out[1].contributors, 0);
  EXPECT_EQ(out[1].normalization(), 0.0);
  EXPECT_TRUE(h.row(1).isZero(0.0));
  EXPECT_TRUE(out[0].valid);
}

TEST_F(Wmac, CombineDecodedEqualsSuperposeBitForBit) {
  std::vector<Aggregate> ota;
  superpose(channel_, amplitudes_, all_sent_, ota);
  const Matrix xi = example_coefficients();
  for (int i = 0; i < kExampleAgents; ++i) {
    std::vector<DecodedLink> links;
    for (int j = kExampleAgents - 1; j >= 0; --j) {  // arrival order must not matter
      if (xi(i, j) > 0.0) links.push_back(DecodedLink{j, amplitudes_[j], xi(i, j)});
    }
    std::rotate(links.begin(), links.begin() + 1, links.end());

    const Aggregate n2n = combine_decoded(links);

    EXPECT_EQ(n2n.zeta.x(), ota[i].zeta.x()) << "receiver " << i;
    EXPECT_EQ(n2n.zeta.y(), ota[i].zeta.y()) << "receiver " << i;
    for (int s = 0; s < kSlots; ++s) EXPECT_EQ(n2n.nu(s), ota[i].nu(s));
    EXPECT_EQ(n2n.contributors, ota[i].contributors);
    EXPECT_EQ(n2n.valid, ota[i].valid);
  }
}

TEST_F(Wmac, DecodedLinksAreIncomingLinksOfTransmittersThatSent) {
  std::vector<char> sent = all_sent_;
  sent[4] = 0;
  const Matrix xi = example_coefficients();

  const std::vector<DecodedLink> links = decode_links(channel_, amplitudes_, sent, 3);

  // Receiver 3 hears 1, 2, 3 and 4; 4 did not send.
  ASSERT_EQ(links.size(), 3u);
  const int expected[] = {1, 2, 3};
  for (std::size_t m = 0; m < links.size(); ++m) {
    const int j = expected[m];
    EXPECT_EQ(links[m].transmitter, j);
    EXPECT_EQ(links[m].weight, xi(3, j));
    EXPECT_EQ(links[m].amplitude, amplitudes_[j]);
  }
}

TEST_F(Wmac, CombiningDecodedLinksEqualsSuperposeBitForBit) {
  std::vector<char> sent = all_sent_;
  sent[0] = 0;
  std::vector<Aggregate> ota;
  superpose(channel_, amplitudes_, sent, ota);
  for (int i = 0; i < kExampleAgents; ++i) {
    const Aggregate n2n = combine_decoded(decode_links(channel_, amplitudes_, sent, i));

    EXPECT_EQ(n2n.zeta.x(), ota[i].zeta.x()) << "receiver " << i;
    EXPECT_EQ(n2n.zeta.y(), ota[i].zeta.y()) << "receiver " << i;
    EXPECT_EQ(n2n.nu, ota[i].nu) << "receiver " << i;
    EXPECT_EQ(n2n.contributors, ota[i].contributors) << "receiver " << i;
  }
}

TEST_F(Wmac, ReceiverNoiseShiftsNuAndZeta) {
  const double noise_x = 0.25;
  channel_.noise = Matrix::Zero(kExampleAgents, kSlots);
  channel_.noise(2, 0) = noise_x;
  std::vector<Aggregate> out;

  superpose(channel_, amplitudes_, all_sent_, out);

  const Matrix h = realised_weights(channel_, all_sent_);
  const Vec2 hp = weighted_sum(h, 2, shifted_);
  EXPECT_NEAR(out[2].zeta.x() - hp.x(), noise_x / out[2].normalization(), 1e-12);
  EXPECT_NEAR(out[2].zeta.y(), hp.y(), 1e-12);
  EXPECT_LT((out[0].zeta - weighted_sum(h, 0, shifted_)).norm(), 1e-12);
}

TEST_F(Wmac, NoiseInNormalizationSlotRescalesZeta) {
  channel_.noise = Matrix::Zero(kExampleAgents, kSlots);
  channel_.noise(4, kNormalizationSlot) = 0.5;
  const double clean = example_coefficients().row(4).sum();
  std::vector<Aggregate> out;

  superpose(channel_, amplitudes_, all_sent_, out);

  const Vec2 hp = weighted_sum(realised_weights(channel_, all_sent_), 4, shifted_);
  EXPECT_NEAR(out[4].normalization(), clean + 0.5, 1e-15);
  EXPECT_LT((out[4].zeta - hp * clean / (clean + 0.5)).norm(), 1e-12);
}

TEST(WmacDrift, SlotDriftPushesZetaOutOfConvexHull) {
  // Complete graph, all p~_x in [2.5, 2.7]; the x-slot coefficients drift up 50% after the
  // normalization slot was sent, so zeta_x = 1.5 (H p~)_x >= 3.75 > max p~_x.
  ChannelRealisation channel;
  Matrix xi(3, 3);
  xi << 1.0, 0.5, 0.2,  //
      0.3, 0.9, 0.6,    //
      0.4, 0.4, 0.8;
  channel.set_all_slots(xi);
  channel.xi[0] = sparse_of(1.5 * xi);
  const std::vector<Vec2> shifted = {Vec2(2.5, 0.0), Vec2(2.6, 1.0), Vec2(2.7, -1.0)};
  std::vector<Aggregate> out;

  superpose(channel, broadcasts(shifted), std::vector<char>(3, 1), out);

  const Matrix h = realised_weights(channel, std::vector<char>(3, 1));
  for (int i = 0; i < 3; ++i) {
    const Vec2 hp = weighted_sum(h, i, shifted);
    EXPECT_NEAR(out[i].zeta.x(), 1.5 * hp.x(), 1e-12);
    EXPECT_GT(out[i].zeta.x(), 2.7) << "receiver " << i;
    EXPECT_NEAR(out[i].zeta.y(), hp.y(), 1e-12);  // the y slot did not drift
  }
}

}  // namespace
}  // namespace otaform::core

namespace otaform::core {
namespace {

/// Two agents at (0, 0) and (2, 0), both hearing each other with unit coefficients.
struct TwoAgents {
  ChannelRealisation channel;
  std::vector<SlotVector> amplitudes = {SlotVector(0, 0, 1), SlotVector(2, 0, 1)};
  std::vector<char> sent = {1, 1};
  TwoAgents() { channel.set_all_slots(Matrix::Ones(2, 2)); }
  double excess() {
    std::vector<Aggregate> out;
    superpose(channel, amplitudes, sent, out);
    return hull_excess(channel, amplitudes, sent, out);
  }
};

TEST(HullExcess, IsZeroForAConvexCombination) {
  TwoAgents two;
  EXPECT_EQ(two.excess(), 0.0);  // zeta = (1, 0) for both: on the segment
}

TEST(HullExcess, IsTheDistanceOfZetaFromTheHullWhenTheSlotsDisagree) {
  TwoAgents two;
  // Receiver 0's x slot hears transmitter 1 three times stronger than its normalization slot:
  // nu_x = 3 * 2 = 6, nu' = 2, zeta_x = 3, one unit beyond the segment [0, 2].
  two.channel.xi[0].coeffRef(0, 1) = 3.0;
  EXPECT_DOUBLE_EQ(two.excess(), 1.0);
}

TEST(HullExcess, CountsOnlyWhatTheReceiverHeard) {
  TwoAgents two;
  two.channel.xi[0].coeffRef(0, 1) = 3.0;
  two.sent = {1, 0};  // transmitter 1 silent: receiver 0 hears itself, zeta = (0, 0)
  EXPECT_EQ(two.excess(), 0.0);
  two.sent = {0, 0};  // nobody sent: no valid aggregate, nothing to measure
  EXPECT_EQ(two.excess(), 0.0);
}

TEST(HullExcess, LeavesOutAReceiverThatHeardOnlyNoise) {
  // Nobody sent, but receiver noise makes nu' positive: a valid aggregate with no hull (a
  // deadline round whose every broadcast was late). It must not make the excess infinite.
  TwoAgents two;
  two.sent = {0, 0};
  two.channel.noise = Matrix::Constant(2, kSlots, 0.25);
  std::vector<Aggregate> out;
  superpose(two.channel, two.amplitudes, two.sent, out);
  ASSERT_TRUE(out[0].valid);
  EXPECT_EQ(out[0].contributors, 0);
  EXPECT_EQ(hull_excess(two.channel, two.amplitudes, two.sent, out), 0.0);
}

}  // namespace
}  // namespace otaform::core
