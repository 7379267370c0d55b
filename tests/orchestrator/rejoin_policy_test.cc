#include "orchestrator/rejoin_policy.h"

#include <gtest/gtest.h>

namespace otaform::orchestrator {
namespace {

RejoinFacts continuing(double silent_s, double lease_s = 2.0) {
  RejoinFacts f;
  f.continue_on_fault = true;
  f.lease_s = lease_s;
  f.silent_s = silent_s;
  return f;
}

TEST(ChannelRejoin, AReplacementThatComesWithinTheLeaseWaitsForIt) {
  // kill -9 of the channel, a supervisor's restart 0.3 s later: it was refused, the run failed.
  const RejoinDecision early = decide_channel_rejoin(continuing(0.3));
  EXPECT_EQ(early.verdict, RejoinVerdict::kWait);
  EXPECT_EQ(early.reason,
            "the channel service reported 0.30 s ago: waiting for its lease of 2 s to run out");
  EXPECT_EQ(decide_channel_rejoin(continuing(2.0)).verdict, RejoinVerdict::kAccept);
  EXPECT_EQ(decide_channel_rejoin(continuing(9.0)).verdict, RejoinVerdict::kAccept);
}

TEST(ChannelRejoin, AChannelThatReportsAfterTheRejoinAskedIsNotReplaced) {
  RejoinFacts alive = continuing(0.05);
  alive.reported_since_asked = true;
  const RejoinDecision d = decide_channel_rejoin(alive);
  EXPECT_EQ(d.verdict, RejoinVerdict::kRefuse);
  EXPECT_EQ(d.reason,
            "the channel service reported 0.05 s ago, after this rejoin asked: it is not lost");
}

TEST(ChannelRejoin, UnderAbortNothingIsReplaced) {
  RejoinFacts abort = continuing(30.0);
  abort.continue_on_fault = false;
  EXPECT_EQ(decide_channel_rejoin(abort).verdict, RejoinVerdict::kRefuse);
}

AgentRejoinFacts agent(double silent_s, bool deadline, bool departed) {
  AgentRejoinFacts f;
  static_cast<RejoinFacts&>(f) = continuing(silent_s, 1.0);
  f.agent = 4;
  f.reported = true;
  f.deadline = deadline;
  f.departed = departed;
  return f;
}

TEST(AgentRejoin, LockstepWaitsForTheLeaseThenTakesItBack) {
  const RejoinDecision early = decide_agent_rejoin(agent(0.4, false, false));
  EXPECT_EQ(early.verdict, RejoinVerdict::kWait);
  EXPECT_EQ(early.reason,
            "agent 4 reported 0.40 s ago: waiting for the agent lease of 1 s to run out");
  EXPECT_EQ(decide_agent_rejoin(agent(1.5, false, false)).verdict, RejoinVerdict::kAccept);
}

TEST(AgentRejoin, DeadlineWaitsUntilTheChannelHasTakenTheAgentOut) {
  // An agent killed while the channel service was down: its replacement was refused ("agent 4 is
  // in the run") and the agent counted late every round.
  const RejoinDecision in_run = decide_agent_rejoin(agent(30.0, true, false));
  EXPECT_EQ(in_run.verdict, RejoinVerdict::kWait);
  EXPECT_EQ(in_run.reason,
            "agent 4 is still in the run: waiting for the channel to take it out (no broadcast "
            "for the agent lease of 1 s)");
  EXPECT_EQ(decide_agent_rejoin(agent(30.0, true, true)).verdict, RejoinVerdict::kAccept);
}

TEST(AgentRejoin, AnAgentThatReportsAfterTheRejoinAskedOrNeverReportedIsRefused) {
  AgentRejoinFacts alive = agent(0.1, true, false);
  alive.reported_since_asked = true;
  const RejoinDecision d = decide_agent_rejoin(alive);
  EXPECT_EQ(d.verdict, RejoinVerdict::kRefuse);
  EXPECT_EQ(d.reason,
            "agent 4 reported 0.10 s ago, after this rejoin asked: its process is not lost");
  AgentRejoinFacts none = agent(5.0, false, false);
  none.reported = false;
  EXPECT_EQ(decide_agent_rejoin(none).reason, "agent 4 has reported nothing in this run yet");
  AgentRejoinFacts abort = agent(5.0, false, false);
  abort.continue_on_fault = false;
  EXPECT_EQ(decide_agent_rejoin(abort).verdict, RejoinVerdict::kRefuse);
}

}  // namespace
}  // namespace otaform::orchestrator
