/// The receive-side checks of idl/validate.h: each rejection names the field, what arrived and
/// what was expected; current and future rounds pass, older ones are stale.

#include "idl/validate.h"

#include <gtest/gtest.h>

#include <limits>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace idl = otaform::idl;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

idl::BroadcastMsg broadcast(int agent, std::uint32_t run, std::uint32_t round) {
  idl::BroadcastMsg b;
  b.agent = agent;
  b.run = run;
  b.round = round;
  b.slots << 1.0, 2.0, 1.0;
  return b;
}

const idl::ReceiveContext kAtRound5{6, {0, 5}, -1};

TEST(DdsValidate, CurrentAndFutureRoundsAreAccepted) {
  EXPECT_FALSE(idl::reject_reason(broadcast(0, 0, 5), kAtRound5));
  EXPECT_FALSE(idl::reject_reason(broadcast(5, 0, 6), kAtRound5));
  EXPECT_FALSE(idl::reject_reason(broadcast(5, 1, 0), kAtRound5));  // the next run
}

TEST(DdsValidate, OlderRoundIsStale) {
  EXPECT_EQ(idl::reject_reason(broadcast(0, 0, 4), kAtRound5),
            "Broadcast(run 0, round 4) is stale, expected (run 0, round 5) or later");
}

TEST(DdsValidate, UnknownAgentIsRejected) {
  EXPECT_EQ(idl::reject_reason(broadcast(6, 0, 5), kAtRound5),
            "Broadcast.agent = 6, expected < n = 6");
}

TEST(DdsValidate, NonFiniteSlotIsRejected) {
  idl::BroadcastMsg b = broadcast(1, 0, 5);
  b.slots(1) = kNaN;
  EXPECT_EQ(idl::reject_reason(b, kAtRound5), "Broadcast.slots[1] = nan, expected a finite number");
  b = broadcast(1, 0, 5);
  b.heading = kInf;
  EXPECT_EQ(idl::reject_reason(b, kAtRound5), "Broadcast.heading = inf, expected a finite number");
}

TEST(DdsValidate, AgentReportFromUnknownAgentOrWithNaNIsRejected) {
  idl::AgentReportMsg r;
  r.agent = 6;
  r.round = 5;
  EXPECT_EQ(idl::reject_reason(r, kAtRound5), "AgentReport.agent = 6, expected < n = 6");
  r.agent = 2;
  r.position(0) = kNaN;
  EXPECT_EQ(idl::reject_reason(r, kAtRound5),
            "AgentReport.position[0] = nan, expected a finite number");
  r.position(0) = 0.0;
  EXPECT_FALSE(idl::reject_reason(r, kAtRound5));
  r.round = 4;
  EXPECT_EQ(idl::reject_reason(r, kAtRound5),
            "AgentReport(run 0, round 4) is stale, expected (run 0, round 5) or later");
}

TEST(DdsValidate, NormalizationSlotMustBeOne) {
  idl::BroadcastMsg b = broadcast(1, 0, 5);
  b.slots(otaform::core::kNormalizationSlot) = 0.5;
  EXPECT_EQ(idl::reject_reason(b, kAtRound5),
            "Broadcast.slots[2] = 0.5, expected 1 (normalization slot)");
}

TEST(DdsValidate, AggregateForAnotherReceiverIsRejected) {
  idl::AggregateMsg a;
  a.receiver = 3;
  a.round = 5;
  a.t = 0.5;
  a.t_next = 0.6;
  a.valid = true;
  a.contributors = 2;
  const idl::ReceiveContext own{6, {0, 5}, 2};
  EXPECT_EQ(idl::reject_reason(a, own), "Aggregate.receiver = 3, expected 2 (this process)");
  a.receiver = 2;
  EXPECT_FALSE(idl::reject_reason(a, own));
  a.contributors = 7;
  EXPECT_EQ(idl::reject_reason(a, own),
            "Aggregate.contributors = 7, expected 0 <= contributors <= 6");
}

