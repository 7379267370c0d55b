#include "agent/round_intake.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace otaform::agent {
namespace {

constexpr int kAgents = 4;
constexpr int kSelf = 2;

/// Agent 2 of 4 in run 1, awaiting round 5's aggregate.
IntakeState in_round_5() {
  IntakeState s;
  s.run = 1;
  s.next_round = 5;
  s.agents = kAgents;
  s.id = kSelf;
  return s;
}

idl::AggregateMsg aggregate(std::uint32_t run, std::uint32_t round) {
  idl::AggregateMsg m;
  m.receiver = kSelf;
  m.run = run;
  m.round = round;
  m.t = 0.1 * round;
  m.t_next = 0.1 * (round + 1);
  m.nu << 1.0, 2.0, 1.0;
  m.zeta = core::Vec2(1.0, 2.0);
  m.contributors = 2;
  m.valid = true;
  return m;
}

idl::LinkMsg link(int transmitter, int link_count, double x) {
  idl::LinkMsg m;
  m.receiver = kSelf;
  m.transmitter = transmitter;
  m.run = 1;
  m.round = 5;
  m.t = 0.5;
  m.t_next = 0.6;
  m.value = core::Vec2(x, -x);
  m.weight = 0.5;
  m.link_count = link_count;
  return m;
}

TEST(Intake, TakesTheAwaitedRoundsAggregateOnly) {
  const IntakeState s = in_round_5();

  EXPECT_EQ(intake_of(aggregate(1, 5), s).intake, Intake::kTake);
  EXPECT_EQ(intake_of(aggregate(1, 6), s).intake, Intake::kNotAwaited);  // a later round
  EXPECT_EQ(intake_of(aggregate(2, 0), s).intake, Intake::kNotAwaited);  // the next run
  EXPECT_EQ(intake_of(aggregate(1, 4), s).intake, Intake::kLate);        // it held round 4
  IntakeState before_any = s;
  before_any.run.reset();  // not started: nothing is awaited yet
  before_any.next_round = 0;
  EXPECT_EQ(intake_of(aggregate(0, 0), before_any).intake, Intake::kNotAwaited);
}

TEST(Intake, RejectsWhatIsMalformedOrForAnotherAgentAndSaysWhy) {
  const IntakeState s = in_round_5();
  idl::AggregateMsg nan = aggregate(1, 5);
  nan.zeta.x() = std::numeric_limits<double>::quiet_NaN();
  idl::AggregateMsg other = aggregate(1, 5);
  other.receiver = 3;
  idl::AggregateMsg unknown = aggregate(1, 5);
  unknown.receiver = kAgents;

  for (const idl::AggregateMsg& m : {nan, other, unknown}) {
    const IntakeVerdict v = intake_of(m, s);
    EXPECT_EQ(v.intake, Intake::kRejected);
    EXPECT_NE(v.reason.find("Aggregate"), std::string::npos) << v.reason;
  }
  // Malformed and of a round already over: rejected, not counted as late.
  idl::AggregateMsg late_nan = nan;
  late_nan.round = 4;
  late_nan.t = 0.4;
  late_nan.t_next = 0.5;
  EXPECT_EQ(intake_of(late_nan, s).intake, Intake::kRejected);
}

TEST(Intake, NothingIsTakenWhileResumingOrBeforeTheRobotsBroadcast) {
  IntakeState resuming = in_round_5();
  resuming.resuming = true;
  IntakeState awaiting = in_round_5();
  awaiting.awaiting_odometry = true;

  EXPECT_EQ(intake_of(aggregate(1, 5), resuming).intake, Intake::kResuming);
  EXPECT_EQ(intake_of(link(0, 2, 1.0), resuming).intake, Intake::kResuming);
  EXPECT_EQ(intake_of(aggregate(1, 5), awaiting).intake, Intake::kBeforeBroadcast);
  EXPECT_EQ(intake_of(link(0, 2, 1.0), awaiting).intake, Intake::kBeforeBroadcast);
}

TEST(Intake, LinksGoByTheSameRules) {
  const IntakeState s = in_round_5();
  EXPECT_EQ(intake_of(link(0, 2, 1.0), s).intake, Intake::kTake);
  idl::LinkMsg stray = link(kAgents, 2, 1.0);  // an unknown transmitter
  EXPECT_EQ(intake_of(stray, s).intake, Intake::kRejected);
  idl::LinkMsg late = link(0, 2, 1.0);
  late.round = 3;
  late.t = 0.3;
  late.t_next = 0.4;
  EXPECT_EQ(intake_of(late, s).intake, Intake::kLate);
}

TEST(LinkCollector, CombinesOnceEveryLinkIsInAndDropsADuplicate) {
  LinkCollector links;
  core::Aggregate a;
  a.contributors = -1;

  EXPECT_EQ(links.add(link(0, 3, 1.0), a), LinkCollector::Added::kWaiting);
  EXPECT_EQ(links.add(link(0, 3, 9.0), a), LinkCollector::Added::kDuplicate);
  EXPECT_EQ(links.add(link(1, 3, 2.0), a), LinkCollector::Added::kWaiting);
  EXPECT_EQ(links.size(), 2u);
  EXPECT_EQ(a.contributors, -1);  // untouched until the round's links are all in
  EXPECT_EQ(links.add(link(2, 3, 3.0), a), LinkCollector::Added::kComplete);

  std::vector<core::DecodedLink> expected;
  for (int j = 0; j < 3; ++j) {
    core::DecodedLink l;
    l.transmitter = j;
    l.amplitude << 1.0 + j, -(1.0 + j), 1.0;
    l.weight = 0.5;
    expected.push_back(l);
  }
  const core::Aggregate want = core::combine_decoded(expected);
  EXPECT_EQ(a.nu, want.nu);
  EXPECT_EQ(a.zeta, want.zeta);
  EXPECT_EQ(a.contributors, want.contributors);
  EXPECT_EQ(a.valid, want.valid);
  EXPECT_EQ(links.size(), 0u);  // the next round starts empty
  EXPECT_EQ(links.add(link(0, 1, 1.0), a), LinkCollector::Added::kComplete);
  links.clear();
  EXPECT_EQ(links.size(), 0u);
}

TEST(Resumption, ADeadlineRejoinIsBackAtTheFirstTickAfterItsRestoredRound) {
  EXPECT_EQ(resumption_at(7, 6, false), Resumption::kWait);
  EXPECT_EQ(resumption_at(7, 7, false), Resumption::kWait);
  EXPECT_EQ(resumption_at(7, 7, true), Resumption::kWait);
  EXPECT_EQ(resumption_at(7, 8, false), Resumption::kRejoin);
  EXPECT_EQ(resumption_at(7, 8, true), Resumption::kRunOver);
}

}  // namespace
}  // namespace otaform::agent
