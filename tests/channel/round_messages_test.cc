#include "channel/round_messages.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "idl/sparse_weights.h"

namespace otaform::channel {
namespace {

idl::TickMsg tick_of(std::uint32_t run, std::uint32_t round) {
  idl::TickMsg tick;
  tick.run = run;
  tick.round = round;
  tick.t = 0.1 * round;
  tick.t_next = 0.1 * (round + 1);
  return tick;
}

/// A round of n agents in which nobody is late, held or unnormalized, each receiver's aggregate
/// its id in every slot.
core::RoundOutcome outcome_of(int n) {
  core::RoundOutcome outcome;
  outcome.aggregates.resize(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    auto& a = outcome.aggregates[static_cast<std::size_t>(i)];
    a.nu = core::SlotVector::Constant(i + 1.0);
    a.zeta = core::Vec2::Constant(1.0);
    a.contributors = i;
    a.valid = i != 2;
  }
  outcome.links.resize(static_cast<std::size_t>(n));
  outcome.late.assign(static_cast<std::size_t>(n), 0);
  outcome.held.assign(static_cast<std::size_t>(n), 0);
  outcome.unnormalized.assign(static_cast<std::size_t>(n), 0);
  outcome.clipped.assign(static_cast<std::size_t>(n), 0);
  outcome.weights = core::sparse_of(core::Matrix::Identity(n, n));
  return outcome;
}

TEST(RoundInput, ABroadcastNotInAtTheCloseIsAbsent) {
  std::vector<std::optional<idl::BroadcastMsg>> broadcasts(3);
  broadcasts[0] = idl::BroadcastMsg{};
  broadcasts[0]->slots = core::SlotVector(1.0, 2.0, 1.0);
  broadcasts[0]->position = core::Vec2(5.0, 6.0);
  broadcasts[2] = idl::BroadcastMsg{};
  broadcasts[2]->slots = core::SlotVector(-1.0, 0.5, 1.0);

  const core::RoundInput input = round_input(broadcasts);

  EXPECT_EQ(input.present, (std::vector<char>{1, 0, 1}));
  EXPECT_EQ(input.amplitudes[0], core::SlotVector(1.0, 2.0, 1.0));
  EXPECT_EQ(input.positions[0], core::Vec2(5.0, 6.0));
  EXPECT_EQ(input.amplitudes[1], core::SlotVector::Zero());
  EXPECT_EQ(input.amplitudes[2], core::SlotVector(-1.0, 0.5, 1.0));
}

TEST(LinkMessages, OnePerDecodedLinkAndOneOfWeightZeroForAReceiverThatDecodedNothing) {
  core::RoundOutcome outcome = outcome_of(2);
  outcome.links[0] = {{0, core::SlotVector(1.0, 2.0, 1.0), 0.5},
                      {1, core::SlotVector(3.0, 4.0, 1.0), 0.25}};

  const auto messages = link_messages(tick_of(1, 7), outcome, 2);

  ASSERT_EQ(messages.size(), 3U);
  for (const auto& m : messages) {
    EXPECT_EQ(m.run, 1U);
    EXPECT_EQ(m.round, 7U);
    EXPECT_DOUBLE_EQ(m.t, 0.7);
    EXPECT_DOUBLE_EQ(m.t_next, 0.8);
  }
  EXPECT_EQ(messages[0].receiver, 0);
  EXPECT_EQ(messages[1].transmitter, 1);
  EXPECT_EQ(messages[1].value, core::Vec2(3.0, 4.0));
  EXPECT_EQ(messages[1].weight, 0.25);
  EXPECT_EQ(messages[1].link_count, 2);
  EXPECT_EQ(messages[2].receiver, 1);  // decoded nothing: holds its reference
  EXPECT_EQ(messages[2].transmitter, 1);
  EXPECT_EQ(messages[2].weight, 0.0);
  EXPECT_EQ(messages[2].link_count, 1);
}

TEST(AggregateSamples, OnePerGroupCutAtTheRunsAgents) {
  const core::RoundOutcome outcome = outcome_of(5);
  // The deployment's groups: 0-1, 2-4, 5-7 (this run has 5 agents).
  const auto samples = aggregate_samples(tick_of(0, 3), outcome, {{0, 1}, {2, 7}, {5, 7}}, 5);

  ASSERT_EQ(samples.size(), 2U);
  EXPECT_EQ(samples[0].receiver, 0);
  EXPECT_EQ(samples[0].last(), 1);
  EXPECT_EQ(samples[1].receiver, 2);
  EXPECT_EQ(samples[1].last(), 4);
  EXPECT_FALSE(samples[1].valid);                                     // receiver 2's own
  EXPECT_EQ(samples[1].next[1].nu, core::SlotVector::Constant(5.0));  // receiver 4's
  EXPECT_EQ(samples[1].next[1].contributors, 4);
  EXPECT_EQ(samples[1].round, 3U);
  for (int i = 0; i < 5; ++i) {
    const auto& sample = samples[i < 2 ? 0 : 1];
    EXPECT_EQ(idl::aggregate_of(sample, i).nu, outcome.aggregates[static_cast<std::size_t>(i)].nu);
  }
}

TEST(ChannelReport, CarriesTheOutcomeAndTheInjectionsOfItsRoundOnly) {
  core::RoundOutcome outcome = outcome_of(4);
  outcome.active_links = 6;
  outcome.slot_uses = 3;
  outcome.contributors = 10;
  outcome.hull_excess = 0.125;
  outcome.channel_events = 1;
  outcome.transmitter_count = 3;
  outcome.late[1] = 1;
  outcome.held[3] = 1;
  outcome.unnormalized[2] = 1;
  Injection now{{}, {{"issuer", "inject-1"}, {"seq", 4}}};
  now.event.round = 9;
  Injection later{{}, {{"issuer", "inject-1"}, {"seq", 5}}};
  later.event.round = 12;

  const idl::ChannelReportMsg report = channel_report(tick_of(2, 9), outcome, 4, {now, later});

  EXPECT_EQ(report.run, 2U);
  EXPECT_EQ(report.round, 9U);
  EXPECT_EQ(report.active_links, 6U);
  EXPECT_EQ(report.slot_uses, 3U);
  EXPECT_EQ(report.contributors_total, 10U);
  EXPECT_EQ(report.hull_excess, 0.125);
  EXPECT_EQ(report.events, 1U);
  EXPECT_EQ(report.transmitters, 3U);
  EXPECT_EQ(report.late, std::vector<int>{1});
  EXPECT_EQ(report.held, std::vector<int>{3});
  EXPECT_EQ(report.unnormalized, std::vector<int>{2});
  EXPECT_TRUE(report.clipped.empty());  // no radio clipped anything
  EXPECT_EQ(idl::dense_weights(report.h), core::Matrix::Identity(4, 4));
  const auto injected = nlohmann::json::parse(report.injected);
  ASSERT_EQ(injected.size(), 1U);
  EXPECT_EQ(injected[0].at("seq"), 4);

  outcome.clipped[0] = 2;
  outcome.clipped_count = 2;
  EXPECT_EQ(channel_report(tick_of(2, 10), outcome, 4, {now, later}).clipped,
            (std::vector<int>{2, 0, 0, 0}));
  EXPECT_TRUE(channel_report(tick_of(2, 10), outcome, 4, {now, later}).injected.empty());
}

}  // namespace
}  // namespace otaform::channel
