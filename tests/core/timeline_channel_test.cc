#include "core/timeline_channel.h"

#include <gtest/gtest.h>

#include <vector>

namespace otaform::core {
namespace {

constexpr int kTimelineAgents = 5;
const std::vector<Vec2> kOrigin(kTimelineAgents, Vec2::Zero());

ChannelRealisation realise(const ChannelModel& model, int round) {
  ChannelRealisation r;
  model.realise(round, kOrigin, r);
  return r;
}

TEST(Timeline, WithoutEventsTheTimelineIsItsSetting) {
  ChannelSpec spec;
  const TimelineChannel timeline(spec, kTimelineAgents, 3);
  const SettingChannel setting(spec, kTimelineAgents, 3);
  for (int k = 0; k < 10; ++k)
    EXPECT_EQ(Matrix(realise(timeline, k).links()), Matrix(realise(setting, k).links()));
}

TEST(Timeline, AModelSwitchedInAtARoundDrawsWhatItWouldHaveDrawnFromTheStart) {
  ChannelSpec spec;  // uniform over Erdos-Renyi
  ChannelEvent event;
  event.round = 4;
  event.topology = TopologySpec();
  event.topology->kind = TopologyKind::kComplete;
  event.coefficients = RayleighCoefficients{};
  spec.timeline = {event};
  ChannelSpec after;
  after.topology = *event.topology;
  after.coefficients = *event.coefficients;

  const TimelineChannel timeline(spec, kTimelineAgents, 8);
  const SettingChannel before_model(ChannelSpec{}, kTimelineAgents, 8);
  const SettingChannel after_model(after, kTimelineAgents, 8);

  for (int k = 0; k < 10; ++k) {
    const SettingChannel& expected = k < 4 ? before_model : after_model;
    EXPECT_EQ(Matrix(realise(timeline, k).links()), Matrix(realise(expected, k).links()))
        << "round " << k;
  }
}

TEST(Timeline, AnAgentOutOfTheChannelNeitherSendsNorReceivesUntilItJoins) {
  ChannelSpec spec;
  spec.topology.kind = TopologyKind::kComplete;
  ChannelEvent leave;
  leave.round = 2;
  leave.leave = {3};
  ChannelEvent join;
  join.round = 5;
  join.join = {3};
  spec.timeline = {join, leave};  // out of order: sorted by round
  const TimelineChannel timeline(spec, kTimelineAgents, 2);
  const std::vector<SlotVector> amplitudes(kTimelineAgents, SlotVector(1.0, 2.0, 1.0));

  for (int k = 0; k < 8; ++k) {
    const ChannelRealisation r = realise(timeline, k);
    const bool out = k >= 2 && k < 5;
    EXPECT_EQ(r.transmitted[3] == 0, out) << "round " << k;
    EXPECT_EQ(Matrix(r.links()).row(3).isZero(), out) << "round " << k;
    std::vector<Aggregate> aggregates;
    superpose(r, amplitudes, r.transmitted, aggregates);
    EXPECT_EQ(aggregates[3].valid, !out) << "round " << k;
    EXPECT_EQ(aggregates[0].contributors, out ? kTimelineAgents - 1 : kTimelineAgents)
        << "round " << k;
    EXPECT_EQ(timeline.present(k)[3] == 0, out);
  }
}

TEST(Timeline, ImpairmentsCanBeSwitchedOnAtARound) {
  ChannelSpec spec;
  ChannelEvent noisy;
  noisy.round = 3;
  noisy.impairments = ImpairmentSpec{};
  noisy.impairments->noise = true;
  noisy.impairments->snr_db = 20.0;
  spec.timeline = {noisy};
  const TimelineChannel timeline(spec, kTimelineAgents, 4);
  for (int k = 0; k < 6; ++k) EXPECT_EQ(realise(timeline, k).noise.size() != 0, k >= 3);
}

}  // namespace
}  // namespace otaform::core

namespace otaform::core {
namespace {

TEST(Timeline, AnEventAddedLaterLeavesTheRoundsBeforeItAsTheyWere) {
  // What the channel service relies on when a command arrives: rebuilding the model with one
  // more event changes nothing before the event's round, Gilbert-Elliott outages included.
  ChannelSpec spec;
  spec.impairments.outages = {0.2, 0.5};
  ChannelSpec injected = spec;
  ChannelEvent event;
  event.round = 6;
  event.coefficients = RayleighCoefficients{};
  event.leave = {2};
  injected.timeline.push_back(event);
  const TimelineChannel before(spec, kTimelineAgents, 21);
  const TimelineChannel after(injected, kTimelineAgents, 21);
  for (int k = 0; k < 12; ++k) {
    const auto a = realise(before, k);
    const auto b = realise(after, k);
    if (k < 6) {
      EXPECT_EQ(Matrix(a.links()), Matrix(b.links())) << "round " << k;
      EXPECT_EQ(a.transmitted, b.transmitted) << "round " << k;
    } else {
      EXPECT_NE(Matrix(a.links()), Matrix(b.links())) << "round " << k;
      EXPECT_EQ(b.transmitted[2], 0) << "round " << k;
    }
  }
}

TEST(Timeline, ChannelEventsAtCountsTheEventsOfARound) {
  ChannelSpec spec;
  ChannelEvent a, b, c, slots;
  a.round = 3;
  a.leave = {1};
  b.round = 3;
  b.join = {1};
  c.round = 5;
  c.topology = TopologySpec{};
  slots.round = 4;  // slot outcomes only: the channel itself does not change
  slots.late = {0};
  slots.held = {2};
  spec.timeline = {a, b, slots, c};
  EXPECT_EQ(channel_events_at(spec, 3), 2);
  EXPECT_EQ(channel_events_at(spec, 5), 1);
  EXPECT_EQ(channel_events_at(spec, 4), 0);
  EXPECT_EQ(channel_events_at(spec, 6), 0);
}

}  // namespace
}  // namespace otaform::core
