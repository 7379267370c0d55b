#include "core/formation_agent.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "core/dynamics_models.h"
#include "core/wmac.h"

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

TEST(FormationAgent, RestoreSetsStatePositionAndReferenceExactly) {
  AgentSpec spec = single_integrator_agent(1.0);
  spec.dynamics = UnicycleParams{{2.0, 0.0, 0.9}};
  FormationAgent agent(spec, IntegratorSpec{});
  agent.jump(Vec2(0.0, -4.0));
  agent.flow(0.0, 0.3);
  State x(3);
  x << 0.1 + 0.2, -1e-300, 7.0 / 3.0;
  const Vec2 reference(1.0 / 3.0, -2.5e17);

  agent.restore(x, reference);

  EXPECT_EQ(agent.state(), x);
  EXPECT_EQ(agent.position(), Vec2(0.1 + 0.2, -1e-300));
  EXPECT_EQ(agent.heading(), 7.0 / 3.0);
  EXPECT_EQ(agent.reference(), reference);
}

TEST(FormationAgent, RestoreOfAStateOfAnotherSizeThrowsNamingBothSizes) {
  AgentSpec spec = single_integrator_agent(1.0);
  spec.dynamics = DoubleIntegratorParams{1.0, 3.0};
  FormationAgent agent(spec, IntegratorSpec{});
  const State before = agent.state();

  try {
    agent.restore(State::Zero(3), Vec2::Zero());
    FAIL() << "a 3-state restored into a double integrator";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "FormationAgent::restore: agent 4 (double_integrator) state size mismatch, "
                 "expecting 4 is 3");
  }
  EXPECT_EQ(agent.state(), before);
}

template <class P, class = void>
struct HasHeadwayLaw : std::false_type {};
template <class P>
struct HasHeadwayLaw<P, std::void_t<decltype(std::declval<P&>().law)>> : std::true_type {};

/// An agent of platform `params` (defaults, with the headway law's mu != 0 where it has one) at
/// an awkward pose, hearing only itself through fading h (its partner is silent this round):
/// zeta = (h p~) / h is p~ up to round-off, and the agent must rest exactly for a whole period.
/// An agent of platform `Params` (defaults, with the headway law's mu != 0 where it has one) at
/// an awkward pose.
template <class Params>
AgentSpec awkward_agent() {
  AgentSpec spec;
  spec.id = 0;
  spec.displacement = Vec2(5.1, -2.9);
  spec.position = Vec2(1.3, 0.7);
  spec.heading = 0.4;
  Params params{};
  if constexpr (HasHeadwayLaw<Params>::value) params.law.mu = 0.5;
  spec.dynamics = params;
  return spec;
}

template <class Params>
void expect_rest_when_it_hears_only_itself(double h) {
  const AgentSpec spec = awkward_agent<Params>();
  FormationAgent agent(spec, IntegratorSpec{});
  AgentSpec partner = spec;
  partner.id = 1;
  partner.position = Vec2(-3.0, 4.0);
  const FormationAgent other(partner, IntegratorSpec{});
  ChannelRealisation channel;
  Matrix xi(2, 2);
  xi << h, 0.8, 0.6, 1.0;
  channel.set_all_slots(xi);
  std::vector<Aggregate> out;
  superpose(channel, {agent.broadcast(), other.broadcast()}, {1, 0}, out);
  ASSERT_TRUE(out[0].valid);
  ASSERT_EQ(out[0].contributors, 1);
  const Vec2 p = agent.position();
  const double heading = agent.heading();

  ASSERT_TRUE(agent.receive(out[0]));
  agent.flow(0.0, 1.0);

  EXPECT_EQ(agent.reference(), p) << "h = " << h;
  EXPECT_EQ(agent.position(), p) << "h = " << h;
  EXPECT_EQ(agent.heading(), heading) << "h = " << h << ": it turned in place";
}

