#include "core/fading.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/channel_model.h"
#include "core/random_stream.h"

namespace otaform::core {
namespace {

constexpr int kDraws = 200000;

/// Sample mean and variance of the power gain of K-factor k over kDraws independent streams.
std::pair<double, double> power_moments(double k) {
  double sum = 0.0;
  double sum2 = 0.0;
  for (int d = 0; d < kDraws; ++d) {
    RandomStream rng(11, StreamPurpose::kTest, static_cast<std::uint64_t>(d));
    const double g = rician_power_gain(k, rng);
    sum += g;
    sum2 += g * g;
  }
  const double mean = sum / kDraws;
  return {mean, sum2 / kDraws - mean * mean};
}

TEST(Fading, RayleighPowerGainHasUnitMeanPowerAndAnExponentialTail) {
  int above_two = 0;
  for (int d = 0; d < kDraws; ++d) {
    RandomStream rng(12, StreamPurpose::kTest, static_cast<std::uint64_t>(d));
    above_two += rician_power_gain(0.0, rng) > 2.0;
  }
  const auto [mean, var] = power_moments(0.0);

  // Exponential(1): mean 1, variance 1, P(g > 2) = e^-2. Standard errors ~ 0.002, 0.005, 0.0006.
  EXPECT_NEAR(mean, 1.0, 0.01);
  EXPECT_NEAR(var, 1.0, 0.03);
  EXPECT_NEAR(static_cast<double>(above_two) / kDraws, std::exp(-2.0), 0.003);
}

TEST(Fading, RicianPowerGainHasUnitMeanAndItsKFactor) {
  for (double k : {1.0, 3.0, 10.0}) {
    const auto [mean, var] = power_moments(k);
    // Var/E^2 = (1 + 2K) / (1 + K)^2, so K = sqrt(1 - g) / (1 - sqrt(1 - g)) (moment estimator).
    const double gamma = var / (mean * mean);
    const double k_hat = std::sqrt(1.0 - gamma) / (1.0 - std::sqrt(1.0 - gamma));

    EXPECT_NEAR(mean, 1.0, 0.01) << "K = " << k;
    EXPECT_NEAR(gamma, (1.0 + 2.0 * k) / ((1.0 + k) * (1.0 + k)), 0.01) << "K = " << k;
    EXPECT_NEAR(k_hat / k, 1.0, 0.05) << "K = " << k;
  }
}

TEST(Fading, FadingCoefficientIsClippedIntoFloorOne) {
  EXPECT_EQ(fading_coefficient(0.0, 3.0, 1e-3), 1e-3);
  EXPECT_EQ(fading_coefficient(1.5, 3.0, 1e-3), 0.5);
  EXPECT_EQ(fading_coefficient(7.0, 3.0, 1e-3), 1.0);
}

ChannelSpec complete_with(const CoefficientSpec& coefficients) {
  ChannelSpec spec;
  spec.topology.kind = TopologyKind::kComplete;
  spec.coefficients = coefficients;
  return spec;
}

TEST(Fading, RayleighCoefficientsHaveTheClosedFormMean) {
  // E[min(1, g / s)] = (1 - e^-s) / s for g ~ Exp(1); the floor 1e-3 adds < 1e-5.
  const ChannelSpec spec = complete_with(RayleighCoefficients{3.0, 1e-3});
  const SettingChannel channel(spec, 6, 21);
  const std::vector<Vec2> positions(6, Vec2::Zero());
  double sum = 0.0;
  int count = 0;
  for (int round = 0; round < 2000; ++round) {
    ChannelRealisation out;
    channel.realise(round, positions, out);
    ASSERT_TRUE((Matrix(out.links()).array() >= 1e-3).all() &&
                (Matrix(out.links()).array() <= 1.0).all());
    sum += out.links().sum();
    count += 36;
  }
  EXPECT_NEAR(sum / count, (1.0 - std::exp(-3.0)) / 3.0, 0.005);
}

TEST(Fading, PathLossFollowsLogDistanceWithLogNormalShadowing) {
  // Receiver 0 at the origin, transmitters at 5, 10, 20 m: mean gain -10 eta log10(d / d0) dB,
  // spread sigma dB (no clipping at these distances with a tiny floor).
  PathLossCoefficients path_loss;
  path_loss.exponent = 3.0;
  path_loss.reference_distance = 1.0;
  path_loss.shadowing_db = 4.0;
  path_loss.floor = 1e-12;
  const ChannelSpec spec = complete_with(path_loss);
  const std::vector<Vec2> positions = {Vec2(0, 0), Vec2(5, 0), Vec2(0, 10), Vec2(-20, 0)};
  const SettingChannel channel(spec, 4, 31);
  const int rounds = 20000;
  std::vector<double> sum(4, 0.0);
  std::vector<double> sum2(4, 0.0);
  for (int round = 0; round < rounds; ++round) {
    ChannelRealisation out;
    channel.realise(round, positions, out);
    for (int j = 1; j < 4; ++j) {
      const double db = 10.0 * std::log10(out.links().coeff(0, j));
      sum[j] += db;
      sum2[j] += db * db;
    }
  }
  for (int j = 1; j < 4; ++j) {
    const double d = positions[j].norm();
    const double mean = sum[j] / rounds;
    const double sd = std::sqrt(sum2[j] / rounds - mean * mean);
    EXPECT_NEAR(mean, -30.0 * std::log10(d), 0.1) << "d = " << d;  // s.e. 0.03 dB
    EXPECT_NEAR(sd, 4.0, 0.1) << "d = " << d;
  }
}

TEST(Fading, PathLossGainIsOneWithinTheReferenceDistance) {
  EXPECT_EQ(path_gain(0.0, 3.0, 2.0, 0.0), 1.0);
  EXPECT_EQ(path_gain(1.5, 3.0, 2.0, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(path_gain(20.0, 2.0, 2.0, 0.0), 0.01);
  EXPECT_DOUBLE_EQ(path_gain(20.0, 2.0, 2.0, 10.0), 0.1);
}

TEST(Fading, StaticCoefficientsAreDrawnOnceAndHeld) {
  const ChannelSpec spec = complete_with(StaticCoefficients{0.2});
  const SettingChannel channel(spec, 5, 41);
  const std::vector<Vec2> positions(5, Vec2::Zero());
  ChannelRealisation first;
  channel.realise(0, positions, first);
  for (int round = 1; round < 30; ++round) {
    ChannelRealisation out;
    channel.realise(round, positions, out);
    EXPECT_EQ(Matrix(out.links()), Matrix(first.links())) << "round " << round;
  }
  EXPECT_TRUE((Matrix(first.links()).array() > 0.2).all() &&
              (Matrix(first.links()).array() <= 1.0).all());
}

TEST(Fading, UniformDrawsArePapersStreams) {
  // The paper's xi ~ U(0, 1] keeps its exact numbers: stream (kCoefficient, round, i, j).
  SparseMatrix xi = sparse_of(Matrix::Ones(3, 3));
  CoefficientSpec spec;
  draw_coefficients(spec, 5, 7, {}, xi);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      RandomStream rng(5, StreamPurpose::kCoefficient, 7, i, j);
      EXPECT_EQ(xi.coeff(i, j), rng.uniform_open_closed(0.0, 1.0));
    }
  }
}

TEST(Fading, PathLossWithoutPositionsIsRejected) {
  const ChannelSpec spec = complete_with(PathLossCoefficients{});
  const SettingChannel channel(spec, 3, 1);
  ChannelRealisation out;
  EXPECT_THROW(channel.realise(0, {}, out), std::invalid_argument);
}

}  // namespace
}  // namespace otaform::core
