#include "core/formation_agent.h"

#include <gtest/gtest.h>

#include <cmath>

namespace otaform::core {
namespace {

AgentSpec single_integrator_agent(double k) {
  AgentSpec spec;
  spec.id = 4;
  spec.displacement = Vec2(5.0, 0.0);
  spec.position = Vec2(1.0, 2.0);
  spec.heading = 0.3;
  spec.dynamics = SingleIntegratorParams{k};
  return spec;
}

TEST(FormationAgent, BroadcastIsShiftedPositionThenOne) {
  const FormationAgent agent(single_integrator_agent(1.0), IntegratorSpec{});

  const SlotVector b = agent.broadcast();

  EXPECT_EQ(b(0), 1.0 - 5.0);
  EXPECT_EQ(b(1), 2.0 - 0.0);
  EXPECT_EQ(b(kNormalizationSlot), 1.0);
  EXPECT_EQ(agent.shifted_position(), Vec2(-4.0, 2.0));
  EXPECT_EQ(agent.id(), 4);
}

TEST(FormationAgent, JumpSetsReferenceToDisplacementPlusZetaAndKeepsPosition) {
  FormationAgent agent(single_integrator_agent(1.0), IntegratorSpec{});

  agent.jump(Vec2(-1.0, 3.0));

  EXPECT_EQ(agent.reference(), Vec2(4.0, 3.0));
  EXPECT_EQ(agent.position(), Vec2(1.0, 2.0));
}

TEST(FormationAgent, ReceiveJumpsOnAValidAggregateAndHoldsOnAnInvalidOne) {
  FormationAgent agent(single_integrator_agent(1.0), IntegratorSpec{});
  Aggregate heard;
  heard.zeta = Vec2(-1.0, 3.0);
  heard.valid = true;
  Aggregate nothing;  // nu' = 0: nothing arrived
  nothing.zeta = Vec2(100.0, 100.0);

  EXPECT_TRUE(agent.receive(heard));
  EXPECT_EQ(agent.reference(), Vec2(4.0, 3.0));
  EXPECT_FALSE(agent.receive(nothing));
  EXPECT_EQ(agent.reference(), Vec2(4.0, 3.0));
}

TEST(FormationAgent, RestsAtInitialPositionBeforeFirstJump) {
  FormationAgent agent(single_integrator_agent(2.0), IntegratorSpec{});

  agent.flow(0.0, 0.5);

  EXPECT_EQ(agent.reference(), Vec2(1.0, 2.0));
  EXPECT_EQ(agent.position(), Vec2(1.0, 2.0));
}

TEST(FormationAgent, FlowTracksReferenceAlongClosedForm) {
  const double k = 2.0;
  FormationAgent agent(single_integrator_agent(k), IntegratorSpec{});
  agent.jump(Vec2(-1.0, 3.0));  // r = (4, 3)

  agent.flow(0.0, 0.5);

  const Vec2 expected = Vec2(4.0, 3.0) + std::exp(-k * 0.5) * (Vec2(1.0, 2.0) - Vec2(4.0, 3.0));
  EXPECT_LT((agent.position() - expected).norm(), 1e-12);
}

TEST(FormationAgent, UnicycleFlowMovesTowardReference) {
  AgentSpec spec = single_integrator_agent(1.0);
  spec.dynamics = UnicycleParams{{2.0, 0.0, 0.9}};
  FormationAgent agent(spec, IntegratorSpec{});
  agent.jump(Vec2(0.0, -4.0));  // r = (5, -4)
  const double before = (agent.position() - agent.reference()).norm();

  agent.flow(0.0, 1.0);

  const double after = (agent.position() - agent.reference()).norm();
  const auto bound = agent.system().bound();
  ASSERT_TRUE(bound.has_value());
  EXPECT_LT(after, before);
  EXPECT_LE(after, bound->C * std::exp(-bound->lambda) * before);
  EXPECT_NE(agent.heading(), 0.3);  // the unicycle turned
}

TEST(FormationAgent, HeadingFallsBackToInitialHeadingWhereStateHasNone) {
  const FormationAgent point(single_integrator_agent(1.0), IntegratorSpec{});
  AgentSpec spec = single_integrator_agent(1.0);
  spec.dynamics = DoubleIntegratorParams{1.0, 3.0};
  FormationAgent mass(spec, IntegratorSpec{});
  mass.jump(Vec2(-1.0, 3.0));  // r = (4, 3): accelerates along (3, 1)

  const double at_rest = mass.heading();
  mass.flow(0.0, 0.1);

  EXPECT_EQ(point.heading(), 0.3);
  EXPECT_EQ(at_rest, 0.3);
  EXPECT_NEAR(mass.heading(), std::atan2(1.0, 3.0), 1e-12);
}

TEST(FormationAgent, BuildsTheSystemItsSpecNames) {
  AgentSpec spec = single_integrator_agent(1.0);
  spec.dynamics = UnicycleParams{};

  const FormationAgent agent(spec, IntegratorSpec{});

  EXPECT_EQ(agent.system().name(), "unicycle");
  EXPECT_EQ(agent.state().size(), 3);
  EXPECT_EQ(agent.heading(), 0.3);
}

}  // namespace
}  // namespace otaform::core
