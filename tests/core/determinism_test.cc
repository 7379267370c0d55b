/// The same seed gives the same run, a different seed a different one: a short run of the
/// paper's kind wired from core objects alone (the simulator's loop in miniature).

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "core/channel_model.h"
#include "core/channel_round.h"
#include "core/formation_agent.h"
#include "core/random_stream.h"
#include "core/schedule.h"
#include "core/swarm_run.h"
#include "test_constants.h"

namespace otaform::core {
namespace {

using testing::kN;
using testing::kPi;

RunSpec small_run(std::uint64_t seed) {
  RunSpec run;
  run.seed = seed;
  run.timing = TimingSpec{0.05, 0.2, 3.0};
  for (int i = 0; i < kN; ++i) {
    RandomStream position(seed, StreamPurpose::kInitialPosition, 0, static_cast<std::uint64_t>(i));
    RandomStream heading(seed, StreamPurpose::kInitialHeading, 0, static_cast<std::uint64_t>(i));
    RandomStream gain(seed, StreamPurpose::kGain, 0, static_cast<std::uint64_t>(i));
    AgentSpec agent;
    agent.id = i;
    agent.displacement = 5.0 * Vec2(std::cos(2 * kPi * i / kN), std::sin(2 * kPi * i / kN));
    agent.position = Vec2(position.uniform(-5.0, 5.0), position.uniform(-5.0, 5.0));
    agent.heading = heading.uniform(0.0, 2 * kPi);
    agent.dynamics = UnicycleParams{{-10.0 * std::log(gain.uniform(0.4, 1.0)), 0.0, 0.9}};
    run.agents.push_back(agent);
  }
  return run;
}

/// Every agent's state at every instant, flattened: the simulator's round driver
/// (core/swarm_run.h) around the one channel round (core/channel_round.h).
std::vector<double> run_trajectory(const RunSpec& run) {
  SwarmRun swarm(run);
  std::vector<double> trace;
  for (int k = 0; k < swarm.rounds(); ++k) {
    swarm.exchange(k);
    swarm.flow(k);
    for (const FormationAgent& agent : swarm.agents()) {
      for (int s = 0; s < agent.state().size(); ++s) trace.push_back(agent.state()(s));
    }
  }
  return trace;
}

TEST(Determinism, SameSeedGivesBitIdenticalRun) {
  const std::vector<double> a = run_trajectory(small_run(17));
  const std::vector<double> b = run_trajectory(small_run(17));

  ASSERT_FALSE(a.empty());
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) ASSERT_EQ(a[k], b[k]) << "entry " << k;
}

TEST(Determinism, DifferentSeedGivesDifferentRun) {
  const std::vector<double> a = run_trajectory(small_run(17));
  const std::vector<double> b = run_trajectory(small_run(18));

  EXPECT_NE(a, b);
}

TEST(Determinism, ChannelRealisationDoesNotDependOnCallOrder) {
  // Counter-based streams: drawing rounds backwards, or from a second model instance, gives the
  // same channels as drawing them forwards.
  const ChannelSpec spec;
  const SettingChannel forward(spec, kN, 99);
  const SettingChannel backward(spec, kN, 99);
  const std::vector<Vec2> positions(kN, Vec2::Zero());
  std::vector<ChannelRealisation> first(20);
  std::vector<ChannelRealisation> second(20);

  for (int k = 0; k < 20; ++k) forward.realise(k, positions, first[k]);
  for (int k = 19; k >= 0; --k) backward.realise(k, positions, second[k]);

  for (int k = 0; k < 20; ++k)
    EXPECT_EQ(Matrix(first[k].links()), Matrix(second[k].links())) << "round " << k;
}

TEST(Determinism, DifferentSeedGivesDifferentChannels) {
  const ChannelSpec spec;
  const SettingChannel a(spec, kN, 1);
  const SettingChannel b(spec, kN, 2);
  const std::vector<Vec2> positions(kN, Vec2::Zero());
  int different = 0;

  for (int k = 0; k < 20; ++k) {
    ChannelRealisation ra;
    ChannelRealisation rb;
    a.realise(k, positions, ra);
    b.realise(k, positions, rb);
    different += Matrix(ra.links()) != Matrix(rb.links());
  }

  EXPECT_EQ(different, 20);
}

}  // namespace
}  // namespace otaform::core