TEST(DdsValidate, AggregateIntervalMustRunForward) {
  idl::AggregateMsg a;
  a.receiver = 0;
  a.round = 5;
  a.t = 0.6;
  a.t_next = 0.5;
  EXPECT_EQ(idl::reject_reason(a, kAtRound5), "Aggregate.t_next = 0.5, expected >= t = 0.6");
}

TEST(DdsValidate, InvalidAggregateMustCarryZeroZeta) {
  idl::AggregateMsg a;
  a.round = 5;
  a.valid = false;
  a.zeta << 1.0, 0.0;
  EXPECT_EQ(idl::reject_reason(a, kAtRound5),
            "Aggregate.zeta is nonzero, expected 0 when valid = false");
}

TEST(DdsValidate, AggregatesOfSeveralReceiversAreCheckedValueByValue) {
  idl::AggregateMsg a;
  a.receiver = 2;
  a.round = 5;
  a.t = 0.5;
  a.t_next = 0.6;
  a.valid = true;
  a.contributors = 2;
  idl::AggregateValue v;
  v.valid = true;
  v.contributors = 1;
  a.next = {v, v, v};  // receivers 2..5 of n = 6
  EXPECT_EQ(a.last(), 5);
  EXPECT_FALSE(idl::reject_reason(a, kAtRound5));
  a.next.push_back(v);  // ... 2..6: one receiver too many
  EXPECT_EQ(idl::reject_reason(a, kAtRound5),
            "Aggregate.last (receiver + 4 next values) = 6, expected < n = 6");
  a.next.pop_back();
  a.next[1].nu(0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(idl::reject_reason(a, kAtRound5),
            "Aggregate.next[1].nu[0] = nan, expected a finite number");
  a.next[1] = v;
  a.next[2].contributors = 9;
  EXPECT_EQ(idl::reject_reason(a, kAtRound5),
            "Aggregate.next[2].contributors = 9, expected 0 <= next[2].contributors <= 6");
  a.next[2] = v;
  a.next[0].valid = false;
  a.next[0].zeta << 0.0, 1.0;
  EXPECT_EQ(idl::reject_reason(a, kAtRound5),
            "Aggregate.next[0].zeta is nonzero, expected 0 when valid = false");
}

TEST(DdsValidate, EachReceiversAggregateComesOutOfTheSampleOfSeveral) {
  idl::AggregateMsg header;
  header.run = 1;
  header.round = 7;
  header.t = 0.7;
  header.t_next = 0.8;
  std::vector<idl::AggregateValue> values(3);
  for (int i = 0; i < 3; ++i) {
    values[static_cast<std::size_t>(i)].nu << i, 10.0 * i, 1.0 + i;
    values[static_cast<std::size_t>(i)].zeta << i / (1.0 + i), 10.0 * i / (1.0 + i);
    values[static_cast<std::size_t>(i)].contributors = i + 1;
    values[static_cast<std::size_t>(i)].valid = true;
  }
  const idl::AggregateMsg batch = idl::aggregates_for(4, values, header);
  EXPECT_EQ(batch.receiver, 4);
  EXPECT_EQ(batch.last(), 6);
  for (int r = 4; r <= 6; ++r) {
    const idl::AggregateMsg own = idl::aggregate_of(batch, r);
    const idl::AggregateValue& v = values[static_cast<std::size_t>(r - 4)];
    EXPECT_EQ(own.receiver, r);
    EXPECT_TRUE(own.next.empty());
    EXPECT_EQ(own.run, 1U);
    EXPECT_EQ(own.round, 7U);
    EXPECT_EQ(own.t, 0.7);
    EXPECT_EQ(own.t_next, 0.8);
    EXPECT_EQ(own.nu, v.nu);
    EXPECT_EQ(own.zeta, v.zeta);
    EXPECT_EQ(own.contributors, v.contributors);
    EXPECT_TRUE(own.valid);
  }
  EXPECT_THROW(idl::aggregate_of(batch, 7), std::out_of_range);
}

TEST(DdsValidate, AProcesssBroadcastsGoOutAsOneSampleARoundAndComeApartInOrder) {
  // What agent/outbox.cc writes and what the channel takes apart: messages of agents 3, 5, 4
  // of round 2, then agent 3's of round 3 (a deadline clock's late one), one sample each.
  const auto broadcast = [](int agent, std::uint32_t round) {
    idl::BroadcastMsg b;
    b.agent = agent;
    b.run = 1;
    b.round = round;
    b.slots << agent, -agent, 1.0;
    b.state = otaform::core::State::Constant(agent % 2 == 0 ? 3 : 5, agent);
    return b;
  };
  const std::vector<idl::BroadcastMsg> sent = {broadcast(3, 2), broadcast(5, 2), broadcast(3, 3),
                                               broadcast(4, 2)};
  const auto samples = idl::batched(sent);
  ASSERT_EQ(samples.size(), 2U);
  EXPECT_EQ(samples[0].round, 2U);
  EXPECT_EQ(samples[0].agent, 3);
  ASSERT_EQ(samples[0].next.size(), 2U);
  EXPECT_EQ(samples[1].round, 3U);
  EXPECT_TRUE(samples[1].next.empty());
  std::vector<idl::BroadcastMsg> got;
  for (const auto& sample : samples) {
    for (auto& e : idl::entries_of(sample)) got.push_back(std::move(e));
  }
  ASSERT_EQ(got.size(), 4U);
  for (const auto& [at, expected] : {std::pair{0, 0}, {1, 1}, {2, 3}, {3, 2}}) {
    const auto& g = got[static_cast<std::size_t>(at)];
    const auto& e = sent[static_cast<std::size_t>(expected)];
    EXPECT_EQ(g.agent, e.agent);
    EXPECT_EQ(g.run, e.run);
    EXPECT_EQ(g.round, e.round);
    EXPECT_EQ(g.slots, e.slots);
    EXPECT_EQ(g.state, e.state);
    EXPECT_TRUE(g.next.empty());
  }
}

TEST(DdsValidate, EachEntryOfASampleOfSeveralTakesTheSamplesRunAndRound) {
  idl::AgentReportMsg r;
  r.agent = 0;
  r.run = 2;
  r.round = 9;
  idl::AgentReportMsg other;
  other.agent = 1;
  other.run = 7;  // what a writer put there does not count: the sample's run and round do
  other.round = 1;
  r.next.push_back(other);
  const auto entries = idl::entries_of(r);
  ASSERT_EQ(entries.size(), 2U);
  EXPECT_EQ(entries[1].agent, 1);
  EXPECT_EQ(entries[1].run, 2U);
  EXPECT_EQ(entries[1].round, 9U);
  EXPECT_TRUE(entries[0].next.empty());
}

TEST(DdsValidate, LinkMessageNeedsKnownIdsAndNonNegativeWeight) {
  idl::LinkMsg l;
  l.receiver = 1;
  l.transmitter = 9;
  l.round = 5;
  l.link_count = 2;
  l.weight = 0.5;
  EXPECT_EQ(idl::reject_reason(l, kAtRound5), "LinkMessage.transmitter = 9, expected < n = 6");
  l.transmitter = 2;
  l.weight = -0.1;
  EXPECT_EQ(idl::reject_reason(l, kAtRound5), "LinkMessage.weight = -0.1, expected >= 0");
  l.weight = 0.5;
  l.link_count = 0;
  EXPECT_EQ(idl::reject_reason(l, kAtRound5),
            "LinkMessage.link_count = 0, expected 1 <= link_count <= 6");
}

TEST(DdsValidate, ChannelReportHIsNoneOrTheNonzeroEntriesOfAnNByNMatrix) {
  idl::ChannelReportMsg r;
  r.round = 5;
  EXPECT_FALSE(idl::reject_reason(r, kAtRound5));  // no H_k sent
  r.h = idl::sparse_weights(otaform::core::Matrix::Identity(6, 6));
  EXPECT_FALSE(idl::reject_reason(r, kAtRound5));
  r.h.side = 0;
  EXPECT_EQ(idl::reject_reason(r, kAtRound5),
            "ChannelReport.h_side = 0, expected n = 6 (or 0 with no entries: no H_k sent)");
  r.h = idl::sparse_weights(otaform::core::Matrix::Identity(5, 5));
  EXPECT_EQ(idl::reject_reason(r, kAtRound5),
            "ChannelReport.h_side = 5, expected n = 6 (or 0 with no entries: no H_k sent)");
  r.h = idl::sparse_weights(otaform::core::Matrix::Identity(6, 6));
  r.h.value.pop_back();
  EXPECT_EQ(idl::reject_reason(r, kAtRound5),
            "ChannelReport.h_value has 5 entries, expected one per h_index entry (6)");
}

TEST(DdsValidate, ChannelReportHIndicesIncreaseWithinTheMatrix) {
  idl::ChannelReportMsg r;
  r.round = 5;
  r.h = idl::sparse_weights(otaform::core::Matrix::Identity(6, 6));  // indices 0, 7, ..., 35
  r.h.index[5] = 36;
  EXPECT_EQ(idl::reject_reason(r, kAtRound5),
            "ChannelReport.h_index[5] = 36, expected < n * n = 36");
  r.h.index[5] = 35;
  r.h.index[2] = 7;
  EXPECT_EQ(idl::reject_reason(r, kAtRound5),
            "ChannelReport.h_index[2] = 7, expected > h_index[1] = 7 (row-major order, each entry "
            "once)");
  r.h.index[2] = 6;
  EXPECT_EQ(idl::reject_reason(r, kAtRound5),
            "ChannelReport.h_index[2] = 6, expected > h_index[1] = 7 (row-major order, each entry "
            "once)");
}

TEST(DdsValidate, ChannelReportHValuesAreWeightsInZeroToOne) {
  idl::ChannelReportMsg r;
  r.round = 5;
  r.h = idl::sparse_weights(otaform::core::Matrix::Identity(6, 6));
  r.h.value[1] = kNaN;
  EXPECT_EQ(idl::reject_reason(r, kAtRound5),
            "ChannelReport.h_value[1] = nan, expected a finite number");
  for (const double bad : {0.0, -0.25, 1.5}) {
    r.h.value[1] = bad;
    std::ostringstream want;
    want << "ChannelReport.h_value[1] = " << bad
         << ", expected 0 < h <= 1 (a nonzero weight of a row-stochastic H_k)";
    EXPECT_EQ(idl::reject_reason(r, kAtRound5), want.str());
  }
  r.h.value[1] = 1e-300;  // tiny but a weight
  EXPECT_FALSE(idl::reject_reason(r, kAtRound5));
}

TEST(DdsValidate, TickIntervalMustBeFinite) {
  idl::TickMsg t{0, 5, 0.5, kNaN, false};
  EXPECT_EQ(idl::reject_reason(t, kAtRound5), "Tick.t_next = nan, expected a finite number");
}

TEST(DdsValidate, ChannelReportSlotOutcomesNameAgentsOfTheSwarmOnce) {
  idl::ChannelReportMsg r;
  r.round = 5;
  r.transmitters = 4;
  r.late = {1, 5};
  r.held = {0};
  EXPECT_FALSE(idl::reject_reason(r, kAtRound5));
  r.late = {1, 6};
  EXPECT_EQ(idl::reject_reason(r, kAtRound5), "ChannelReport.late[1] = 6, expected < n = 6");
  r.late = {1};
  r.held = {2, 2};
  EXPECT_EQ(idl::reject_reason(r, kAtRound5),
            "ChannelReport.held[1] = 2, expected each agent once");
  r.held = {-1};
  EXPECT_EQ(idl::reject_reason(r, kAtRound5), "ChannelReport.held[0] = -1, expected < n = 6");
  r.held.clear();
  r.transmitters = 7;
  EXPECT_EQ(idl::reject_reason(r, kAtRound5),
            "ChannelReport.transmitters = 7, expected 0 <= transmitters <= 6");
}

TEST(DdsValidate, ChannelReportRadioCountsArePerAgentOrNone) {
  idl::ChannelReportMsg r;
  r.round = 5;
  r.clipped = {0, 2, 1, 0, 0, 1};
  r.unnormalized = {3};
  EXPECT_FALSE(idl::reject_reason(r, kAtRound5));
  r.clipped = {0, 2};
  EXPECT_EQ(idl::reject_reason(r, kAtRound5),
            "ChannelReport.clipped has 2 entries, expected 0 or n = 6");
  r.clipped = {0, 3, 0, 0, 0, 0};
  EXPECT_EQ(idl::reject_reason(r, kAtRound5),
            "ChannelReport.clipped[1] = 3, expected 0 <= clipped[1] <= 2");
  r.clipped.clear();
  r.unnormalized = {3, 3};
  EXPECT_EQ(idl::reject_reason(r, kAtRound5),
            "ChannelReport.unnormalized[1] = 3, expected each agent once");
}

TEST(DdsValidate, WithARadioABroadcastCarriesPowersWithinTheBudget) {
  const idl::ReceiveContext radio{6, {0, 5}, -1, 2.5};
  idl::BroadcastMsg b = broadcast(1, 0, 5);
  b.slots << 0.0, 2.5, 2.5;
  EXPECT_FALSE(idl::reject_reason(b, radio));
  b.slots << 1.0, 2.0, 1.0;  // the paper's normalization slot: not what this radio sends
  EXPECT_EQ(idl::reject_reason(b, radio),
            "Broadcast.slots[2] = 1, expected 2.5 (normalization slot: the radio's power P)");
  b.slots << -0.5, 1.0, 2.5;  // a negative power: raw metres, no radio sends them
  EXPECT_EQ(idl::reject_reason(b, radio),
            "Broadcast.slots[0] = -0.5, expected a power 0 <= q <= P = 2.5 (channel.radio)");
  b.slots << 1.0, 2.6, 2.5;
  EXPECT_EQ(idl::reject_reason(b, radio),
            "Broadcast.slots[1] = 2.6, expected a power 0 <= q <= P = 2.5 (channel.radio)");
  b.slots << 1.0, kNaN, 2.5;
  EXPECT_EQ(idl::reject_reason(b, radio), "Broadcast.slots[1] = nan, expected a finite number");
}

TEST(DdsValidate, TickAgentLeaseIsZeroOrAFiniteNumberOfSeconds) {
  idl::TickMsg t{0, 5, 0.5, 0.6, false, 0.05, 2.0};
  EXPECT_FALSE(idl::reject_reason(t, kAtRound5));
  for (const double bad : {-1.0, kNaN, kInf}) {
    t.agent_lease = bad;
    const auto why = idl::reject_reason(t, kAtRound5);
    ASSERT_TRUE(why) << bad;
    EXPECT_NE(why->find("Tick.agent_lease = "), std::string::npos) << *why;
  }
}

TEST(DdsValidate, TickSlotDeadlineIsZeroOrAFiniteNumberOfSeconds) {
  idl::TickMsg t{0, 5, 0.5, 0.6, false, 0.05};
  EXPECT_FALSE(idl::reject_reason(t, kAtRound5));
  t.slot_deadline = 0.0;
  EXPECT_FALSE(idl::reject_reason(t, kAtRound5));
  for (const double bad : {-1.0, kNaN, kInf, 1e9}) {
    t.slot_deadline = bad;
    const auto why = idl::reject_reason(t, kAtRound5);
    ASSERT_TRUE(why) << bad;
    EXPECT_NE(why->find("Tick.slot_deadline = "), std::string::npos) << *why;
    EXPECT_NE(why->find("expected 0 (lockstep) or seconds in (0, 86400]"), std::string::npos);
  }
}

TEST(DdsValidate, RoundIdsOrderRunsBeforeRounds) {
  EXPECT_TRUE((idl::RoundId{0, 299}) < (idl::RoundId{1, 0}));
  EXPECT_FALSE((idl::RoundId{1, 0}) < (idl::RoundId{0, 299}));
  EXPECT_EQ(idl::round_of(broadcast(0, 2, 3)), (idl::RoundId{2, 3}));
}

}  // namespace
