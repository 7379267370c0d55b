#include "orchestrator/tick_clock.h"

#include <gtest/gtest.h>

#include <chrono>
#include <stdexcept>

#include "core/schedule.h"

namespace otaform::orchestrator {
namespace {

using std::chrono::milliseconds;
using Clock = TickClock::Clock;

/// t_k = 0.1 k, K = 5.
core::Schedule five_rounds() {
  core::TimingSpec timing;
  timing.T_min = timing.T_max = 0.1;
  timing.horizon = 0.5;
  return core::Schedule(timing, 1);
}

const Clock::time_point kStart = Clock::time_point() + std::chrono::hours(1);

double ms_after_start(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(t - kStart).count();
}

TEST(TickClock, LockstepReleasesTheNextTickWhenARoundCompletes) {
  const core::Schedule schedule = five_rounds();
  ASSERT_EQ(schedule.rounds(), 5);
  TickClock clock(schedule, 0.0);
  EXPECT_FALSE(clock.next_due());  // not started
  clock.start(kStart);
  EXPECT_EQ(clock.take_due(kStart), 0);
  EXPECT_FALSE(clock.take_due(kStart));  // Tick(1) waits for round 0
  EXPECT_FALSE(clock.next_due());        // waiting for a report, not pacing
  for (int k = 0; k < 5; ++k) {
    clock.round_complete(k);
    // Lockstep: due at once, whatever the schedule says the time is.
    ASSERT_TRUE(clock.next_due());
    EXPECT_EQ(clock.take_due(kStart), k + 1);
    EXPECT_FALSE(clock.take_due(kStart + std::chrono::hours(1)));
  }
  EXPECT_TRUE(clock.all_sent());
}

TEST(TickClock, RepeatedOrStrayRoundsReleaseNothing) {
  const core::Schedule schedule = five_rounds();
  TickClock clock(schedule, 0.0);
  clock.round_complete(0);  // before the start
  clock.start(kStart);
  EXPECT_EQ(clock.take_due(kStart), 0);
  clock.round_complete(3);  // a round not begun
  EXPECT_FALSE(clock.take_due(kStart));
  clock.round_complete(0);
  clock.round_complete(0);  // a duplicate ChannelReport
  EXPECT_EQ(clock.take_due(kStart), 1);
  EXPECT_FALSE(clock.take_due(kStart));
}

TEST(TickClock, NoTickAfterTheLast) {
  const core::Schedule schedule = five_rounds();
  TickClock clock(schedule, 0.0);
  clock.start(kStart);
  for (int k = 0; k <= 5; ++k) {
    EXPECT_EQ(clock.take_due(kStart), k);
    clock.round_complete(k);  // round_complete(5): there is no round 5
  }
  EXPECT_FALSE(clock.next_due());
  EXPECT_FALSE(clock.take_due(kStart));
  EXPECT_TRUE(clock.all_sent());
}

TEST(TickClock, PacedTickWaitsForStartPlusTkOverFactor) {
  const core::Schedule schedule = five_rounds();
  TickClock clock(schedule, 2.0);  // twice real time: t_k at start + 50 k ms
  clock.start(kStart);
  EXPECT_EQ(clock.take_due(kStart), 0);
  clock.round_complete(0);
  const auto due = clock.next_due();
  ASSERT_TRUE(due);
  EXPECT_NEAR(ms_after_start(*due), 50.0, 1e-6);
  EXPECT_NEAR(ms_after_start(clock.due_at(4)), 200.0, 1e-6);
  EXPECT_FALSE(clock.take_due(kStart + milliseconds(49)));
  EXPECT_TRUE(clock.next_due());  // still waiting for its time: pacing, not a stall
  EXPECT_EQ(clock.take_due(*due), 1);
}

TEST(TickClock, PacedTickLateAlreadyGoesOutAtOnce) {
  const core::Schedule schedule = five_rounds();
  TickClock clock(schedule, 10.0);
  clock.start(kStart);
  EXPECT_EQ(clock.take_due(kStart), 0);
  // Round 0 took longer than its paced interval (10 ms): Tick(1) is late, so it goes now.
  clock.round_complete(0);
  EXPECT_EQ(clock.take_due(kStart + milliseconds(30)), 1);
}

TEST(TickClock, DeadlineTicksGoOutOnTimeWhateverCameIn) {
  const core::Schedule schedule = five_rounds();
  TickClock clock(schedule, 10.0, /*deadline=*/true);  // t_k at start + 10 k ms
  clock.start(kStart);
  EXPECT_EQ(clock.take_due(kStart), 0);
  EXPECT_FALSE(clock.take_due(kStart + milliseconds(9)));
  // No round has completed, and Tick(1) and Tick(2) are due all the same.
  EXPECT_EQ(clock.take_due(kStart + milliseconds(25)), 1);
  EXPECT_EQ(clock.take_due(kStart + milliseconds(25)), 2);
  EXPECT_FALSE(clock.take_due(kStart + milliseconds(25)));
  ASSERT_TRUE(clock.next_due());
  EXPECT_NEAR(ms_after_start(*clock.next_due()), 30.0, 1e-6);
  clock.round_complete(0);  // changes nothing
  EXPECT_NEAR(ms_after_start(*clock.next_due()), 30.0, 1e-6);
  for (int k = 3; k <= 5; ++k) EXPECT_EQ(clock.take_due(kStart + milliseconds(60)), k);
  EXPECT_TRUE(clock.all_sent());
  EXPECT_FALSE(clock.next_due());
}

TEST(TickClock, ADeadlineClockNeedsAFactor) {
  const core::Schedule schedule = five_rounds();
  EXPECT_THROW(TickClock(schedule, 0.0, true), std::invalid_argument);
}

TEST(TickClock, RandomPeriodsPaceFromTheirOwnInstants) {
  core::TimingSpec timing;
  timing.T_min = 0.1;
  timing.T_max = 0.3;
  timing.horizon = 2.0;
  const core::Schedule schedule(timing, 7);
  ASSERT_GT(schedule.rounds(), 5);
  TickClock clock(schedule, 1.0);  // real time: Tick(k) at start + t_k seconds
  clock.start(kStart);
  for (int k = 1; k <= schedule.rounds(); ++k) {
    EXPECT_NEAR(ms_after_start(clock.due_at(k)), 1000.0 * schedule.t(k), 1e-3) << "k = " << k;
    const double period_ms = ms_after_start(clock.due_at(k)) - ms_after_start(clock.due_at(k - 1));
    EXPECT_GE(period_ms, 100.0 - 1e-3) << "k = " << k;
    EXPECT_LE(period_ms, 300.0 + 1e-3) << "k = " << k;
  }
}

TEST(HalfPeriod, IsHalfTheRoundsPeriodOnTheWallClockAndTheLastOneAtTheEnd) {
  core::TimingSpec timing;
  timing.T_min = 0.1;
  timing.T_max = 0.3;  // periods drawn per round
  timing.horizon = 2.0;
  const core::Schedule schedule(timing, 4);
  const int last = schedule.rounds();
  ASSERT_GT(last, 2);

  for (int k = 0; k < last; ++k) {
    EXPECT_DOUBLE_EQ(half_period(schedule, k, 2.0, 1e-5),
                     0.25 * (schedule.t(k + 1) - schedule.t(k)))
        << "k " << k;
  }
  EXPECT_DOUBLE_EQ(half_period(schedule, last, 1.0, 1e-5),
                   0.5 * (schedule.t(last) - schedule.t(last - 1)));
  // At least the minimum, also with no rounds at all.
  EXPECT_DOUBLE_EQ(half_period(schedule, 0, 1e9, 1e-3), 1e-3);
  core::TimingSpec none = timing;
  none.horizon = 0.0;
  EXPECT_DOUBLE_EQ(half_period(core::Schedule(none, 4), 0, 1.0, 1e-3), 1e-3);
}

}  // namespace
}  // namespace otaform::orchestrator
