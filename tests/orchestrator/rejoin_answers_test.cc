#include "orchestrator/rejoin_answers.h"

#include <gtest/gtest.h>

#include <chrono>
#include <variant>

namespace otaform::orchestrator {
namespace {

using Clock = RejoinAnswers::Clock;
const Clock::time_point kAsked = Clock::time_point() + std::chrono::hours(1);

idl::StatusMsg status(const std::string& state, const std::string& detail) {
  idl::StatusMsg s;
  s.name = "agent-3";
  s.role = idl::kRoleAgent;
  s.id = 3;
  s.state = state;
  s.detail = detail;
  return s;
}

idl::AgentReportMsg report_of_round(std::uint32_t round) {
  idl::AgentReportMsg m;
  m.agent = 3;
  m.round = round;
  m.t = 0.1 * round;
  m.state = core::State::Constant(3, 0.25);
  m.reference = core::Vec2(1.5, -2.0);
  return m;
}

const RejoinDecision kAccept{RejoinVerdict::kAccept, ""};
const RejoinDecision kRefuse{RejoinVerdict::kRefuse, "agent 3 reported again: it is alive"};

TEST(RejoinNonce, OnlyARejoiningStatusWithAnUnsignedNonceAsks) {
  EXPECT_EQ(rejoin_nonce(status("rejoining", R"({"nonce": 7})")), 7u);
  EXPECT_FALSE(rejoin_nonce(status("ready", R"({"nonce": 7})")));
  EXPECT_FALSE(rejoin_nonce(status("rejoining", R"({"nonce": -7})")));
  EXPECT_FALSE(rejoin_nonce(status("rejoining", R"({"nonce": "7"})")));
  EXPECT_FALSE(rejoin_nonce(status("rejoining", R"({"other": 7})")));
  EXPECT_FALSE(rejoin_nonce(status("rejoining", "not json")));
  EXPECT_FALSE(rejoin_nonce(status("rejoining", "[7]")));
}

TEST(AgentRestoreAnswer, AnAcceptedAgentResumesFromItsLatestReport) {
  const idl::AgentReportMsg last = report_of_round(12);
  for (const bool deadline : {false, true}) {
    const idl::AgentRestoreMsg m = agent_restore_answer(2, 41, 3, kAccept, &last, deadline);

    EXPECT_TRUE(m.accepted);
    EXPECT_EQ(m.agent, 3);
    EXPECT_EQ(m.nonce, 41u);
    EXPECT_EQ(m.run, 2u);
    EXPECT_EQ(m.round, 12u);
    EXPECT_DOUBLE_EQ(m.t, 1.2);
    EXPECT_EQ(m.state, last.state);
    EXPECT_EQ(m.reference, last.reference);
    EXPECT_EQ(m.at_next_tick, deadline);
    EXPECT_TRUE(m.reason.empty());
    // Lockstep and paced clocks record the restart; a deadline run went on without the agent.
    const auto record = restart_record(m);
    if (deadline) {
      EXPECT_FALSE(record);
    } else {
      ASSERT_TRUE(record);
      EXPECT_EQ(*record, (nlohmann::json{{"agent", 3}, {"round", 12}, {"t", last.t}}));
    }
  }
}

TEST(AgentRestoreAnswer, ARefusalSaysWhyAndCarriesNoState) {
  const idl::AgentReportMsg last = report_of_round(12);

  const idl::AgentRestoreMsg m = agent_restore_answer(0, 5, 3, kRefuse, &last, false);

  EXPECT_FALSE(m.accepted);
  EXPECT_EQ(m.reason, kRefuse.reason);
  EXPECT_EQ(m.round, 0u);
  EXPECT_EQ(m.nonce, 5u);
  // Accepted with nothing to resume from: refused, and it says so.
  const idl::AgentRestoreMsg none = agent_restore_answer(0, 5, 3, kAccept, nullptr, false);
  EXPECT_FALSE(none.accepted);
  EXPECT_NE(none.reason.find("no report of agent 3"), std::string::npos) << none.reason;
}

TEST(ChannelRestoreAnswer, AnAcceptedChannelTakesOverAtTheFirstRoundNotReported) {
  const nlohmann::json events = {{{"round", 2}, {"drop", {{"agent", 1}}}}};
  core::TimingSpec timing;
  timing.T_min = timing.T_max = 0.1;
  timing.horizon = 0.5;
  const core::Schedule schedule(timing, 1);

  const idl::ChannelRestoreMsg m = channel_restore_answer(1, 9, kAccept, 4, events);

  EXPECT_TRUE(m.accepted);
  EXPECT_EQ(m.run, 1u);
  EXPECT_EQ(m.nonce, 9u);
  EXPECT_EQ(m.round, 4u);
  EXPECT_EQ(nlohmann::json::parse(m.events), events);
  EXPECT_EQ(restart_record(m, schedule),
            (nlohmann::json{{"process", "channel"}, {"round", 4}, {"t", schedule.t(4)}}));
  const idl::ChannelRestoreMsg refused = channel_restore_answer(1, 9, kRefuse, 4, events);
  EXPECT_FALSE(refused.accepted);
  EXPECT_EQ(refused.reason, kRefuse.reason);
  EXPECT_TRUE(refused.events.empty());
}

TEST(RejoinAnswers, AnAnswerGoesOutAgainOnceASecondHasPassed) {
  RejoinAnswers answers;
  const RejoinKey key{"agent-3", 41};
  EXPECT_FALSE(answers.answered(key));
  EXPECT_EQ(answers.resend_due(key, kAsked), nullptr);

  idl::AgentRestoreMsg m;
  m.agent = 3;
  m.nonce = 41;
  answers.sent(key, m, kAsked);

  EXPECT_TRUE(answers.answered(key));
  EXPECT_FALSE(answers.answered({"agent-3", 42}));  // another attempt of the same agent
  EXPECT_EQ(answers.resend_due(key, kAsked + std::chrono::milliseconds(999)), nullptr);
  const auto* again = answers.resend_due(key, kAsked + std::chrono::seconds(1));
  ASSERT_NE(again, nullptr);
  EXPECT_EQ(std::get<idl::AgentRestoreMsg>(*again).nonce, 41u);
  // Sent again at 1 s: the next is due at 2 s.
  EXPECT_EQ(answers.resend_due(key, kAsked + std::chrono::milliseconds(1500)), nullptr);
  EXPECT_NE(answers.resend_due(key, kAsked + std::chrono::seconds(2)), nullptr);
}

TEST(RejoinAnswers, AWaitIsSaidOnce) {
  RejoinAnswers answers;
  EXPECT_TRUE(answers.first_wait({"channel", 1}));
  EXPECT_FALSE(answers.first_wait({"channel", 1}));
  EXPECT_TRUE(answers.first_wait({"channel", 2}));
}

TEST(PendingRestarts, ARestartIsRecordedOnceItsReplacementReportsAndOnlyTheLatest) {
  PendingRestarts restarts;
  restarts.took_place(Place::of_agent(1));  // nothing accepted: nothing recorded
  restarts.accepted(Place::of_agent(1), {{"agent", 1}, {"round", 2}});
  restarts.accepted(Place::of_agent(1), {{"agent", 1}, {"round", 3}});  // the first one died
  restarts.accepted(Place::of_channel(), {{"process", "channel"}, {"round", 4}});
  EXPECT_TRUE(restarts.restarts().empty());

  restarts.took_place(Place::of_agent(1));
  restarts.took_place(Place::of_agent(1));  // once

  EXPECT_EQ(restarts.restarts(), nlohmann::json::parse(R"([{"agent": 1, "round": 3}])"));
  restarts.took_place(Place::of_channel());
  EXPECT_EQ(restarts.restarts().size(), 2u);
  EXPECT_EQ(restarts.restarts()[1]["process"], "channel");
}

}  // namespace
}  // namespace otaform::orchestrator
