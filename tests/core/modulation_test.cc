#include "core/modulation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/channel_model.h"
#include "core/random_stream.h"
#include "core/wmac.h"

namespace otaform::core {
namespace {

RadioSpec radio(double power, Vec2 lo, Vec2 hi) {
  RadioSpec r;
  r.power = power;
  r.lo = lo;
  r.hi = hi;
  return r;
}

TEST(Modulation, ThePapersCodeSendsTheShiftedPositionAndOne) {
  const Modulation paper;
  int clipped = -1;
  EXPECT_EQ(paper.encode(Vec2(-3.5, 120.0), &clipped), SlotVector(-3.5, 120.0, 1.0));
  EXPECT_EQ(clipped, 0) << "nothing is clipped without a budget";
  EXPECT_EQ(paper.value(SlotVector(-3.5, 120.0, 1.0)), Vec2(-3.5, 120.0));
  EXPECT_EQ(paper.zeta(SlotVector(3.0, -6.0, 1.5)), Vec2(2.0, -4.0));
  EXPECT_EQ(paper.normalization(), 1.0);
  EXPECT_FALSE(paper.powered());
}

TEST(Modulation, PowersMapTheRangeOntoTheBudget) {
  // P = 4 over x in [-10, 30], y in [0, 5]: q = 4 (p - lo) / (hi - lo).
  const Modulation m(radio(4.0, Vec2(-10, 0), Vec2(30, 5)));
  int clipped = -1;
  const SlotVector q = m.encode(Vec2(0.0, 1.25), &clipped);
  EXPECT_DOUBLE_EQ(q(0), 4.0 * 10.0 / 40.0);  // 1
  EXPECT_DOUBLE_EQ(q(1), 4.0 * 1.25 / 5.0);   // 1
  EXPECT_EQ(q(kNormalizationSlot), 4.0) << "the normalization slot carries P";
  EXPECT_EQ(clipped, 0);
  EXPECT_EQ(m.encode(Vec2(-10, 0)), SlotVector(0.0, 0.0, 4.0)) << "lo is zero power";
  EXPECT_EQ(m.encode(Vec2(30, 5)), SlotVector(4.0, 4.0, 4.0)) << "hi is the whole budget";
  EXPECT_EQ(m.normalization(), 4.0);
  EXPECT_TRUE(m.powered());
}

TEST(Modulation, ValuesOutsideTheRangeAreClippedAndCounted) {
  const Modulation m(radio(2.0, Vec2(-1, -1), Vec2(1, 1)));
  int clipped = -1;
  EXPECT_EQ(m.encode(Vec2(5.0, 0.0), &clipped), SlotVector(2.0, 1.0, 2.0));
  EXPECT_EQ(clipped, 1);
  EXPECT_EQ(m.encode(Vec2(-7.0, 1e9), &clipped), SlotVector(0.0, 2.0, 2.0));
  EXPECT_EQ(clipped, 2);
  EXPECT_EQ(m.clipped_components(Vec2(0.999, -0.999)), 0);
  EXPECT_EQ(m.clipped_components(Vec2(1.0, -1.0)), 0) << "the range's ends are in it";
  EXPECT_EQ(m.clipped_components(Vec2(1.0 + 1e-12, 0.0)), 1);
  // Clipping is of the power: a value an ulp beyond hi maps to exactly P and is sent unclipped.
  EXPECT_EQ(m.clipped_components(Vec2(std::nextafter(1.0, 2.0), 0.0)), 0);
  // What a clipped transmission carries: the nearest point of the range.
  EXPECT_EQ(m.value(m.encode(Vec2(5.0, -0.5))), Vec2(1.0, -0.5));
}

TEST(Modulation, InversionRecoversTheShiftedPositionOfOneTransmitter) {
  const Modulation m(radio(0.7, Vec2(-50, -20), Vec2(50, 80)));
  for (const Vec2& p : {Vec2(0, 0), Vec2(-49.9, 79.9), Vec2(12.345, -19.5), Vec2(3e-7, 1.0)}) {
    const SlotVector q = m.encode(p);
    for (const double xi : {1.0, 0.31, 1e-4}) {
      const SlotVector nu = xi * q;  // one transmitter heard through xi: nu' = xi P
      EXPECT_NEAR((m.zeta(nu) - p).lpNorm<Eigen::Infinity>(), 0.0, 1e-12 * 100.0)
          << p.transpose() << " xi " << xi;
    }
  }
}

TEST(Modulation, NoiseIsMeasuredAgainstTheBudgetWithARadio) {
  EXPECT_DOUBLE_EQ(Modulation().noise_sigma(20.0), 0.1) << "10^(-20/20): a unit amplitude";
  EXPECT_DOUBLE_EQ(Modulation(radio(3.0, Vec2(0, 0), Vec2(1, 1))).noise_sigma(20.0), 3.0 * 0.01)
      << "P 10^(-20/10): the noise of the power estimate against P";
  EXPECT_DOUBLE_EQ(Modulation(radio(1.0, Vec2(0, 0), Vec2(1, 1))).noise_sigma(0.0), 1.0);
}

TEST(Modulation, SpanAndRoundOffScaleComeFromTheRange) {
  const Modulation m(radio(1.0, Vec2(-300, 2), Vec2(100, 9)));
  EXPECT_EQ(m.span(0), 400.0);
  EXPECT_EQ(m.span(1), 7.0);
  EXPECT_EQ(m.round_off_scale(), 300.0);
  EXPECT_EQ(Modulation().span(1), 1.0);
  EXPECT_EQ(Modulation().round_off_scale(), 0.0);
}

/// Without noise, drift or clipping the power-modulated round is the paper's round up to
/// round-off: lo + (hi - lo) sum_j xi_ij q_j / (P sum_j xi_ij) = sum_j h_ij p~_j.
TEST(Modulation, WithoutNoiseOrClippingTheRadioGivesThePapersZeta) {
  const int n = 12;
  ChannelSpec spec;
  spec.topology.edge_probability = 0.4;
  const auto model = make_channel_model(spec, n, 5);
  const Modulation m(radio(2.0, Vec2(-40, -25), Vec2(60, 30)));
  double worst = 0.0;
  for (int k = 0; k < 200; ++k) {
    std::vector<SlotVector> plain, powers;
    RandomStream rng(9, StreamPurpose::kTest, static_cast<std::uint64_t>(k));
    for (int j = 0; j < n; ++j) {
      const Vec2 p(rng.uniform(-39.0, 59.0), rng.uniform(-24.0, 29.0));
      plain.push_back(Modulation().encode(p));
      powers.push_back(m.encode(p));
    }
    ChannelRealisation r;
    model->realise(k, std::vector<Vec2>(n, Vec2::Zero()), r);
    std::vector<Aggregate> a, b;
    superpose(r, plain, r.transmitted, a);
    superpose(r, powers, r.transmitted, m, b);
    for (int i = 0; i < n; ++i) {
      ASSERT_EQ(a[i].valid, b[i].valid);
      EXPECT_EQ(b[i].nu(kNormalizationSlot), 2.0 * a[i].nu(kNormalizationSlot))
          << "nu' = P sum_j xi_ij";
      worst = std::max(worst, (a[i].zeta - b[i].zeta).lpNorm<Eigen::Infinity>());
    }
  }
  EXPECT_LE(worst, 1e-12);
}

}  // namespace
}  // namespace otaform::core
