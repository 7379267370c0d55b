#include "core/channel_round.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "core/channel_model.h"
#include "core/metrics.h"
#include "core/modulation.h"
#include "test_constants.h"

namespace otaform::core {
namespace {

using testing::kN;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

RoundInput input_at(double scale) {
  RoundInput in;
  for (int j = 0; j < kN; ++j) {
    const Vec2 p(scale * std::cos(j), scale * std::sin(2.0 * j));
    in.amplitudes.push_back(SlotVector(p.x(), p.y(), 1.0));
    in.positions.push_back(p);
  }
  return in;
}

/// input_at(scale) with transmitter j's broadcast absent.
RoundInput without(int j, double scale) {
  RoundInput in = input_at(scale);
  in.present.assign(kN, 1);
  in.present[static_cast<std::size_t>(j)] = 0;
  return in;
}

ChannelSpec node_to_node(ChannelSpec spec) {
  spec.protocol = Protocol::kNodeToNode;
  return spec;
}

TEST(ChannelRound, EveryoneHeardIsTheModelsRealisationSuperposed) {
  const ChannelSpec spec;  // the paper's: Erdos-Renyi p = 0.2, xi ~ U(0, 1]
  ChannelRound channel(spec, kN, 7);
  const auto model = make_channel_model(spec, kN, 7);
  const RoundInput in = input_at(3.0);
  for (int k = 0; k < 20; ++k) {
    RoundOutcome out;
    ChannelRealisation direct;
    std::vector<Aggregate> expected;

    channel.run(k, in, out);
    model->realise(k, in.positions, direct);
    superpose(direct, in.amplitudes, direct.transmitted, expected);

    ASSERT_EQ(out.aggregates.size(), static_cast<std::size_t>(kN));
    for (int i = 0; i < kN; ++i) {
      EXPECT_EQ(out.aggregates[i].nu, expected[i].nu) << "round " << k << " receiver " << i;
      EXPECT_EQ(out.aggregates[i].zeta, expected[i].zeta);
      EXPECT_TRUE(out.aggregates[i].valid);
    }
    EXPECT_EQ(Matrix(out.weights), Matrix(realised_weights(direct, direct.transmitted)));
    EXPECT_EQ(out.active_links, delivered_links(direct, direct.transmitted));
    EXPECT_EQ(out.slot_uses, kSlots);
    EXPECT_EQ(out.present_count, kN);
    EXPECT_TRUE(out.links.empty());
    EXPECT_LT(out.hull_excess, 1e-12);
  }
}

TEST(ChannelRound, NodeToNodeGivesTheSameAggregatesAndCountsTwoSlotsPerLink) {
  ChannelRound ota(ChannelSpec{}, kN, 11);
  ChannelRound n2n(node_to_node(ChannelSpec{}), kN, 11);
  const RoundInput in = input_at(2.0);
  for (int k = 0; k < 10; ++k) {
    RoundOutcome a;
    RoundOutcome b;

    ota.run(k, in, a);
    n2n.run(k, in, b);

    ASSERT_EQ(b.links.size(), static_cast<std::size_t>(kN));
    int messages = 0;
    for (int i = 0; i < kN; ++i) {
      EXPECT_EQ(a.aggregates[i].zeta, b.aggregates[i].zeta) << "round " << k << " receiver " << i;
      EXPECT_EQ(static_cast<int>(b.links[i].size()), b.aggregates[i].contributors);
      messages += static_cast<int>(b.links[i].size());
    }
    EXPECT_EQ(messages, b.contributors);
    EXPECT_EQ(b.active_links, a.active_links);
    EXPECT_EQ(b.slot_uses, round_transmissions(b.active_links).node_to_node);
    EXPECT_EQ(Matrix(a.weights), Matrix(b.weights));
  }
}

TEST(ChannelRound, AnAbsentTransmitterIsInNoSumNorInTheNormalizationSlot) {
  ChannelSpec spec;
  spec.topology.kind = TopologyKind::kComplete;  // everyone hears agent 2 when it is there
  ChannelRound channel(spec, kN, 3);
  RoundInput in = input_at(4.0);
  in.present.assign(kN, 1);
  in.present[2] = 0;
  RoundOutcome out;

  channel.run(0, in, out);

  EXPECT_EQ(out.present_count, kN - 1);
  EXPECT_EQ(out.transmitted[2], 0);
  ChannelRealisation silent = out.realisation;  // the same draw with agent 2 silent
  std::vector<char> sent(kN, 1);
  sent[2] = 0;
  std::vector<Aggregate> expected;
  superpose(silent, in.amplitudes, sent, expected);
  for (int i = 0; i < kN; ++i) {
    double normalization = 0.0;
    for (int j = 0; j < kN; ++j)
      normalization += j == 2 ? 0.0 : out.realisation.links().coeff(i, j);
    EXPECT_DOUBLE_EQ(out.aggregates[i].normalization(), normalization) << "receiver " << i;
    EXPECT_EQ(out.aggregates[i].nu, expected[i].nu);
    EXPECT_EQ(out.aggregates[i].contributors, kN - 1);  // all but agent 2 (agent 2: all but itself)
    EXPECT_EQ(out.weights.coeff(i, 2), 0.0);
  }
  // Agent 2 still receives what the others sent: a complete graph without its own term.
  EXPECT_TRUE(out.aggregates[2].valid);
  // Links from the absent transmitter carry nothing: n(n-1) less its n-1 outgoing links.
  EXPECT_EQ(out.active_links, kN * (kN - 1) - (kN - 1));
}

TEST(ChannelRound, WhatAnAbsentTransmitterWouldHaveSentIsNeverRead) {
  // A broadcast that missed its slot may be garbage (or absent altogether): NaN in its slots
  // and position changes nothing, with positions mattering (a geometric topology).
  ChannelSpec spec;
  spec.topology.kind = TopologyKind::kGeometric;
  spec.topology.radius = 3.0;
  ChannelRound clean(spec, kN, 5);
  ChannelRound dirty(spec, kN, 5);
  RoundInput in = input_at(2.5);
  in.present.assign(kN, 1);
  in.present[4] = 0;
  RoundInput garbage = in;
  garbage.amplitudes[4] = SlotVector(kNaN, kNaN, kNaN);
  garbage.positions[4] = Vec2(kNaN, 1e300);
  RoundOutcome a;
  RoundOutcome b;

  clean.run(0, in, a);
  dirty.run(0, garbage, b);

  EXPECT_EQ(Matrix(a.realisation.links()), Matrix(b.realisation.links()));
  EXPECT_EQ(Matrix(a.weights), Matrix(b.weights));
  for (int i = 0; i < kN; ++i) {
    EXPECT_EQ(a.aggregates[i].nu, b.aggregates[i].nu) << "receiver " << i;
    EXPECT_TRUE(b.aggregates[i].nu.allFinite());
  }
}

TEST(ChannelRound, AnAbsentTransmitterCountsWhereItLastBroadcast) {
  ChannelSpec spec;
  spec.topology.kind = TopologyKind::kGeometric;
  spec.topology.radius = 3.0;
  ChannelRound channel(spec, kN, 5);
  RoundInput first = input_at(2.5);
  RoundOutcome out;
  channel.run(0, first, out);
  RoundInput second = input_at(2.0);  // everyone moved
  second.present.assign(kN, 1);
  second.present[1] = 0;
  second.positions[1] = Vec2(100.0, 100.0);  // not read: agent 1 is absent
  RoundInput expected_positions = second;
  expected_positions.present.clear();
  expected_positions.positions[1] = first.positions[1];
  ChannelRound reference(spec, kN, 5);
  RoundOutcome expected;

  channel.run(1, second, out);
  reference.run(1, expected_positions, expected);

  EXPECT_EQ(Matrix(out.realisation.links()), Matrix(expected.realisation.links()));
}

TEST(ChannelRound, BeforeItsFirstBroadcastAnAbsentTransmitterCountsAtItsInitialPosition) {
  RunSpec run;
  run.seed = 9;
  run.channel.topology.kind = TopologyKind::kGeometric;
  run.channel.topology.radius = 1.5;
  for (int i = 0; i < kN; ++i) {
    AgentSpec agent;
    agent.id = i;
    agent.position = Vec2(static_cast<double>(i), 0.0);  // a line: neighbours 1 m apart
    run.agents.push_back(agent);
  }
  ChannelRound channel(run);
  RoundInput in = input_at(1.0);
  for (int i = 0; i < kN; ++i) in.positions[i] = run.agents[i].position;
  in.present.assign(kN, 1);
  in.present[0] = 0;
  in.positions[0] = Vec2(50.0, 50.0);
  RoundOutcome out;

  channel.run(0, in, out);

  EXPECT_GT(out.realisation.links().coeff(1, 0),
            0.0);  // agent 1 is within 1.5 m of agent 0's start
  EXPECT_EQ(out.realisation.links().coeff(2, 0), 0.0);
  EXPECT_EQ(out.weights.coeff(1, 0), 0.0);  // but agent 0 sent nothing
}

TEST(ChannelRound, CountsTheTimelineEventsOfTheRound) {
  ChannelSpec spec;
  ChannelEvent leave;
  leave.round = 3;
  leave.leave = {1};
  ChannelEvent join;
  join.round = 3;
  join.join = {2};
  spec.timeline = {leave, join};
  ChannelRound channel(spec, kN, 1);
  const RoundInput in = input_at(1.0);
  RoundOutcome out;

  channel.run(2, in, out);
  EXPECT_EQ(out.channel_events, 0);
  channel.run(3, in, out);
  EXPECT_EQ(out.channel_events, 2);
  EXPECT_EQ(out.transmitted[1], 0);       // out of the channel: no transmission
  EXPECT_FALSE(out.aggregates[1].valid);  // and no reception
  EXPECT_EQ(out.present_count, kN);       // although its broadcast was there
}

TEST(ChannelRound, AResetChangesTheRoundsFromItsEventOnOnly) {
  ChannelSpec base;
  ChannelRound channel(base, kN, 21);
  ChannelRound untouched(base, kN, 21);
  const RoundInput in = input_at(1.0);
  RoundOutcome a;
  RoundOutcome b;
  ChannelSpec injected = base;
  ChannelEvent complete;
  complete.round = 5;
  complete.topology = TopologySpec{};
  complete.topology->kind = TopologyKind::kComplete;
  injected.timeline.push_back(complete);

  channel.reset(injected);

  for (int k = 0; k < 5; ++k) {
    channel.run(k, in, a);
    untouched.run(k, in, b);
    EXPECT_EQ(Matrix(a.weights), Matrix(b.weights)) << "round " << k;
  }
  channel.run(5, in, a);
  EXPECT_EQ(a.active_links, kN * (kN - 1));
  EXPECT_EQ(a.channel_events, 1);
}

TEST(ChannelRound, ATransmitterLateByTheTimelineIsAbsentFromThatRoundOnly) {
  ChannelSpec recorded;  // what a deadline-mode deployment writes: agent 4 missed round 3's slot
  ChannelEvent late;
  late.round = 3;
  late.late = {4};
  recorded.timeline = {late};
  ChannelRound replay(recorded, kN, 9);
  ChannelRound live(ChannelSpec{}, kN, 9);  // the channel service, which closed the slot without it
  const RoundInput in = input_at(2.0);
  const RoundInput without_4 = without(4, 2.0);
  for (int k = 0; k < 6; ++k) {
    RoundOutcome a;
    RoundOutcome b;
    replay.run(k, in, a);
    live.run(k, k == 3 ? without_4 : in, b);
    for (int i = 0; i < kN; ++i) {
      EXPECT_EQ(a.aggregates[i].nu, b.aggregates[i].nu) << "round " << k << " receiver " << i;
    }
    EXPECT_EQ(Matrix(a.weights), Matrix(b.weights)) << "round " << k;
    EXPECT_EQ(a.late, b.late);
    EXPECT_EQ(a.late_count, k == 3 ? 1 : 0);
    EXPECT_EQ(a.late[4], k == 3 ? 1 : 0);
    EXPECT_EQ(a.transmitter_count, b.transmitter_count);
    EXPECT_EQ(a.channel_events, 0) << "a slot outcome is not a channel event";
  }
}

TEST(ChannelRound, AnAgentOutOfTheRunIsAbsentButNeverLate) {
  ChannelSpec spec;  // agent 4 leaves from round 2 and joins again from round 4
  spec.topology.kind = TopologyKind::kComplete;
  ChannelEvent leave;
  leave.round = 2;
  leave.leave = {4};
  ChannelEvent join;
  join.round = 4;
  join.join = {4};
  spec.timeline = {join, leave};  // in any order
  ChannelRound channel(spec, kN, 5);
  const RoundInput without_4 = without(4, 2.0);
  for (int k = 0; k < 6; ++k) {
    RoundOutcome out;
    channel.run(k, without_4, out);
    const bool in_run = k < 2 || k >= 4;
    EXPECT_EQ(out.late[4], in_run ? 1 : 0) << "round " << k;
    EXPECT_EQ(out.late_count, in_run ? 1 : 0) << "round " << k;
    EXPECT_EQ(out.present_count, kN - 1) << "round " << k;
    EXPECT_EQ(out.transmitted[4], 0) << "round " << k;
  }
  ChannelSpec recorded = spec;  // a recorded slot outcome naming it while out: not late either
  ChannelEvent late;
  late.round = 3;
  late.late = {4, 1};
  recorded.timeline.push_back(late);
  ChannelRound replay(recorded, kN, 5);
  RoundOutcome out;
  for (int k = 0; k <= 3; ++k) replay.run(k, input_at(2.0), out);
  EXPECT_EQ(out.late_count, 1);
  EXPECT_EQ(out.late[1], 1);
  EXPECT_EQ(out.late[4], 0);
  EXPECT_EQ(out.present_count, kN - 2);
}

TEST(ChannelRound, AHeldReceiverGetsAnInvalidAggregateAndTheMetricsOfWhatWasDelivered) {
  for (const bool n2n : {false, true}) {
    SCOPED_TRACE(n2n ? "node to node" : "over the air");
    ChannelSpec base;
    base.topology.kind = TopologyKind::kComplete;
    if (n2n) base = node_to_node(base);
    ChannelSpec recorded = base;
    ChannelEvent held;
    held.round = 1;
    held.held = {0, 5};
    recorded.timeline = {held};
    ChannelRound replay(recorded, kN, 4);
    ChannelRound live(base, kN, 4);
    const RoundInput in = input_at(1.5);
    RoundOutcome a;
    RoundOutcome b;
    for (int k = 0; k < 3; ++k) {
      replay.run(k, in, a);
      live.run(k, in, b);
      EXPECT_EQ(a.held_count, k == 1 ? 2 : 0);
      for (int i = 0; i < kN; ++i) {
        const bool is_held = k == 1 && (i == 0 || i == 5);
        EXPECT_EQ(a.aggregates[i].valid, !is_held) << "round " << k << " receiver " << i;
        EXPECT_EQ(a.held[i], is_held ? 1 : 0);
        if (n2n) {
          EXPECT_EQ(a.links[i].empty(), is_held);
        }
      }
      EXPECT_EQ(Matrix(a.weights), Matrix(b.weights));
      EXPECT_EQ(a.active_links, b.active_links);
      EXPECT_EQ(a.hull_excess, b.hull_excess);
      EXPECT_EQ(a.contributors, b.contributors);
      EXPECT_EQ(a.channel_events, 0);
    }
  }
}

/// The paper's channel with a radio of budget 3 over [-2, 2]^2 (input_at(1.5) stays inside).
ChannelSpec with_radio(ChannelSpec spec, double half_width = 2.0) {
  spec.radio = RadioSpec();
  spec.radio->power = 3.0;
  spec.radio->lo = Vec2::Constant(-half_width);
  spec.radio->hi = Vec2::Constant(half_width);
  return spec;
}

/// What the agents' radios send for input_at(scale)'s positions (displacements 0).
RoundInput powered_input(const ChannelSpec& spec, double scale) {
  RoundInput in = input_at(scale);
  const Modulation radio(spec.radio);
  for (int j = 0; j < kN; ++j) in.amplitudes[j] = radio.encode(in.positions[j]);
  return in;
}

TEST(ChannelRound, ARadioWithoutNoiseOrClippingGivesThePlainRoundsReferences) {
  const ChannelSpec plain;
  const ChannelSpec radio = with_radio(plain);
  ChannelRound a(plain, kN, 11);
  ChannelRound b(radio, kN, 11);
  for (int k = 0; k < 30; ++k) {
    RoundOutcome x, y;
    a.run(k, input_at(1.5), x);
    b.run(k, powered_input(radio, 1.5), y);
    EXPECT_EQ(Matrix(x.weights), Matrix(y.weights)) << "the radio changes no coefficient";
    EXPECT_EQ(x.active_links, y.active_links);
    EXPECT_EQ(y.clipped_count, 0);
    EXPECT_LE(y.hull_excess, 1e-12);
    for (int i = 0; i < kN; ++i) {
      EXPECT_LE((x.aggregates[i].zeta - y.aggregates[i].zeta).lpNorm<Eigen::Infinity>(), 1e-12);
    }
  }
}

TEST(ChannelRound, CountsTheComponentsEachTransmitterInTheSumsClipped) {
  // A range of half-width 1 around the origin: input_at(1.5) leaves it in some components.
  const ChannelSpec radio = with_radio(ChannelSpec(), 1.0);
  ChannelRound channel(radio, kN, 3);
  const RoundInput in = powered_input(radio, 1.5);
  RoundOutcome out;
  channel.run(0, in, out);
  int expected = 0;
  for (int j = 0; j < kN; ++j) {
    const int c = (std::abs(in.positions[j].x()) > 1.0) + (std::abs(in.positions[j].y()) > 1.0);
    EXPECT_EQ(out.clipped[j], c) << "transmitter " << j;
    expected += c;
  }
  EXPECT_GT(expected, 0) << "the example clips something";
  EXPECT_EQ(out.clipped_count, expected);
  // An absent transmitter is in no sum and clipped nothing.
  RoundInput absent = in;
  absent.present.assign(kN, 1);
  for (int j = 0; j < kN; ++j) {
    if (out.clipped[j] > 0) absent.present[j] = 0;
  }
  channel.run(1, absent, out);
  EXPECT_EQ(out.clipped_count, 0);
  // Without a radio nothing is counted, whatever the positions.
  ChannelRound plain(ChannelSpec(), kN, 3);
  plain.run(0, input_at(100.0), out);
  EXPECT_EQ(out.clipped_count, 0);
  EXPECT_EQ(out.clipped, std::vector<int>(kN, 0));
}

TEST(ChannelRound, ClippingIsCountedFromWhereEachAgentBroadcastLessItsDisplacement) {
  ChannelSpec radio = with_radio(ChannelSpec(), 1.0);
  std::vector<Vec2> displacements(kN, Vec2::Zero());
  displacements[2] = Vec2(10.0, 0.0);  // agent 2 at (10 + 0.5, 0): p~ = (0.5, 0), inside
  ChannelRound channel(radio, kN, 3, {}, displacements);
  RoundInput in = powered_input(radio, 0.1);
  in.positions[2] = Vec2(10.5, 0.0);
  RoundOutcome out;
  channel.run(0, in, out);
  EXPECT_EQ(out.clipped[2], 0);
  in.positions[2] = Vec2(12.0, 0.0);  // p~ = (2, 0): x clipped
  channel.run(1, in, out);
  EXPECT_EQ(out.clipped[2], 1);
}

TEST(ChannelRound, HalfDuplexRoundsUseThreeSlotsPerGroup) {
  ChannelSpec spec;
  spec.duplex.groups = 3;
  ChannelRound channel(spec, kN, 2);
  RoundOutcome out;
  channel.run(0, input_at(1.0), out);
  EXPECT_EQ(out.slot_uses, 3 * kSlots);
  EXPECT_EQ(out.realisation.groups.size(), static_cast<std::size_t>(kN));
  EXPECT_EQ(round_transmissions(out.active_links, 3).ota, 9);
  spec.protocol = Protocol::kNodeToNode;  // (config refuses duplex here; the count stays 2/link)
  ChannelRound links(spec, kN, 2);
  links.run(0, input_at(1.0), out);
  EXPECT_EQ(out.slot_uses, 2 * out.active_links);
}

TEST(ChannelRound, ReceiversWhoseNormalizationSumIsNotPositiveAreCounted) {
  // Noise at -20 dB against the budget: sigma = 100 P, so nu' <= 0 in about half the rounds.
  ChannelSpec spec = with_radio(ChannelSpec(), 2.0);
  spec.impairments.noise = true;
  spec.impairments.snr_db = -20.0;
  ChannelRound channel(spec, kN, 5);
  const RoundInput in = powered_input(spec, 1.5);
  int counted = 0;
  for (int k = 0; k < 40; ++k) {
    RoundOutcome out;
    channel.run(k, in, out);
    int invalid = 0;
    for (int i = 0; i < kN; ++i) {
      const bool bad = !(out.aggregates[i].normalization() > 0.0);
      EXPECT_EQ(out.unnormalized[i], bad ? 1 : 0) << "round " << k << " receiver " << i;
      EXPECT_EQ(out.aggregates[i].valid, !bad);
      invalid += bad;
    }
    EXPECT_EQ(out.unnormalized_count, invalid);
    counted += invalid;
  }
  EXPECT_GT(counted, 40) << "about half of 240 receptions";
  EXPECT_LT(counted, 200);
}

TEST(ChannelRound, AReceiverOutOfTheRunIsNotCountedUnnormalized) {
  ChannelSpec spec;
  ChannelEvent leave;
  leave.round = 0;
  leave.leave = {4};
  spec.timeline = {leave};
  ChannelRound channel(spec, kN, 5);
  RoundOutcome out;
  channel.run(0, input_at(1.0), out);
  EXPECT_FALSE(out.aggregates[4].valid);
  EXPECT_EQ(out.unnormalized[4], 0);
  EXPECT_EQ(out.unnormalized_count, 0);
}

TEST(ChannelRound, RefusesAnInputOfTheWrongSize) {
  ChannelRound channel(ChannelSpec{}, kN, 1);
  RoundInput in = input_at(1.0);
  in.amplitudes.pop_back();
  RoundOutcome out;

  EXPECT_THROW(channel.run(0, in, out), std::invalid_argument);
  in = input_at(1.0);
  in.present.assign(kN - 1, 1);
  EXPECT_THROW(channel.run(0, in, out), std::invalid_argument);
  EXPECT_THROW(ChannelRound(ChannelSpec{}, kN, 1, std::vector<Vec2>(2)), std::invalid_argument);
  EXPECT_THROW(ChannelRound(ChannelSpec{}, kN, 1, {}, std::vector<Vec2>(3)), std::invalid_argument);
}

}  // namespace
}  // namespace otaform::core
