// The simulator's round driver (core/swarm_run.h): exchange then flow, round by round, the
// timeline's restores applied at the start of their round.
#include "core/swarm_run.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace otaform::core {
namespace {

/// Three single integrators on a line, T = 0.1, horizon 1 (10 rounds), complete graph.
RunSpec line_run() {
  RunSpec run;
  run.seed = 4;
  run.timing = TimingSpec{0.1, 0.1, 1.0};
  run.channel.topology.kind = TopologyKind::kComplete;
  for (int i = 0; i < 3; ++i) {
    AgentSpec agent;
    agent.id = i;
    agent.position = Vec2(3.0 * i, 0.0);
    agent.dynamics = SingleIntegratorParams{2.0};
    run.agents.push_back(agent);
  }
  return run;
}

TEST(SwarmRun, ExchangeJumpsEveryReferenceAndFlowMovesTheAgentsToTheNextInstant) {
  SwarmRun swarm(line_run());
  ASSERT_EQ(swarm.rounds(), 10);
  const Vec2 before = swarm.agents()[0].position();

  const RoundOutcome& round = swarm.exchange(0);

  ASSERT_EQ(round.aggregates.size(), 3U);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_TRUE(round.aggregates[i].valid);
    // The jump: r_i = d_i + zeta_i (d = 0 here), a convex combination of the positions.
    EXPECT_EQ(swarm.agents()[i].reference(), round.aggregates[i].zeta);
  }
  EXPECT_EQ(swarm.agents()[0].position(), before);  // positions do not jump
  swarm.flow(0);
  EXPECT_GT(swarm.agents()[0].position().x(), before.x());  // toward the others
  EXPECT_LT(swarm.agents()[2].position().x(), 6.0);
}

/// line_run() with a timeline restore of `agent` to `state` at round `round`.
RunSpec restored_run(int round, int agent, const State& state) {
  RunSpec run = line_run();
  ChannelEvent event;
  event.round = round;
  StateRestore restore;
  restore.agent = agent;
  restore.state = state;
  restore.reference = Vec2(40.0, 40.0);
  event.restore = {restore};
  run.channel.timeline = {event};
  return run;
}

TEST(SwarmRun, ARestoreSetsItsAgentsStateBeforeItsRoundsBroadcast) {
  SwarmRun swarm(restored_run(3, 1, State::Constant(2, 40.0)));
  for (int k = 0; k < 3; ++k) {
    swarm.exchange(k);
    swarm.flow(k);
  }
  ASSERT_LT(swarm.agents()[1].position().norm(), 10.0);

  swarm.exchange(3);

  EXPECT_EQ(swarm.agents()[1].position(), Vec2(40.0, 40.0));
  // Agent 0 heard agent 1 at (40, 40): its reference left the line y = 0 every agent was on.
  EXPECT_GT(swarm.agents()[0].reference().y(), 0.0);
}

TEST(SwarmRun, ARestoreOfAnAgentOutsideTheSwarmOrOfAnotherSizeIsRefusedBeforeAnyRound) {
  EXPECT_THROW(SwarmRun{restored_run(2, 3, State::Zero(2))}, std::invalid_argument);
  try {
    SwarmRun swarm(restored_run(2, 2, State::Zero(3)));
    FAIL() << "a state of 3 values for a single integrator was taken";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("state size mismatch, expecting 2 is 3"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace otaform::core
