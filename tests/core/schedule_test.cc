#include "core/schedule.h"

#include <gtest/gtest.h>

#include <algorithm>

namespace otaform::core {
namespace {

TEST(Schedule, PaperFixedPeriodGivesThreeHundredRoundsOnExactMultiples) {
  const Schedule schedule(TimingSpec{0.1, 0.1, 30.0}, 1);

  ASSERT_EQ(schedule.rounds(), 300);
  for (int k = 0; k <= 300; ++k) EXPECT_EQ(schedule.t(k), k * 0.1) << "k " << k;
  EXPECT_EQ(schedule.instants().size(), 301u);
  EXPECT_DOUBLE_EQ(schedule.end(), 30.0);
}

TEST(Schedule, UnitPeriodGivesThirtyRounds) {
  const Schedule schedule(TimingSpec{1.0, 1.0, 30.0}, 1);

  ASSERT_EQ(schedule.rounds(), 30);
  for (int k = 0; k <= 30; ++k) EXPECT_EQ(schedule.t(k), static_cast<double>(k));
}

TEST(Schedule, FixedPeriodStopsAtLastInstantWithinHorizon) {
  // 1.0 / 0.3 = 3.33: instants 0, 0.3, 0.6, 0.9.
  const Schedule schedule(TimingSpec{0.3, 0.3, 1.0}, 1);

  EXPECT_EQ(schedule.rounds(), 3);
  EXPECT_DOUBLE_EQ(schedule.end(), 0.9);
}

TEST(Schedule, RandomPeriodsStayWithinBoundsAndHorizon) {
  const TimingSpec timing{0.05, 0.2, 30.0};

  const Schedule schedule(timing, 11);

  const auto& t = schedule.instants();
  EXPECT_EQ(t.front(), 0.0);
  for (std::size_t k = 1; k < t.size(); ++k) {
    EXPECT_GE(t[k] - t[k - 1], timing.T_min - 1e-12) << "k " << k;
    EXPECT_LE(t[k] - t[k - 1], timing.T_max + 1e-12) << "k " << k;
  }
  EXPECT_LE(schedule.end(), timing.horizon);
  EXPECT_GT(schedule.end(), timing.horizon - timing.T_max);
  // Mean period 0.125 s: about 240 rounds in 30 s.
  EXPECT_GT(schedule.rounds(), 200);
  EXPECT_LT(schedule.rounds(), 280);
}

TEST(Schedule, RandomPeriodsAreDeterministicPerSeed) {
  const TimingSpec timing{0.05, 0.2, 10.0};

  const Schedule a(timing, 4);
  const Schedule b(timing, 4);
  const Schedule c(timing, 5);

  EXPECT_EQ(a.instants(), b.instants());
  EXPECT_NE(a.instants(), c.instants());
}

TEST(Schedule, RandomPeriodsVaryAcrossRounds) {
  const Schedule schedule(TimingSpec{0.05, 0.2, 10.0}, 4);

  double shortest = 1.0;
  double longest = 0.0;
  for (int k = 0; k < schedule.rounds(); ++k) {
    const double period = schedule.t(k + 1) - schedule.t(k);
    shortest = std::min(shortest, period);
    longest = std::max(longest, period);
  }
  EXPECT_LT(shortest, 0.07);
  EXPECT_GT(longest, 0.18);
}

}  // namespace
}  // namespace otaform::core
