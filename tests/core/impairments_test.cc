#include "core/impairments.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/channel_model.h"
#include "core/random_stream.h"
#include "test_constants.h"

namespace otaform::core {
namespace {

using testing::kN;

/// Paper channel (Erdos-Renyi p = 0.2, xi ~ U(0, 1]) with the given impairments.
ChannelSpec impaired(const ImpairmentSpec& impairments) {
  ChannelSpec spec;
  spec.impairments = impairments;
  return spec;
}

/// Broadcasts [p~_x, p~_y, 1] of kN agents spread over the plane, fixed per round.
std::vector<SlotVector> broadcasts(int round) {
  std::vector<SlotVector> out;
  for (int j = 0; j < kN; ++j) {
    RandomStream rng(3, StreamPurpose::kTest, static_cast<std::uint64_t>(round),
                     static_cast<std::uint64_t>(j));
    out.emplace_back(rng.uniform(-5.0, 5.0), rng.uniform(-5.0, 5.0), 1.0);
  }
  return out;
}

/// Largest distance of any valid zeta_i from the hull of what reached receiver i, over rounds.
double worst_hull_excess(const ChannelSpec& spec, int rounds) {
  const SettingChannel channel(spec, kN, 17);
  const std::vector<Vec2> positions(kN, Vec2::Zero());
  double worst = 0.0;
  for (int k = 0; k < rounds; ++k) {
    ChannelRealisation r;
    channel.realise(k, positions, r);
    const auto amplitudes = broadcasts(k);
    std::vector<Aggregate> out;
    superpose(r, amplitudes, r.transmitted, out);
    worst = std::max(worst, hull_excess(r, amplitudes, r.transmitted, out));
  }
  return worst;
}

TEST(Impairments, WithTheTdmaAssumptionKeptZetaNeverLeavesTheConvexHull) {
  // Dropout and outages remove whole transmitters or links, the rest stays a convex combination.
  ImpairmentSpec kept;
  kept.dropout = 0.3;
  kept.outages = {0.1, 0.5};
  EXPECT_LE(worst_hull_excess(impaired({}), 500), 1e-12);
  EXPECT_LE(worst_hull_excess(impaired(kept), 500), 1e-12);
}

TEST(Impairments, SlotDriftTakesZetaOutOfTheConvexHull) {
  ImpairmentSpec drift;
  drift.slot_drift = 0.3;
  EXPECT_GT(worst_hull_excess(impaired(drift), 500), 0.1);
}

TEST(Impairments, ReceiverNoiseTakesZetaOutOfTheConvexHull) {
  ImpairmentSpec noise;
  noise.noise = true;
  noise.snr_db = 10.0;
  EXPECT_GT(worst_hull_excess(impaired(noise), 500), 0.1);
}

TEST(Impairments, NoiseVarianceIsSetBySnrOnEverySlot) {
  for (double snr_db : {0.0, 10.0, 20.0}) {
    ImpairmentSpec noise;
    noise.noise = true;
    noise.snr_db = snr_db;
    const SettingChannel channel(impaired(noise), kN, 23);
    const std::vector<Vec2> positions(kN, Vec2::Zero());
    const int rounds = 4000;
    std::vector<double> sum2(kSlots, 0.0);
    std::vector<double> sum(kSlots, 0.0);
    for (int k = 0; k < rounds; ++k) {
      ChannelRealisation r;
      channel.realise(k, positions, r);
      ASSERT_EQ(r.noise.rows(), kN);
      ASSERT_EQ(r.noise.cols(), kSlots);
      for (int s = 0; s < kSlots; ++s) {
        sum[s] += r.noise.col(s).sum();
        sum2[s] += r.noise.col(s).squaredNorm();
      }
    }
    const double expected = std::pow(10.0, -snr_db / 10.0);
    for (int s = 0; s < kSlots; ++s) {
      const double samples = rounds * kN;
      // Relative s.e. of a variance estimate: sqrt(2 / 24000) ~ 0.9 %.
      EXPECT_NEAR(sum2[s] / samples / expected, 1.0, 0.04) << "SNR " << snr_db << " slot " << s;
      EXPECT_NEAR(sum[s] / samples, 0.0, 4.0 * std::sqrt(expected / samples));
    }
  }
}

TEST(Impairments, DropoutSilencesTransmittersAtItsRate) {
  ImpairmentSpec drop;
  drop.dropout = 0.25;
  const SettingChannel channel(impaired(drop), kN, 29);
  const std::vector<Vec2> positions(kN, Vec2::Zero());
  int silent = 0;
  const int rounds = 5000;
  for (int k = 0; k < rounds; ++k) {
    ChannelRealisation r;
    channel.realise(k, positions, r);
    ASSERT_EQ(r.transmitted.size(), static_cast<std::size_t>(kN));
    for (char sent : r.transmitted) silent += !sent;
  }
  EXPECT_NEAR(static_cast<double>(silent) / (rounds * kN), 0.25, 0.01);  // s.e. 0.0025
}

TEST(Impairments, WithoutImpairmentsEveryoneTransmitsAndSlotsAgree) {
  const SettingChannel channel(impaired({}), kN, 31);
  ChannelRealisation r;
  channel.realise(3, std::vector<Vec2>(kN, Vec2::Zero()), r);
  EXPECT_EQ(r.transmitted, std::vector<char>(kN, 1));
  for (int s = 0; s < kSlots; ++s) EXPECT_EQ(Matrix(r.xi[s]), Matrix(r.links()));
  EXPECT_EQ(r.noise.size(), 0);
}

TEST(Impairments, SlotDriftKeepsTheNormalizationSlotAndStaysWithinItsSpread) {
  ImpairmentSpec drift;
  drift.slot_drift = 0.2;
  ChannelSpec spec = impaired(drift);
  ChannelSpec plain = impaired({});
  const SettingChannel drifting(spec, kN, 37);
  const SettingChannel reference(plain, kN, 37);
  const std::vector<Vec2> positions(kN, Vec2::Zero());
  for (int k = 0; k < 100; ++k) {
    ChannelRealisation r;
    ChannelRealisation base;
    drifting.realise(k, positions, r);
    reference.realise(k, positions, base);
    EXPECT_EQ(Matrix(r.links()), Matrix(base.links()));
    for (int s = 0; s < kNormalizationSlot; ++s) {
      EXPECT_NE(Matrix(r.xi[s]), Matrix(r.links()));
      for (int i = 0; i < kN; ++i) {
        for (int j = 0; j < kN; ++j) {
          const double xi = base.links().coeff(i, j);
          EXPECT_EQ(r.xi[s].coeff(i, j) == 0.0, xi == 0.0);
          if (xi == 0.0) continue;
          EXPECT_LE(r.xi[s].coeff(i, j), 1.0);
          EXPECT_LE(std::abs(r.xi[s].coeff(i, j) / xi - 1.0), 0.2 + 1e-12);
        }
      }
    }
  }
}

}  // namespace
}  // namespace otaform::core
