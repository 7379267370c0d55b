#include "orchestrator/process_places.h"

#include <gtest/gtest.h>

namespace otaform::orchestrator {
namespace {

using Clock = ProcessPlaces::Clock;
using std::chrono::milliseconds;

const Clock::time_point t0{};
Clock::time_point at(int ms) { return t0 + milliseconds(ms); }

constexpr PlacePolicy kLockstep{true, 2.0, false};
constexpr PlacePolicy kDeadline{true, 1.0, true};
const Place kAgent1 = Place::of_agent(1);
const Place kChannel = Place::of_channel();

TEST(ProcessPlaces, APlaceIsInTheRunWhileItReportsAndLostAfterTheLease) {
  ProcessPlaces places(3, kLockstep, t0);
  places.reported(kAgent1, at(1000));
  EXPECT_EQ(places.state(kAgent1, at(2999)), PlaceState::kInRun);
  EXPECT_EQ(places.state(kAgent1, at(3000)), PlaceState::kLost);
  places.reported(kAgent1, at(3100));  // stopped, then resumed: back without a replacement
  EXPECT_EQ(places.state(kAgent1, at(3100)), PlaceState::kInRun);
  EXPECT_EQ(places.state(kChannel, at(2000)), PlaceState::kLost) << "silent since the start";
}

TEST(ProcessPlaces, AReplacementRestartedAtOnceWaitsForTheLeaseThenTakesThePlace) {
  ProcessPlaces places(3, kLockstep, t0);
  places.reported(kAgent1, at(1000));
  const ReplacementKey r{"agent-1", 7};
  EXPECT_EQ(places.ask(kAgent1, r, at(1300)).verdict, RejoinVerdict::kWait);
  EXPECT_EQ(places.ask(kAgent1, r, at(2900)).verdict, RejoinVerdict::kWait);
  EXPECT_EQ(places.ask(kAgent1, r, at(3000)).verdict, RejoinVerdict::kAccept);
  EXPECT_EQ(places.state(kAgent1, at(3000)), PlaceState::kReplacing);
  EXPECT_EQ(places.ask(kAgent1, r, at(3100)).verdict, RejoinVerdict::kAccept) << "asked again";
  EXPECT_TRUE(places.reported(kAgent1, at(3200))) << "the replacement took the place";
  EXPECT_EQ(places.state(kAgent1, at(3200)), PlaceState::kInRun);
  EXPECT_FALSE(places.reported(kAgent1, at(3300))) << "a report like any other";
}

TEST(ProcessPlaces, TheLostProcessReportingAfterTheReplacementAskedRefusesIt) {
  ProcessPlaces places(3, kLockstep, t0);
  places.reported(kAgent1, at(1000));
  const ReplacementKey r{"agent-1", 7};
  EXPECT_EQ(places.ask(kAgent1, r, at(1500)).verdict, RejoinVerdict::kWait);
  places.reported(kAgent1, at(1600));  // it was slow, not lost
  const RejoinDecision d = places.ask(kAgent1, r, at(1700));
  EXPECT_EQ(d.verdict, RejoinVerdict::kRefuse);
  EXPECT_NE(d.reason.find("not lost"), std::string::npos) << d.reason;
}

TEST(ProcessPlaces, AReplacementThatDiesWhileItWaitsLeavesTheNextOneToBeDecidedAlone) {
  ProcessPlaces places(3, kLockstep, t0);
  places.reported(kAgent1, at(1000));
  EXPECT_EQ(places.ask(kAgent1, {"agent-1", 1}, at(1300)).verdict, RejoinVerdict::kWait);
  // It dies and never asks again; the next one asks later.
  EXPECT_EQ(places.ask(kAgent1, {"agent-1", 2}, at(2500)).verdict, RejoinVerdict::kWait);
  EXPECT_EQ(places.ask(kAgent1, {"agent-1", 2}, at(3000)).verdict, RejoinVerdict::kAccept);
}

TEST(ProcessPlaces, AReplacementThatDiesAfterItWasAcceptedIsLostAfterTheLeaseAndTheNextTakesOver) {
  ProcessPlaces places(3, kLockstep, t0);
  places.reported(kAgent1, at(1000));
  ASSERT_EQ(places.ask(kAgent1, {"agent-1", 1}, at(4000)).verdict, RejoinVerdict::kAccept);
  // Never two live replacements: the second waits while the first may still be starting.
  const RejoinDecision waiting = places.ask(kAgent1, {"agent-1", 2}, at(4500));
  EXPECT_EQ(waiting.verdict, RejoinVerdict::kWait);
  EXPECT_NE(waiting.reason.find("replacement agent-1 was accepted 0.50 s ago"), std::string::npos)
      << waiting.reason;
  EXPECT_EQ(places.state(kAgent1, at(5999)), PlaceState::kReplacing);
  EXPECT_EQ(places.state(kAgent1, at(6000)), PlaceState::kLost) << "the first died";
  EXPECT_EQ(places.ask(kAgent1, {"agent-1", 2}, at(6000)).verdict, RejoinVerdict::kAccept);
  EXPECT_EQ(places.state(kAgent1, at(6000)), PlaceState::kReplacing);
  EXPECT_TRUE(places.reported(kAgent1, at(6100))) << "one restart: the second replacement's";
}

TEST(ProcessPlaces, UnderTheDeadlineClockAnAgentIsLostOnceTheChannelHasItOutAndItIsSilent) {
  ProcessPlaces places(3, kDeadline, t0);
  places.reported(kAgent1, at(1000));
  const ReplacementKey r{"agent-1", 3};
  EXPECT_EQ(places.ask(kAgent1, r, at(2500)).verdict, RejoinVerdict::kWait)
      << "silent for the lease, but the channel has not taken it out";
  places.set_departed(1, true);
  EXPECT_EQ(places.state(kAgent1, at(2600)), PlaceState::kLost);
  EXPECT_EQ(places.ask(kAgent1, r, at(2600)).verdict, RejoinVerdict::kAccept);
  // Its replacement reports before the channel takes it back: not lost, no second replacement.
  places.reported(kAgent1, at(2700));
  EXPECT_EQ(places.state(kAgent1, at(2800)), PlaceState::kInRun);
  EXPECT_EQ(places.ask(kAgent1, {"agent-1", 4}, at(2800)).verdict, RejoinVerdict::kWait);
}

TEST(ProcessPlaces, TheChannelsPlaceAndAnAgentsAreDecidedApart) {
  // The channel down and an agent lost while it is: both replacements are accepted once lost.
  ProcessPlaces places(3, kLockstep, t0);
  places.reported(kChannel, at(1000));
  places.reported(kAgent1, at(1500));
  EXPECT_EQ(places.ask(kChannel, {"channel", 1}, at(2000)).verdict, RejoinVerdict::kWait);
  EXPECT_EQ(places.ask(kAgent1, {"agent-1", 1}, at(2000)).verdict, RejoinVerdict::kWait);
  EXPECT_EQ(places.ask(kChannel, {"channel", 1}, at(3000)).verdict, RejoinVerdict::kAccept);
  EXPECT_EQ(places.state(kAgent1, at(3000)), PlaceState::kInRun);
  EXPECT_EQ(places.ask(kAgent1, {"agent-1", 1}, at(3500)).verdict, RejoinVerdict::kAccept);
}

TEST(ProcessPlaces, RefusalsUnderAbortForSilentAgentsAndForUnknownOnes) {
  ProcessPlaces abort(3, {false, 2.0, false}, t0);
  abort.reported(kAgent1, at(0));
  EXPECT_EQ(abort.ask(kAgent1, {"agent-1", 1}, at(5000)).verdict, RejoinVerdict::kRefuse);
  ProcessPlaces places(3, kLockstep, t0);
  const RejoinDecision never = places.ask(Place::of_agent(2), {"agent-2", 1}, at(5000));
  EXPECT_EQ(never.verdict, RejoinVerdict::kRefuse);
  EXPECT_NE(never.reason.find("reported nothing"), std::string::npos) << never.reason;
  const RejoinDecision unknown = places.ask(Place::of_agent(9), {"agent-9", 1}, at(5000));
  EXPECT_EQ(unknown.verdict, RejoinVerdict::kRefuse);
  EXPECT_NE(unknown.reason.find("agent 9 is not in this run (3 agents)"), std::string::npos)
      << unknown.reason;
}

}  // namespace
}  // namespace otaform::orchestrator