template <std::size_t... I>
void expect_every_platform_rests(double h, std::index_sequence<I...>) {
  (expect_rest_when_it_hears_only_itself<std::variant_alternative_t<I, DynamicsSpec>>(h), ...);
}

TEST(FormationAgent, EveryPlatformRestsWhenItHearsOnlyItself) {
  // Every entry of the dynamics table: a new platform is covered without touching this test.
  for (const double h : {0.37, 1.9, 0.113, 3.0e-3, 7.77}) {
    expect_every_platform_rests(h, std::make_index_sequence<std::variant_size_v<DynamicsSpec>>());
  }
}

/// expect_rest_when_it_hears_only_itself through a radio and under half duplex: the decoding's
/// round-off is at the range's magnitude, so a large range must not make a lone agent move.
template <class Params>
void expect_rest_through_a_radio(double half_width, int groups) {
  const AgentSpec spec = awkward_agent<Params>();
  RadioSpec radio;
  radio.power = 0.37;
  radio.lo = Vec2(-half_width, -0.3 * half_width);
  radio.hi = Vec2(0.7 * half_width, half_width);
  const Modulation m(radio);
  FormationAgent agent(spec, IntegratorSpec{}, m);
  ChannelRealisation channel;
  Matrix xi(2, 2);
  xi << 0.37, 0.8, 0.6, 1.0;
  channel.set_all_slots(xi);
  if (groups > 1) {
    channel.groups = {0, 0};  // nobody else of another group: it hears only itself, locally
    channel.self_weight = 1.7;
  }
  std::vector<Aggregate> out;
  superpose(channel, {agent.broadcast(), agent.broadcast()}, {1, 0}, m, out);
  ASSERT_TRUE(out[0].valid);
  const Vec2 p = agent.position();
  const double heading = agent.heading();

  ASSERT_TRUE(agent.receive(out[0]));
  agent.flow(0.0, 1.0);

  EXPECT_EQ(agent.reference(), p) << "range " << half_width << " groups " << groups;
  EXPECT_EQ(agent.position(), p);
  EXPECT_EQ(agent.heading(), heading);
}

template <std::size_t... I>
void expect_every_platform_rests_through_a_radio(double half_width, int groups,
                                                 std::index_sequence<I...>) {
  (expect_rest_through_a_radio<std::variant_alternative_t<I, DynamicsSpec>>(half_width, groups),
   ...);
}

TEST(FormationAgent, EveryPlatformRestsWhenItHearsOnlyItselfThroughARadioOfAnyRange) {
  for (const double half_width : {10.0, 1e4, 3.7e7}) {
    for (const int groups : {1, 2}) {
      expect_every_platform_rests_through_a_radio(
          half_width, groups, std::make_index_sequence<std::variant_size_v<DynamicsSpec>>());
    }
  }
}

TEST(FormationAgent, ARadioAgentBroadcastsThePowersOfItsShiftedPosition) {
  RadioSpec radio;
  radio.power = 2.0;
  radio.lo = Vec2(-10, -10);
  radio.hi = Vec2(10, 10);
  const FormationAgent agent(single_integrator_agent(1.0), IntegratorSpec{}, Modulation(radio));
  EXPECT_EQ(agent.broadcast(), Modulation(radio).encode(agent.shifted_position()));
  EXPECT_EQ(agent.broadcast()(kNormalizationSlot), 2.0);
}

TEST(FormationAgent, AReferenceBeyondRoundOffIsKeptAsComputed) {
  // 1e-9 m away is a real target, not round-off: the jump keeps it and the agent moves.
  FormationAgent agent(single_integrator_agent(1.0), IntegratorSpec{});
  const Vec2 zeta = agent.shifted_position() + Vec2(1e-9, 0.0);

  agent.jump(zeta);
  agent.flow(0.0, 1.0);

  EXPECT_EQ(agent.reference(), agent.displacement() + zeta);
  EXPECT_NE(agent.position(), Vec2(1.0, 2.0));
}

}  // namespace
}  // namespace otaform::core
