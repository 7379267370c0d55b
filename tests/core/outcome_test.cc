#include "core/outcome.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <vector>

#include "test_constants.h"

namespace otaform::core {
namespace {

using testing::kInf;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// A synthetic history: t_k = k * 0.1 for k = 0..300 (the paper's 30 s) and MSE_k = f(t_k).
struct History {
  std::vector<double> t;
  std::vector<double> mse;
};
History history(const std::function<double(double)>& f, int rounds = 300, double period = 0.1) {
  History h;
  for (int k = 0; k <= rounds; ++k) {
    h.t.push_back(k * period);
    h.mse.push_back(f(h.t.back()));
  }
  return h;
}

Outcome classify(const History& h, const OutcomeRule& rule = {}) {
  return classify_outcome(h.t, h.mse, rule);
}

TEST(Outcome, ExponentialDecayIsConverging) {
  EXPECT_EQ(classify(history([](double t) { return 20.0 * std::exp(-0.5 * t); })),
            Outcome::kConverging);
}

TEST(Outcome, ExponentialGrowthIsDiverging) {
  EXPECT_EQ(classify(history([](double t) { return 20.0 * std::exp(1.5 * t); })),
            Outcome::kDiverging);
}

TEST(Outcome, NonFiniteFinalMseIsDiverging) {
  History h = history([](double t) { return std::exp(-t); });
  h.mse.back() = kInf;
  History nan = h;
  nan.mse.back() = kNaN;

  EXPECT_EQ(classify(h), Outcome::kDiverging);
  EXPECT_EQ(classify(nan), Outcome::kDiverging);
}

TEST(Outcome, FlatHistoryIsUndecided) {
  EXPECT_EQ(classify(history([](double) { return 3.0; })), Outcome::kUndecided);
}

TEST(Outcome, TrendSlowerThanMinimumRateIsUndecided) {
  // ln MSE falls at 0.005 / s, below the default min_rate of 0.01 / s.
  EXPECT_EQ(classify(history([](double t) { return 3.0 * std::exp(-0.005 * t); })),
            Outcome::kUndecided);
}

TEST(Outcome, LateDecayThatEndsAboveStartIsUndecided) {
  // Grows 1 -> e^20 over the first 15 s, then decays at 1 / s: the trend of the second half is
  // downward, but MSE_K = e^5 is still above MSE_0.
  const History h = history(
      [](double t) { return t < 15.0 ? std::exp(4.0 / 3.0 * t) : std::exp(20.0 - (t - 15.0)); });

  EXPECT_EQ(classify(h), Outcome::kUndecided);
}

TEST(Outcome, MseAtOrBelowFloorIsConverging) {
  // Rising trend, but already formed to the floor.
  const History h = history([](double t) { return 1e-30 * std::exp(0.1 * t); });

  EXPECT_EQ(classify(h), Outcome::kConverging);
}

TEST(Outcome, RunStartingInFormationIsConverging) {
  // MSE 0 throughout (already formed, or a single agent): formed, not diverging.
  EXPECT_EQ(classify(history([](double) { return 0.0; })), Outcome::kConverging);
  EXPECT_EQ(classify_outcome({0.0}, {0.0}), Outcome::kConverging);
}

TEST(Outcome, TooShortHistoryIsUndecided) {
  EXPECT_EQ(classify_outcome({}, {}), Outcome::kUndecided);
  EXPECT_EQ(classify_outcome({0.0}, {5.0}), Outcome::kUndecided);
}

TEST(Outcome, MinimumRateSetsTheThreshold) {
  const History h = history([](double t) { return 3.0 * std::exp(-0.05 * t); });
  OutcomeRule strict;
  strict.min_rate = 0.1;
  OutcomeRule lenient;
  lenient.min_rate = 0.01;

  EXPECT_EQ(classify(h, strict), Outcome::kUndecided);
  EXPECT_EQ(classify(h, lenient), Outcome::kConverging);
}

TEST(Outcome, NamesMatchSummaryStrings) {
  EXPECT_EQ(outcome_name(Outcome::kConverging), "converging");
  EXPECT_EQ(outcome_name(Outcome::kDiverging), "diverging");
  EXPECT_EQ(outcome_name(Outcome::kUndecided), "undecided");
}

TEST(Outcome, DecayRateRecoversExponentialRate) {
  const History h = history([](double t) { return 7.0 * std::exp(-1.3 * t); });

  EXPECT_NEAR(decay_rate(h.t, h.mse), -1.3, 1e-10);
}

TEST(Outcome, DecayRateUsesOnlySecondHalf) {
  // Transient growth first, then growth at 0.4 / s.
  const History h =
      history([](double t) { return t < 25.0 ? 1.0 + t * t : std::exp(0.4 * t); }, 99, 0.5);

  EXPECT_NEAR(decay_rate(h.t, h.mse), 0.4, 1e-10);
}

TEST(Outcome, DecayRateSkipsZeroAndNonFinitePoints) {
  History h = history([](double t) { return std::exp(-2.0 * t); }, 7, 1.0);
  h.mse[5] = 0.0;
  h.mse[6] = kInf;

  EXPECT_NEAR(decay_rate(h.t, h.mse), -2.0, 1e-10);
}

TEST(Outcome, DecayRateIsNaNWithoutTwoUsablePoints) {
  EXPECT_TRUE(std::isnan(decay_rate({0.0, 1.0}, {1.0, 0.0})));
  EXPECT_TRUE(std::isnan(decay_rate({}, {})));
  EXPECT_TRUE(std::isnan(decay_rate({0.0, 1.0, 2.0, 3.0}, {1.0, 1.0, kNaN, 0.0})));
}

}  // namespace
}  // namespace otaform::core
