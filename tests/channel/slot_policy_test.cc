#include "channel/slot_policy.h"

#include <gtest/gtest.h>

#include <chrono>
#include <vector>

namespace otaform::channel {
namespace {

using std::chrono::milliseconds;
const SteadyClock::time_point kStart = SteadyClock::time_point() + std::chrono::hours(1);

std::vector<std::size_t> agents_of(const std::vector<AgentLeases::Departure>& departures) {
  std::vector<std::size_t> agents;
  for (const auto& d : departures) agents.push_back(d.agent);
  return agents;
}

TEST(AgentLeases, AnAgentSilentForLongerThanTheLeaseLeavesFromTheNextRound) {
  AgentLeases leases;
  leases.reset(3, kStart);
  leases.heard(0, kStart + milliseconds(1500));
  leases.heard(2, kStart + milliseconds(1900));

  EXPECT_TRUE(leases.expire(2.0, 5, kStart + milliseconds(2000)).empty());  // exactly the lease
  const auto departures = leases.expire(2.0, 7, kStart + milliseconds(2100));

  ASSERT_EQ(agents_of(departures), std::vector<std::size_t>{1});
  EXPECT_EQ(departures[0].from, 7);
  EXPECT_NEAR(departures[0].silent_s, 2.1, 1e-9);
  EXPECT_TRUE(leases.away(1));
  EXPECT_EQ(leases.departed_from(1), 7);
  EXPECT_FALSE(leases.gone(1, 6));  // still in the round before it left
  EXPECT_TRUE(leases.gone(1, 7));
  EXPECT_TRUE(leases.gone(1, 100));
  EXPECT_FALSE(leases.away(0));
  EXPECT_EQ(leases.departed_from(0), -1);
  // Away, it does not leave again.
  EXPECT_EQ(agents_of(leases.expire(2.0, 9, kStart + milliseconds(9000))),
            (std::vector<std::size_t>{0, 2}));
  EXPECT_EQ(leases.departed_from(1), 7);
}

TEST(AgentLeases, ALateBroadcastRenewsTheLease) {
  AgentLeases leases;
  leases.reset(2, kStart);
  leases.heard(1, kStart + milliseconds(1800));  // late for its slot, but heard
  EXPECT_EQ(agents_of(leases.expire(2.0, 3, kStart + milliseconds(2500))),
            std::vector<std::size_t>{0});
  leases.heard(7, kStart);  // an id beyond the run's: ignored
  EXPECT_EQ(leases.size(), 2U);
}

TEST(AgentLeases, ABroadcastInTimeBringsItBackFromItsRound) {
  AgentLeases leases;
  leases.reset(2, kStart);
  leases.heard(1, kStart + milliseconds(400));
  ASSERT_EQ(leases.expire(1.0, 4, kStart + milliseconds(1500)).size(), 2U);
  leases.heard(1, kStart + milliseconds(3000));  // a late broadcast while away

  const double away_s = leases.take_back(1, 9, kStart + milliseconds(4400));

  EXPECT_NEAR(away_s, 4.0, 1e-9);  // since it was last heard before it left
  EXPECT_FALSE(leases.away(1));
  EXPECT_TRUE(leases.gone(1, 8));  // out between leaving and coming back
  EXPECT_FALSE(leases.gone(1, 9));
  EXPECT_FALSE(leases.gone(1, 3));
  EXPECT_TRUE(leases.away(0));
  // Back, its lease runs again from the return.
  EXPECT_TRUE(leases.expire(1.0, 10, kStart + milliseconds(5400)).empty());
  EXPECT_EQ(agents_of(leases.expire(1.0, 11, kStart + milliseconds(5500))),
            std::vector<std::size_t>{1});
  EXPECT_EQ(leases.departed_from(1), 11);
  EXPECT_TRUE(leases.gone(1, 11));
}

TEST(AgentLeases, TheSlotAwaitsEveryAgentButThoseGoneWhoseBroadcastIsNotIn) {
  AgentLeases leases;
  leases.reset(5, kStart);
  for (std::size_t j : {0U, 1U, 3U}) leases.heard(j, kStart + milliseconds(900));
  ASSERT_EQ(agents_of(leases.expire(0.5, 6, kStart + milliseconds(1000))),
            (std::vector<std::size_t>{2, 4}));
  std::vector<bool> in = {true, false, false, true, true};  // 4 is gone, yet its broadcast is in

  EXPECT_EQ(leases.awaited(5, [&](std::size_t j) { return in[j]; }), 5);  // before they left
  EXPECT_EQ(leases.awaited(6, [&](std::size_t j) { return in[j]; }), 4);  // 2 not awaited
  in[4] = false;
  EXPECT_EQ(leases.awaited(6, [&](std::size_t j) { return in[j]; }), 3);
  leases.take_back(2, 8, kStart + milliseconds(2000));
  EXPECT_EQ(leases.awaited(7, [&](std::size_t j) { return in[j]; }), 3);
  EXPECT_EQ(leases.awaited(8, [&](std::size_t j) { return in[j]; }), 4);  // 2 awaited again
}

TEST(AgentLeases, ARejoiningServiceTakesOverTheLostOnesDeparturesAndReturns) {
  AgentLeases leases;
  leases.reset(3, kStart);
  leases.restore_departure(2, 4);
  leases.restore_departure(1, 3);
  leases.restore_return(1, 6);
  leases.restore_departure(9, 1);  // beyond the run: ignored

  EXPECT_TRUE(leases.away(2));
  EXPECT_FALSE(leases.away(1));
  EXPECT_TRUE(leases.gone(1, 5));
  EXPECT_FALSE(leases.gone(1, 6));
  EXPECT_EQ(leases.awaited(5, [](std::size_t) { return false; }), 1);
  // A new run forgets them.
  leases.reset(3, kStart);
  EXPECT_FALSE(leases.away(2));
  EXPECT_EQ(leases.awaited(5, [](std::size_t) { return false; }), 3);
}

TEST(AgentLeases, AStoppedServicesGapIsNotTheAgentsSilence) {
  AgentLeases leases;
  leases.reset(2, kStart);
  leases.heard(1, kStart + milliseconds(5200));  // handled late in the pass after the gap
  // The loop ran at 0.1 s, then not until 5.3 s (SIGSTOP): 5.2 s of nobody's silence.
  leases.forgive_gap(kStart + milliseconds(100), kStart + milliseconds(5300));
  EXPECT_TRUE(leases.expire(1.0, 3, kStart + milliseconds(6000)).empty());
  EXPECT_EQ(agents_of(leases.expire(1.0, 3, kStart + milliseconds(6300))),
            (std::vector<std::size_t>{0, 1}));
}

TEST(SlotClosed, LockstepWaitsForEveryAwaitedBroadcast) {
  EXPECT_FALSE(slot_closed(4, 5, std::nullopt, true, kStart + std::chrono::hours(9)));
  EXPECT_TRUE(slot_closed(5, 5, std::nullopt, false, kStart));
  EXPECT_TRUE(slot_closed(3, 3, std::nullopt, false, kStart));  // two gone, not awaited
}

TEST(SlotClosed, TheDeadlineClockClosesAtTheDeadlineOrALaterTick) {
  const auto deadline = kStart + milliseconds(50);
  EXPECT_FALSE(slot_closed(2, 5, deadline, false, kStart + milliseconds(49)));
  EXPECT_TRUE(slot_closed(2, 5, deadline, false, kStart + milliseconds(50)));
  EXPECT_TRUE(slot_closed(2, 5, deadline, true, kStart));
  EXPECT_TRUE(slot_closed(5, 5, deadline, false, kStart));  // everyone in: before the deadline
}

TEST(ScheduledTick, IsTheOrchestratorsTickOfThatRoundFinalAtTheLastInstant) {
  core::TimingSpec timing;
  timing.T_min = timing.T_max = 0.25;
  timing.horizon = 1.0;
  const core::Schedule schedule(timing, 1);
  ASSERT_EQ(schedule.rounds(), 4);

  const idl::TickMsg tick = idl::scheduled_tick(2, 1, schedule, 0.125);
  EXPECT_EQ(tick.run, 2U);
  EXPECT_EQ(tick.round, 1U);
  EXPECT_EQ(tick.t, schedule.t(1));
  EXPECT_EQ(tick.t_next, schedule.t(2));
  EXPECT_FALSE(tick.final);
  EXPECT_EQ(tick.slot_deadline, 0.125);
  EXPECT_EQ(tick.agent_lease, 0.0);

  const idl::TickMsg last = idl::scheduled_tick(2, 4, schedule, 0.125);
  EXPECT_TRUE(last.final);
  EXPECT_EQ(last.t, schedule.t(4));
  EXPECT_EQ(last.t_next, last.t);
}

TEST(BeyondLookahead, BuffersTheCurrentRoundsWindowAndTheNextRunsFirstRounds) {
  const idl::RoundId current{1, 10};
  EXPECT_FALSE(beyond_lookahead({1, 10}, current, 2));
  EXPECT_FALSE(beyond_lookahead({1, 12}, current, 2));
  EXPECT_TRUE(beyond_lookahead({1, 13}, current, 2));
  EXPECT_FALSE(beyond_lookahead({1, 3}, current, 2));  // behind: the slot logic drops it
  EXPECT_FALSE(beyond_lookahead({2, 0}, current, 2));
  EXPECT_FALSE(beyond_lookahead({2, 2}, current, 2));
  EXPECT_TRUE(beyond_lookahead({2, 3}, current, 2));
  EXPECT_TRUE(beyond_lookahead({3, 0}, current, 2));
  EXPECT_FALSE(beyond_lookahead({1, 266}, current, 256));  // the deadline clock's window
}

TEST(LeaseEvents, ADepartureAndAReturnAreTheEventsThatReplayThem) {
  const LeaseEvent left = departure_event({4, 7, 1.2345}, 0.5);
  EXPECT_EQ(left.event.round, 7);
  EXPECT_EQ(left.event.leave, (std::vector<int>{4}));
  EXPECT_TRUE(left.event.join.empty());
  EXPECT_EQ(left.cause, "no broadcast for 1.23 s (agent lease 0.5 s)");

  const core::State state = core::State::Constant(3, 0.5);
  const LeaseEvent back = return_event(4, 9, state, core::Vec2(1.0, 2.0), 0.75, 7);
  EXPECT_EQ(back.event.round, 9);
  EXPECT_EQ(back.event.join, (std::vector<int>{4}));
  ASSERT_EQ(back.event.restore.size(), 1u);
  EXPECT_EQ(back.event.restore[0].agent, 4);
  EXPECT_EQ(back.event.restore[0].state, state);
  EXPECT_EQ(back.event.restore[0].reference, core::Vec2(1.0, 2.0));
  EXPECT_EQ(back.cause,
            "back: its broadcast of round 9 came in time for its slot, 0.75 s after it was last "
            "heard (it left from round 7)");
}

}  // namespace
}  // namespace otaform::channel
