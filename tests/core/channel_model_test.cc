#include "core/channel_model.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <stdexcept>
#include <vector>

#include "core/topology.h"
#include "test_constants.h"

namespace otaform::core {
namespace {

using testing::kN;

ChannelSpec paper_channel(double xi_min) {
  ChannelSpec spec;
  spec.topology.kind = TopologyKind::kErdosRenyi;
  spec.topology.edge_probability = 0.2;
  spec.coefficients = UniformCoefficients{xi_min};
  return spec;
}

const std::vector<Vec2> kPositions(kN, Vec2::Zero());

ChannelSpec trace_spec(std::shared_ptr<const CoefficientTrace> trace) {
  ChannelSpec spec;
  spec.coefficients = TraceCoefficients{"", std::move(trace)};
  return spec;
}

/// Three agents, two rounds; round 1 is the one computed by hand below.
std::shared_ptr<const CoefficientTrace> hand_trace() {
  auto trace = std::make_shared<CoefficientTrace>();
  trace->n = 3;
  trace->rounds.push_back(Matrix::Identity(3, 3));
  Matrix xi(3, 3);
  xi << 1.0, 0.5, 0.0,  //
      0.0, 0.5, 0.5,    //
      0.25, 0.0, 0.75;
  trace->rounds.push_back(xi);
  return trace;
}

TEST(ChannelModel, UniformCoefficientsLieInRangeOnLinksAndVanishOffLinks) {
  for (double xi_min : {0.0, 0.3}) {
    const ChannelSpec spec = paper_channel(xi_min);
    const SettingChannel channel(spec, kN, 77);
    for (int round = 0; round < 50; ++round) {
      ChannelRealisation out;

      channel.realise(round, kPositions, out);

      const Matrix graph = draw_topology(spec.topology, kN, 77, round);
      ASSERT_EQ(out.size(), kN);
      for (int i = 0; i < kN; ++i) {
        for (int j = 0; j < kN; ++j) {
          const double xi = out.links().coeff(i, j);
          if (graph(i, j) != 0.0) {
            EXPECT_GT(xi, xi_min) << "round " << round << " (" << i << ", " << j << ")";
            EXPECT_LE(xi, 1.0) << "round " << round << " (" << i << ", " << j << ")";
          } else {
            EXPECT_EQ(xi, 0.0) << "round " << round << " (" << i << ", " << j << ")";
          }
        }
      }
    }
  }
}

TEST(ChannelModel, UniformCoefficientsAreEqualInAllSlotsWithoutNoise) {
  const SettingChannel channel(paper_channel(0.0), kN, 3);
  ChannelRealisation out;
  out.noise = Matrix::Ones(kN, kSlots);  // stale noise from a previous use must be cleared

  channel.realise(4, kPositions, out);

  for (int s = 0; s < kSlots; ++s)
    EXPECT_EQ(Matrix(out.xi[s]), Matrix(out.links())) << "slot " << s;
  EXPECT_EQ(out.noise.size(), 0);
}

TEST(ChannelModel, UniformCoefficientsSpreadOverTheirRange) {
  // xi ~ U(0.3, 1]: mean 0.65 over the ~16 links (self-loops included) of each of 300 rounds.
  const SettingChannel channel(paper_channel(0.3), kN, 5);
  double sum = 0.0;
  int count = 0;
  for (int round = 0; round < 300; ++round) {
    ChannelRealisation out;
    channel.realise(round, kPositions, out);
    for (int i = 0; i < kN; ++i) {
      for (int j = 0; j < kN; ++j) {
        if (out.links().coeff(i, j) == 0.0) continue;
        sum += out.links().coeff(i, j);
        ++count;
      }
    }
  }
  // Standard error 0.7 / sqrt(12 * count) < 0.003 for count > 4000.
  ASSERT_GT(count, 4000);
  EXPECT_NEAR(sum / count, 0.65, 0.015);
}

TEST(ChannelModel, UniformCoefficientsAreDrawnPerLink) {
  // i.i.d. per link: within a round no two links share a value, and xi_ij is not xi_ji.
  ChannelSpec spec = paper_channel(0.0);
  spec.topology.kind = TopologyKind::kComplete;
  const SettingChannel channel(spec, kN, 6);
  for (int round = 0; round < 20; ++round) {
    ChannelRealisation out;

    channel.realise(round, kPositions, out);

    const Matrix links = out.links();
    std::vector<double> values(links.data(), links.data() + links.size());
    std::sort(values.begin(), values.end());
    EXPECT_EQ(std::adjacent_find(values.begin(), values.end()), values.end()) << "round " << round;
  }
}

TEST(ChannelModel, TraceReplayReproducesHandComputedRound) {
  const SettingChannel channel(trace_spec(hand_trace()), 3, 1);
  ChannelRealisation realisation;
  const std::vector<SlotVector> broadcasts = {SlotVector(0.0, 0.0, 1.0), SlotVector(3.0, 0.0, 1.0),
                                              SlotVector(0.0, 6.0, 1.0)};
  std::vector<Aggregate> out;

  channel.realise(1, std::vector<Vec2>(3, Vec2::Zero()), realisation);
  superpose(realisation, broadcasts, std::vector<char>(3, 1), out);

  // Receiver 0: (1 (0,0) + 0.5 (3,0)) / 1.5 = (1, 0).
  // Receiver 1: (0.5 (3,0) + 0.5 (0,6)) / 1 = (1.5, 3).
  // Receiver 2: (0.25 (0,0) + 0.75 (0,6)) / 1 = (0, 4.5).
  ASSERT_EQ(out.size(), 3u);
  EXPECT_DOUBLE_EQ(out[0].normalization(), 1.5);
  EXPECT_DOUBLE_EQ(out[0].zeta.x(), 1.0);
  EXPECT_DOUBLE_EQ(out[0].zeta.y(), 0.0);
  EXPECT_DOUBLE_EQ(out[1].normalization(), 1.0);
  EXPECT_DOUBLE_EQ(out[1].zeta.x(), 1.5);
  EXPECT_DOUBLE_EQ(out[1].zeta.y(), 3.0);
  EXPECT_DOUBLE_EQ(out[2].normalization(), 1.0);
  EXPECT_DOUBLE_EQ(out[2].zeta.x(), 0.0);
  EXPECT_DOUBLE_EQ(out[2].zeta.y(), 4.5);
  EXPECT_EQ(out[0].contributors, 2);
  for (int s = 0; s < kSlots; ++s) EXPECT_EQ(Matrix(realisation.xi[s]), hand_trace()->rounds[1]);
}

TEST(ChannelModel, RoundPastTraceThrowsOutOfRange) {
  const SettingChannel channel(trace_spec(hand_trace()), 3, 1);
  ChannelRealisation out;
  const std::vector<Vec2> positions(3, Vec2::Zero());

  EXPECT_NO_THROW(channel.realise(1, positions, out));
  EXPECT_THROW(channel.realise(2, positions, out), std::out_of_range);
  EXPECT_THROW(channel.realise(-1, positions, out), std::out_of_range);
}

TEST(ChannelModel, TraceChannelWithoutTraceIsRejected) {
  EXPECT_THROW(SettingChannel(trace_spec(nullptr), 3, 1), std::invalid_argument);
}

TEST(ChannelModel, FactoryModelReplaysTracesAndDrawsTheRest) {
  const auto uniform = make_channel_model(paper_channel(0.0), kN, 1);
  const auto replay = make_channel_model(trace_spec(hand_trace()), 3, 1);
  ChannelRealisation drawn;
  ChannelRealisation replayed;
  ChannelRealisation direct;

  uniform->realise(2, kPositions, drawn);
  replay->realise(1, std::vector<Vec2>(3, Vec2::Zero()), replayed);
  SettingChannel(paper_channel(0.0), kN, 1).realise(2, kPositions, direct);

  EXPECT_EQ(Matrix(replayed.links()), hand_trace()->rounds[1]);
  EXPECT_EQ(Matrix(drawn.links()), Matrix(direct.links()));
  EXPECT_EQ(drawn.transmitted, std::vector<char>(kN, 1));
}

TEST(ChannelModel, CompleteTopologyGivesEveryLinkACoefficient) {
  ChannelSpec spec = paper_channel(0.0);
  spec.topology.kind = TopologyKind::kComplete;
  const SettingChannel channel(spec, kN, 8);
  ChannelRealisation out;

  channel.realise(0, kPositions, out);

  EXPECT_TRUE((Matrix(out.links()).array() > 0.0).all());
}

}  // namespace
}  // namespace otaform::core
