/// Geometric and switching topologies (core/topology.h), and Assumption 2 with L = 3.

#include <gtest/gtest.h>

#include <vector>

#include "core/channel_round.h"
#include "core/formation_agent.h"
#include "core/metrics.h"
#include "core/schedule.h"
#include "core/stochastic.h"
#include "core/swarm_run.h"
#include "core/topology.h"
#include "test_constants.h"

namespace otaform::core {
namespace {

using testing::kN;

TopologySpec switching(int period) {
  TopologySpec spec;
  spec.kind = TopologyKind::kSwitching;
  spec.period = period;
  return spec;
}

/// H_k of rounds 0..rounds-1 under the switching topology with uniform coefficients.
std::vector<Matrix> weights(const ChannelSpec& spec, int rounds) {
  const auto channel = make_channel_model(spec, kN, 13);
  std::vector<Matrix> h;
  for (int k = 0; k < rounds; ++k) {
    ChannelRealisation r;
    channel->realise(k, std::vector<Vec2>(kN, Vec2::Zero()), r);
    h.push_back(realised_weights(r, r.transmitted));
  }
  return h;
}

TEST(Topology, GeometricLinksAgentsWithinTheRadiusBothWays) {
  const std::vector<Vec2> p = {Vec2(0, 0), Vec2(1, 0), Vec2(2.5, 0), Vec2(0, 0.9)};
  const Matrix a = geometric_topology(p, 1.0);
  Matrix expected = Matrix::Identity(4, 4);
  expected(0, 1) = expected(1, 0) = 1.0;  // distance 1: on the radius
  expected(0, 3) = expected(3, 0) = 1.0;  // 0.9
  EXPECT_EQ(a, expected);                 // 1 - 3: 1.35, 1 - 2: 1.5
  TopologySpec spec;
  spec.kind = TopologyKind::kGeometric;
  spec.radius = 1.0;
  EXPECT_EQ(Matrix(draw_topology(spec, p, 1, 0)), expected);
  EXPECT_THROW(draw_topology(spec, 4, 1, 0), std::invalid_argument);
}

TEST(Topology, SwitchingGraphsAreDisconnectedButEveryThreeRoundsHoldEveryLink) {
  const TopologySpec spec = switching(3);
  for (int k = 0; k < 9; ++k) {
    EXPECT_FALSE(is_strongly_connected(switching_topology(spec, kN, k))) << "round " << k;
    const Matrix united = switching_topology(spec, kN, k) + switching_topology(spec, kN, k + 1) +
                          switching_topology(spec, kN, k + 2);
    EXPECT_TRUE((united.array() > 0.0).all()) << "window from round " << k;
  }
  EXPECT_EQ(Matrix(switching_topology(spec, kN, 4)), Matrix(switching_topology(spec, kN, 1)));
}

TEST(Topology, ExplicitSwitchingSequenceIsReplayedCyclically) {
  TopologySpec spec = switching(2);
  spec.sequence = {ring_topology(3), complete_topology(3)};
  EXPECT_EQ(Matrix(switching_topology(spec, 3, 0)), Matrix(ring_topology(3)));
  EXPECT_EQ(Matrix(switching_topology(spec, 3, 3)), Matrix(complete_topology(3)));
}

TEST(Assumption2, SwitchingWithLThreeMixesOnlyOverThreeRoundWindows) {
  ChannelSpec spec;
  spec.topology = switching(3);
  const std::vector<Matrix> h = weights(spec, 30);
  for (std::size_t k = 0; k + 3 <= h.size(); ++k) {
    EXPECT_EQ(tau1(h[k]), 1.0) << "single H_" << k;
    EXPECT_EQ(tau1(window_product(h, k, 2)), 1.0) << "2-window from " << k;
    const double mixed = tau1(window_product(h, k, 3));
    EXPECT_LT(mixed, 1.0) << "3-window from " << k;
    EXPECT_NEAR(tau1_overlap(window_product(h, k, 3)), mixed, 1e-12);
  }
}

TEST(Assumption2, RunUnderSwitchingTopologyWithLThreeConverges) {
  RunSpec run;
  run.seed = 5;
  run.timing = {0.5, 0.5, 40.0};
  run.channel.topology = switching(3);
  run.channel.coefficients = UniformCoefficients{0.1};
  for (int i = 0; i < kN; ++i) {
    AgentSpec agent;
    agent.id = i;
    agent.position = Vec2(3.0 * i - 7.0, (i % 2) * 4.0 - 2.0);
    agent.displacement = Vec2(std::cos(i * 1.047), std::sin(i * 1.047));
    agent.dynamics = SingleIntegratorParams{2.0};
    run.agents.push_back(agent);
  }
  SwarmRun swarm(run);
  auto mse = [&] {
    std::vector<Vec2> shifted;
    for (const auto& a : swarm.agents()) shifted.push_back(a.position() - a.displacement());
    return formation_mse(shifted);
  };
  const double start = mse();
  for (int k = 0; k < swarm.rounds(); ++k) {
    swarm.exchange(k);
    swarm.flow(k);
  }
  EXPECT_GT(start, 1.0);
  EXPECT_LT(mse(), 1e-4 * start);
}

}  // namespace
}  // namespace otaform::core
