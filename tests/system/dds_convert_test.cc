/// Every message type through real Fast DDS inside one process (writer and reader on the same
/// participant, domain 176): each field arrives as it was sent, the traffic counter counts the
/// serialized bytes. (The option checks, which need no domain: tests/idl.)

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "idl/participant.h"

namespace idl = otaform::idl;
using std::chrono::milliseconds;

namespace {

constexpr int kDomain = 176;
constexpr int kSwarm = 4;

idl::ParticipantOptions test_options(const std::string& name) {
  idl::ParticipantOptions opt;
  opt.name = name;
  opt.role = idl::kRoleOrchestrator;
  opt.scenario_hash = "abc123";
  opt.swarm_size = kSwarm;
  opt.domain = kDomain;
  opt.transport = idl::Transport::kSharedMemory;
  return opt;
}

/// Sends `msg` on its topic and returns what a reader of the same participant received.
template <class Msg>
std::optional<Msg> round_trip(idl::Participant& node, const Msg& msg,
                              idl::ReaderOptions filter = {}) {
  std::mutex mutex;
  std::condition_variable arrived;
  std::optional<Msg> received;
  auto& reader = node.create_reader<Msg>(
      [&](const Msg& m) {
        std::lock_guard<std::mutex> lock(mutex);
        received = m;
        arrived.notify_all();
      },
      filter);
  auto& writer = node.create_writer<Msg>();
  if (!writer.wait_for_readers(1, milliseconds(5000))) return std::nullopt;
  if (!reader.wait_for_writers(1, milliseconds(5000))) return std::nullopt;
  writer.write(msg);
  std::unique_lock<std::mutex> lock(mutex);
  arrived.wait_for(lock, milliseconds(5000), [&] { return received.has_value(); });
  return received;
}

/// `sent` (one agent's message each, of one run and round) as the one sample an agent process
/// writes (idl::batched), through DDS, taken apart again (idl::entries_of); empty when it is not
/// one sample or does not arrive.
template <class Msg>
std::vector<Msg> through_dds_as_one_sample(idl::Participant& node, const std::vector<Msg>& sent) {
  const auto samples = idl::batched(sent);
  EXPECT_EQ(samples.size(), 1U);
  if (samples.size() != 1U) return {};
  const auto got = round_trip(node, samples.front());
  EXPECT_TRUE(got);
  return got ? idl::entries_of(*got) : std::vector<Msg>{};
}

class DdsConvertTest : public ::testing::Test {
 protected:
  idl::Participant node{test_options("convert-test")};
};

TEST_F(DdsConvertTest, TickKeepsEveryField) {
  idl::TickMsg tick{7, 42, 4.2, 4.3, true, 0.025, 2.5};
  const auto got = round_trip(node, tick);
  ASSERT_TRUE(got);
  EXPECT_EQ(got->run, 7U);
  EXPECT_EQ(got->round, 42U);
  EXPECT_EQ(got->t, 4.2);
  EXPECT_EQ(got->t_next, 4.3);
  EXPECT_TRUE(got->final);
  EXPECT_EQ(got->slot_deadline, 0.025);
  EXPECT_EQ(got->agent_lease, 2.5);
}

TEST_F(DdsConvertTest, AgentReportKeepsEveryField) {
  idl::AgentReportMsg r;
  r.agent = 5;
  r.run = 2;
  r.round = 300;
  r.t = 30.0;
  r.position << -1.25, 2.5;
  r.heading = -0.75;
  r.reference << 4.0, -8.0;
  r.steps = 100;
  r.flow_us = 12.5;
  r.rejected = 3;
  r.held = true;
  r.state = otaform::core::State(4);
  r.state << -1.25, 2.5, 0.5, -0.125;
  const auto got = round_trip(node, r);
  ASSERT_TRUE(got);
  EXPECT_EQ(got->agent, 5);
  EXPECT_EQ(got->run, 2U);
  EXPECT_EQ(got->round, 300U);
  EXPECT_EQ(got->t, 30.0);
  EXPECT_EQ(got->position, r.position);
  EXPECT_EQ(got->heading, -0.75);
  EXPECT_EQ(got->reference, r.reference);
  EXPECT_EQ(got->steps, 100U);
  EXPECT_EQ(got->flow_us, 12.5);
  EXPECT_EQ(got->rejected, 3U);
  EXPECT_TRUE(got->held);
  EXPECT_EQ(got->state, r.state);
}

TEST_F(DdsConvertTest, BroadcastKeepsEveryFieldAndCountsItsBytes) {
  idl::BroadcastMsg b;
  b.agent = 3;
  b.run = 1;
  b.round = 9;
  b.slots << 1.5, -2.25, 1.0;
  b.position << 0.1, 0.2;
  b.heading = 3.0;
  b.reference << -7.0, 8.0;
  b.state = otaform::core::State(3);
  b.state << 0.1, 0.2, 3.0;
  const auto got = round_trip(node, b);
  ASSERT_TRUE(got);
  EXPECT_EQ(got->agent, 3);
  EXPECT_EQ(got->run, 1U);
  EXPECT_EQ(got->round, 9U);
  EXPECT_EQ(got->slots, b.slots);
  EXPECT_EQ(got->position, b.position);
  EXPECT_EQ(got->heading, 3.0);
  EXPECT_EQ(got->reference, b.reference);
  EXPECT_EQ(got->state, b.state);

  EXPECT_TRUE(got->next.empty());

  // 4 encapsulation + agent 2 + pad 2 + run 4 + round 4 + pad 4 + 8 doubles * 8 (= 80 of body)
  // + state length 4 + pad 4 + 3 doubles * 8 = 116, + 7 empty next_* sequences * 4 = 144
  const idl::TopicTraffic traffic = node.traffic().snapshot(idl::Topic::kBroadcast);
  EXPECT_EQ(traffic.samples_sent, 1U);
  EXPECT_EQ(traffic.bytes_sent, 144U);
  EXPECT_EQ(traffic.samples_received, 1U);
  EXPECT_EQ(traffic.bytes_received, 144U);
}

TEST_F(DdsConvertTest, ASampleOfSeveralAgentsKeepsEachAgentsBroadcast) {
  // One agent process's broadcasts of a round (agent/outbox.h), states of different sizes.
  std::vector<idl::BroadcastMsg> sent;
  for (const int agent : {4, 6, 5}) {
    idl::BroadcastMsg b;
    b.agent = agent;
    b.run = 1;
    b.round = 12;
    b.slots << 0.5 * agent, -0.25 * agent, 1.0;
    b.position << agent, 2.0 * agent;
    b.heading = 0.1 * agent;
    b.reference << -agent, 3.0 * agent;
    b.state = otaform::core::State::LinSpaced(agent == 6 ? 2 : agent, agent, 10.0 * agent);
    sent.push_back(b);
  }
  const auto entries = through_dds_as_one_sample(node, sent);
  ASSERT_EQ(entries.size(), sent.size());
  for (std::size_t i = 0; i < sent.size(); ++i) {
    SCOPED_TRACE(i);
    EXPECT_EQ(entries[i].agent, sent[i].agent);
    EXPECT_EQ(entries[i].run, 1U);
    EXPECT_EQ(entries[i].round, 12U);
    EXPECT_EQ(entries[i].slots, sent[i].slots);
    EXPECT_EQ(entries[i].position, sent[i].position);
    EXPECT_EQ(entries[i].heading, sent[i].heading);
    EXPECT_EQ(entries[i].reference, sent[i].reference);
    EXPECT_EQ(entries[i].state, sent[i].state);
  }
}

TEST_F(DdsConvertTest, ASampleOfSeveralAgentsKeepsEachAgentsReport) {
  std::vector<idl::AgentReportMsg> sent;
  for (const int agent : {0, 1, 2}) {
    idl::AgentReportMsg r;
    r.agent = agent;
    r.run = 3;
    r.round = 40;
    r.t = 4.0 + 0.001 * agent;
    r.position << agent, -agent;
    r.heading = -0.5 * agent;
    r.reference << 2.0 * agent, 1.0;
    r.steps = 10U + static_cast<std::uint32_t>(agent);
    r.flow_us = 1.5 * agent;
    r.rejected = static_cast<std::uint32_t>(agent);
    r.held = agent == 1;
    r.state = otaform::core::State::Constant(agent + 2, 0.25 * agent);
    sent.push_back(r);
  }
  const auto entries = through_dds_as_one_sample(node, sent);
  ASSERT_EQ(entries.size(), sent.size());
  for (std::size_t i = 0; i < sent.size(); ++i) {
    SCOPED_TRACE(i);
    EXPECT_EQ(entries[i].agent, sent[i].agent);
    EXPECT_EQ(entries[i].run, 3U);
    EXPECT_EQ(entries[i].round, 40U);
    EXPECT_EQ(entries[i].t, sent[i].t);
    EXPECT_EQ(entries[i].position, sent[i].position);
    EXPECT_EQ(entries[i].heading, sent[i].heading);
    EXPECT_EQ(entries[i].reference, sent[i].reference);
    EXPECT_EQ(entries[i].steps, sent[i].steps);
    EXPECT_EQ(entries[i].flow_us, sent[i].flow_us);
    EXPECT_EQ(entries[i].rejected, sent[i].rejected);
    EXPECT_EQ(entries[i].held, sent[i].held);
    EXPECT_EQ(entries[i].state, sent[i].state);
  }
}

TEST_F(DdsConvertTest, AggregateKeepsEveryFieldThroughTheReceiverFilter) {
  idl::AggregateMsg a;
  a.receiver = 2;
  a.run = 1;
  a.round = 5;
  a.t = 0.5;
  a.t_next = 0.6;
  a.nu << 0.3, 0.4, 0.9;
  a.zeta << 0.3 / 0.9, 0.4 / 0.9;
  a.contributors = 3;
  a.valid = true;
  idl::ReaderOptions own;
  own.receiver = 2;
  const auto got = round_trip(node, a, own);
  ASSERT_TRUE(got);
  EXPECT_EQ(got->receiver, 2);
  EXPECT_EQ(got->round, 5U);
  EXPECT_EQ(got->t, 0.5);
  EXPECT_EQ(got->t_next, 0.6);
  EXPECT_EQ(got->nu, a.nu);
  EXPECT_EQ(got->zeta, a.zeta);
  EXPECT_EQ(got->contributors, 3);
  EXPECT_TRUE(got->valid);
}

TEST_F(DdsConvertTest, ARangeFilterDeliversTheReceiversInItsRangeOnly) {
  // What an agent process hosting agents 1 and 2 reads (agent/agent_host.h).
  std::mutex mutex;
  std::condition_variable arrived;
  std::vector<int> receivers;
  idl::ReaderOptions hosted;
  hosted.receivers = std::make_pair(1, 2);
  auto& reader = node.create_reader<idl::AggregateMsg>(
      [&](const idl::AggregateMsg& m) {
        std::lock_guard<std::mutex> lock(mutex);
        receivers.push_back(m.receiver);
        arrived.notify_all();
      },
      hosted);
  auto& writer = node.create_writer<idl::AggregateMsg>();
  ASSERT_TRUE(writer.wait_for_readers(1, milliseconds(5000)));
  ASSERT_TRUE(reader.wait_for_writers(1, milliseconds(5000)));
  for (int i = 0; i < kSwarm; ++i) {
    idl::AggregateMsg a;
    a.receiver = i;
    a.round = 1;
    a.nu << 1.0, 2.0, 1.0;
    a.zeta << 1.0, 2.0;
    a.valid = true;
    ASSERT_TRUE(writer.write(a));
  }
  std::unique_lock<std::mutex> lock(mutex);
  arrived.wait_for(lock, milliseconds(5000), [&] { return receivers.size() >= 2; });
  // Anything else would come with them (in order, from one writer): give it a moment anyway.
  arrived.wait_for(lock, milliseconds(200), [&] { return receivers.size() > 2; });
  std::sort(receivers.begin(), receivers.end());
  EXPECT_EQ(receivers, (std::vector<int>{1, 2}));
}

TEST_F(DdsConvertTest, ASampleOfSeveralReceiversReachesEveryRangeItOverlaps) {
  // The channel sends one Aggregate per group of receivers (runtime::aggregate_groups); a
  // process's range reader takes those that overlap what it hosts, values intact.
  std::mutex mutex;
  std::condition_variable arrived;
  std::vector<idl::AggregateMsg> got;
  idl::ReaderOptions hosted;
  hosted.receivers = std::make_pair(2, 3);
  auto& reader = node.create_reader<idl::AggregateMsg>(
      [&](const idl::AggregateMsg& m) {
        std::lock_guard<std::mutex> lock(mutex);
        got.push_back(m);
        arrived.notify_all();
      },
      hosted);
  auto& writer = node.create_writer<idl::AggregateMsg>();
  ASSERT_TRUE(writer.wait_for_readers(1, milliseconds(5000)));
  ASSERT_TRUE(reader.wait_for_writers(1, milliseconds(5000)));
  idl::AggregateMsg header;
  header.round = 1;
  header.t = 0.1;
  header.t_next = 0.2;
  const auto values = [](int count, int from) {
    std::vector<idl::AggregateValue> v(static_cast<std::size_t>(count));
    for (int i = 0; i < count; ++i) {
      v[static_cast<std::size_t>(i)].nu << from + i, 2.0 * (from + i), 1.0;
      v[static_cast<std::size_t>(i)].zeta << from + i, 2.0 * (from + i);
      v[static_cast<std::size_t>(i)].contributors = 1 + i;
      v[static_cast<std::size_t>(i)].valid = true;
    }
    return v;
  };
  // Receivers 0..1 (outside), 1..2 and 3..5 (overlapping), 6 alone (outside).
  for (const auto& [first, count] : {std::pair{0, 2}, {1, 2}, {3, 3}, {6, 1}}) {
    ASSERT_TRUE(writer.write(idl::aggregates_for(first, values(count, first), header)));
  }
  std::unique_lock<std::mutex> lock(mutex);
  arrived.wait_for(lock, milliseconds(5000), [&] { return got.size() >= 2; });
  arrived.wait_for(lock, milliseconds(200), [&] { return got.size() > 2; });
  ASSERT_EQ(got.size(), 2U);
  std::sort(got.begin(), got.end(),
            [](const auto& a, const auto& b) { return a.receiver < b.receiver; });
  EXPECT_EQ(got[0].receiver, 1);
  EXPECT_EQ(got[0].last(), 2);
  EXPECT_EQ(got[1].receiver, 3);
  EXPECT_EQ(got[1].last(), 5);
  for (const auto& m : got) {
    for (int r = m.receiver; r <= m.last(); ++r) {
      const idl::AggregateMsg own = idl::aggregate_of(m, r);
      EXPECT_EQ(own.nu, otaform::core::SlotVector(r, 2.0 * r, 1.0)) << "receiver " << r;
      EXPECT_EQ(own.zeta, otaform::core::Vec2(r, 2.0 * r)) << "receiver " << r;
      EXPECT_EQ(own.contributors, 1 + r - m.receiver) << "receiver " << r;
      EXPECT_TRUE(own.valid);
      EXPECT_EQ(own.round, 1U);
      EXPECT_EQ(own.t_next, 0.2);
    }
  }
}

TEST_F(DdsConvertTest, AnAgentsTickFilterDeliversRunStartsEndsAndDeadlineTicksOnly) {
  // What an agent that integrates its own model reads (agent/agent_host.cc), beside a reader
  // that takes every Tick (the control: every one was written and delivered).
  std::mutex mutex;
  std::condition_variable arrived;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> filtered, all;  // (run, round)
  const auto keep = [&](auto& into) {
    return [&](const idl::TickMsg& m) {
      std::lock_guard<std::mutex> lock(mutex);
      into.emplace_back(m.run, m.round);
      arrived.notify_all();
    };
  };
  idl::ReaderOptions agent;
  agent.agent_ticks = true;
  auto& few = node.create_reader<idl::TickMsg>(keep(filtered), agent);
  auto& every = node.create_reader<idl::TickMsg>(keep(all));
  auto& writer = node.create_writer<idl::TickMsg>();
  ASSERT_TRUE(writer.wait_for_readers(2, milliseconds(5000)));
  ASSERT_TRUE(few.wait_for_writers(1, milliseconds(5000)));
  ASSERT_TRUE(every.wait_for_writers(1, milliseconds(5000)));
  const auto tick = [](std::uint32_t run, std::uint32_t round, bool final, double deadline) {
    idl::TickMsg t;
    t.run = run;
    t.round = round;
    t.t = 0.1 * round;
    t.t_next = 0.1 * (round + 1);
    t.final = final;
    t.slot_deadline = deadline;
    return t;
  };
  // Lockstep ticks 1 and 2 (dropped), a run's start, the final one, a deadline clock's tick 4;
  // the last, run 9's start, marks the end.
  for (const auto& t : {tick(1, 1, false, 0.0), tick(1, 2, false, 0.0), tick(2, 0, false, 0.0),
                        tick(2, 6, true, 0.0), tick(3, 4, false, 0.05), tick(9, 0, false, 0.0)}) {
    ASSERT_TRUE(writer.write(t));
  }
  std::unique_lock<std::mutex> lock(mutex);
  ASSERT_TRUE(arrived.wait_for(lock, milliseconds(5000), [&] {
    return all.size() == 6 && !filtered.empty() && filtered.back().first == 9;
  }));
  using Ticks = std::vector<std::pair<std::uint32_t, std::uint32_t>>;
  EXPECT_EQ(filtered, (Ticks{{2, 0}, {2, 6}, {3, 4}, {9, 0}}));
  EXPECT_EQ(all.size(), 6U);
}

TEST_F(DdsConvertTest, TheAgentsTickFilterOnAnotherTopicIsRefused) {
  idl::ReaderOptions agent;
  agent.agent_ticks = true;
  EXPECT_THROW(node.create_reader<idl::AggregateMsg>([](const idl::AggregateMsg&) {}, agent),
               std::invalid_argument);
  agent.receiver = 1;
  EXPECT_THROW(node.create_reader<idl::TickMsg>([](const idl::TickMsg&) {}, agent),
               std::invalid_argument);
}

TEST_F(DdsConvertTest, AReceiverAndARangeOnOneReaderAreRefused) {
  idl::ReaderOptions both;
  both.receiver = 1;
  both.receivers = std::make_pair(1, 2);
  EXPECT_THROW(node.create_reader<idl::AggregateMsg>([](const idl::AggregateMsg&) {}, both),
               std::invalid_argument);
}

TEST_F(DdsConvertTest, LinkMessageKeepsEveryField) {
  idl::LinkMsg l;
  l.receiver = 1;
  l.transmitter = 3;
  l.run = 2;
  l.round = 8;
  l.t = 0.8;
  l.t_next = 0.9;
  l.value << 5.0, -6.0;
  l.weight = 0.25;
  l.link_count = 2;
  const auto got = round_trip(node, l);
  ASSERT_TRUE(got);
  EXPECT_EQ(got->receiver, 1);
  EXPECT_EQ(got->transmitter, 3);
  EXPECT_EQ(got->round, 8U);
  EXPECT_EQ(got->value, l.value);
  EXPECT_EQ(got->weight, 0.25);
  EXPECT_EQ(got->link_count, 2);
}

TEST_F(DdsConvertTest, ChannelReportKeepsAnAsymmetricH) {
  idl::ChannelReportMsg r;
  r.run = 1;
  r.round = 3;
  r.active_links = 5;
  r.slot_uses = 3;
  r.contributors_total = 9;
  otaform::core::Matrix h = otaform::core::Matrix::Zero(kSwarm, kSwarm);
  for (int i = 0; i < kSwarm; ++i) {
    for (int j = 0; j < kSwarm; ++j) {
      if ((i + 2 * j) % 3 != 0) h(i, j) = 1.0 / (10.0 * i + j + 1.0);  // h(i, j) != h(j, i)
    }
  }
  r.h = idl::sparse_weights(h);
  ASSERT_LT(r.h.index.size(), static_cast<std::size_t>(h.size()));  // zeros are not sent
  r.transmitters = 2;
  r.late = {3, 0};
  r.held = {1};
  const auto got = round_trip(node, r);
  ASSERT_TRUE(got);
  EXPECT_EQ(got->active_links, 5U);
  EXPECT_EQ(got->slot_uses, 3U);
  EXPECT_EQ(got->contributors_total, 9U);
  EXPECT_EQ(got->h.side, static_cast<std::uint32_t>(kSwarm));
  EXPECT_EQ(got->h.index, r.h.index);
  EXPECT_EQ(got->h.value, r.h.value);
  EXPECT_EQ(idl::dense_weights(got->h), h);
  EXPECT_EQ(got->transmitters, 2U);
  EXPECT_EQ(got->late, r.late);
  EXPECT_EQ(got->held, r.held);
}

TEST_F(DdsConvertTest, ChannelReportWithoutHArrivesEmpty) {
  idl::ChannelReportMsg r;
  r.round = 4;
  const auto got = round_trip(node, r);
  ASSERT_TRUE(got);
  EXPECT_EQ(got->h.side, 0U);
  EXPECT_TRUE(got->h.index.empty());
  EXPECT_TRUE(got->h.value.empty());
}

TEST_F(DdsConvertTest, StatusCarriesTheOptionsOfItsParticipant) {
  node.publish_status("ready", "all endpoints created");
  const auto missing = node.wait_for_statuses({"convert-test"}, milliseconds(5000));
  ASSERT_TRUE(missing.empty());
  const idl::StatusMsg s = node.statuses().at("convert-test");
  EXPECT_EQ(s.role, idl::kRoleOrchestrator);
  EXPECT_EQ(s.id, -1);
  EXPECT_EQ(s.scenario_hash, "abc123");
  EXPECT_EQ(s.pid, static_cast<std::uint32_t>(::getpid()));
  EXPECT_EQ(s.state, "ready");
  EXPECT_EQ(s.detail, "all endpoints created");
}

TEST_F(DdsConvertTest, WhatAProcessSaidLastIsAcknowledgedBeforeItLeaves) {
  // A second participant on the domain reads this one's statuses (another reader, another
  // participant: the acknowledgment goes over the transport, not within the process).
  idl::Participant peer{test_options("convert-peer")};
  node.publish_status("ready");
  peer.publish_status("ready");
  ASSERT_TRUE(node.wait_for_statuses({"convert-peer"}, milliseconds(5000)).empty());
  ASSERT_TRUE(peer.wait_for_statuses({"convert-test"}, milliseconds(5000)).empty());
  node.publish_status("done", "the last word");

  EXPECT_EQ(node.await_acknowledgments(milliseconds(5000)), 0u);

  const auto heard =
      peer.wait_for_statuses({"convert-test"}, milliseconds(5000),
                             [](const idl::StatusMsg& s) { return s.state == "done"; });
  EXPECT_TRUE(heard.empty());
}

TEST_F(DdsConvertTest, ControlKeepsEveryField) {
  const auto got = round_trip(node, idl::ControlMsg{3, "shutdown"});
  ASSERT_TRUE(got);
  EXPECT_EQ(got->seq, 3U);
  EXPECT_EQ(got->command, "shutdown");
}

TEST_F(DdsConvertTest, AgentRestoreKeepsEveryField) {
  idl::AgentRestoreMsg r;
  r.agent = 3;
  r.nonce = 4000000000U;
  r.accepted = true;
  r.reason = "none";
  r.run = 1;
  r.round = 77;
  r.t = 7.7;
  r.state = otaform::core::State(4);
  r.state << 1.0, -2.0, 0.25, 0.1;
  r.reference << 0.5, -0.5;
  r.at_next_tick = true;
  const auto got = round_trip(node, r);
  ASSERT_TRUE(got);
  EXPECT_EQ(got->agent, 3);
  EXPECT_EQ(got->nonce, 4000000000U);
  EXPECT_TRUE(got->accepted);
  EXPECT_EQ(got->reason, "none");
  EXPECT_EQ(got->run, 1U);
  EXPECT_EQ(got->round, 77U);
  EXPECT_EQ(got->t, 7.7);
  EXPECT_EQ(got->state, r.state);
  EXPECT_EQ(got->reference, r.reference);
  EXPECT_TRUE(got->at_next_tick);
}

TEST_F(DdsConvertTest, ReceiverFilterOnAnUnkeyedTopicIsRefused) {
  idl::ReaderOptions own;
  own.receiver = 1;
  EXPECT_THROW(node.create_reader<idl::TickMsg>([](const idl::TickMsg&) {}, own),
               std::invalid_argument);
}

TEST_F(DdsConvertTest, ThrowingCallbackIsCountedNotPropagated) {
  node.create_reader<idl::ControlMsg>(
      [](const idl::ControlMsg&) { throw std::runtime_error("x"); });
  ASSERT_TRUE(round_trip(node, idl::ControlMsg{1, "abort"}));
  EXPECT_EQ(node.traffic().snapshot(idl::Topic::kControl).callback_errors, 1U);
}

}  // namespace
