#include "channel/commands.h"

#include <gtest/gtest.h>

#include <string>

#include "config/scenario_loader.h"
#include "core/schedule.h"
#include "scenario_samples.h"

namespace otaform::channel {
namespace {

/// Four unicycles, T = 0.1, horizon 1: one run of 10 rounds.
core::Scenario small_scenario() {
  return config::parse_scenario(config::testing::generator_scenario(), ".");
}

idl::ChannelCommandMsg command(const std::string& body, std::uint32_t seq = 1) {
  idl::ChannelCommandMsg msg;
  msg.issuer = "inject-7";
  msg.seq = seq;
  msg.body = body;
  return msg;
}

TEST(DecideCommand, AnAcceptedCommandAppliesFromItsRoundWithTheInjectionToAdd) {
  const core::Scenario scenario = small_scenario();
  const core::RunSpec& run = scenario.runs.at(0);

  const CommandDecision next = decide_command(command(R"({"coefficients": {"kind": "rayleigh"}})"),
                                              scenario, {0, 3}, 0, ".");
  ASSERT_TRUE(next.injection.has_value()) << next.ack.reason;
  EXPECT_TRUE(next.ack.accepted);
  EXPECT_EQ(next.ack.issuer, "inject-7");
  EXPECT_EQ(next.ack.seq, 1U);
  EXPECT_EQ(next.ack.run, 0U);
  EXPECT_EQ(next.ack.applied_round, 3U);  // the next round boundary
  EXPECT_EQ(next.ack.applied_t, core::Schedule(run.timing, run.seed).t(3));
  EXPECT_EQ(next.injection->event.round, 3);
  EXPECT_EQ(next.injection->record.at("issuer"), "inject-7");
  EXPECT_EQ(next.injection->record.at("event").at("coefficients").at("kind"), "rayleigh");
  EXPECT_EQ(nlohmann::json::parse(next.ack.event), next.injection->record.at("event"));

  const CommandDecision later =
      decide_command(command(R"({"leave": [2], "round": 8})"), scenario, {0, 3}, 5, ".");
  ASSERT_TRUE(later.injection.has_value()) << later.ack.reason;
  EXPECT_EQ(later.ack.applied_round, 8U);
  EXPECT_EQ(later.injection->event.leave, std::vector<int>{2});
}

TEST(DecideCommand, RefusalsSayWhyAndAddNothing) {
  const core::Scenario scenario = small_scenario();
  const auto refused = [&](const std::string& body, idl::RoundId current, std::size_t accepted) {
    const CommandDecision d = decide_command(command(body), scenario, current, accepted, ".");
    EXPECT_FALSE(d.ack.accepted) << body;
    EXPECT_FALSE(d.injection.has_value()) << body;
    EXPECT_EQ(d.ack.run, current.run);
    return d.ack.reason;
  };
  const std::string ok = R"({"coefficients": {"kind": "rayleigh"}})";

  EXPECT_EQ(refused(ok, {1, 0}, 0),
            "the deployment has run all its 1 runs: no run in progress to apply it to");
  EXPECT_EQ(refused(ok, {0, 2}, kMaxInjectionsPerRun),
            "run " + scenario.runs[0].slug + " has accepted 256 commands, the most one run takes");
  EXPECT_NE(refused(R"({"leave": [2], "round": 1})", {0, 4}, 0).find("command.round = 1"),
            std::string::npos);
  EXPECT_NE(refused(R"({"coefficients": {"kind": "raleigh"}})", {0, 4}, 0)
                .find("command.coefficients.kind"),
            std::string::npos);
  EXPECT_FALSE(refused("not json", {0, 4}, 0).empty());
}

idl::ChannelRestoreMsg restore(std::uint32_t run, std::uint32_t round, const std::string& events) {
  idl::ChannelRestoreMsg msg;
  msg.accepted = true;
  msg.run = run;
  msg.round = round;
  msg.events = events;
  return msg;
}

TEST(TakeOver, TheLostServicesEventsBecomeInjectionsAnswersDeparturesAndReturns) {
  const core::Scenario scenario = small_scenario();
  const core::RunSpec& run = scenario.runs.at(0);
  const std::string events = R"([
    {"issuer": "inject-2", "seq": 5, "event": {"round": 2, "coefficients": {"kind": "rayleigh"}}},
    {"issuer": "channel", "seq": 1, "cause": "no broadcast", "agent": 3,
     "event": {"round": 4, "leave": [3]}},
    {"issuer": "channel", "seq": 2, "cause": "back", "agent": 3,
     "event": {"round": 7, "join": [3], "restore": [{"agent": 3, "state": [0.5, 1.5, 0.25],
                                                    "reference": [0, 1]}]}}
  ])";

  const Takeover takeover = take_over(restore(0, 8, events), scenario, ".");

  ASSERT_EQ(takeover.error, "");
  ASSERT_EQ(takeover.injections.size(), 3U);
  EXPECT_EQ(takeover.injections[0].event.round, 2);
  EXPECT_EQ(takeover.injections[1].record.at("cause"), "no broadcast");
  EXPECT_EQ(takeover.own_events, 2U);
  EXPECT_EQ(takeover.departures, (std::vector<std::pair<std::size_t, int>>{{3, 4}}));
  EXPECT_EQ(takeover.returns, (std::vector<std::pair<std::size_t, int>>{{3, 7}}));
  ASSERT_EQ(takeover.answers.size(), 1U);
  EXPECT_EQ(takeover.answers[0].issuer, "inject-2");
  EXPECT_EQ(takeover.answers[0].seq, 5U);
  EXPECT_TRUE(takeover.answers[0].accepted);
  EXPECT_EQ(takeover.answers[0].applied_round, 2U);
  EXPECT_EQ(takeover.answers[0].applied_t, core::Schedule(run.timing, run.seed).t(2));
  EXPECT_TRUE(take_over(restore(0, 10, ""), scenario, ".").error.empty());  // nothing to take
}

TEST(TakeOver, AnAnswerItCannotTakeSaysWhy) {
  const core::Scenario scenario = small_scenario();
  EXPECT_EQ(take_over(restore(1, 0, ""), scenario, ".").error,
            "run 1 round 0 is not in the scenario");
  EXPECT_EQ(take_over(restore(0, 11, ""), scenario, ".").error,
            "run 0 round 11 is not in the scenario");
  EXPECT_EQ(take_over(restore(0, 3, R"({"round": 1})"), scenario, ".").error,
            "its events are not a JSON array");
  const Takeover bad = take_over(
      restore(0, 3, R"([{"issuer": "x", "seq": 1, "event": {"round": 1, "leave": [9]}}])"),
      scenario, ".");
  EXPECT_EQ(bad.error.rfind("an event it handed over: ", 0), 0U) << bad.error;
  EXPECT_TRUE(bad.injections.empty());
}

TEST(CommandAnswers, ACommandThatComesAgainIsAnsweredAsBefore) {
  CommandAnswers answers(8);
  idl::ChannelCommandAckMsg first;
  first.accepted = true;
  first.applied_round = 4;
  EXPECT_EQ(answers.find({"a", 1}), nullptr);
  answers.remember({"a", 1}, first);
  idl::ChannelCommandAckMsg again;
  again.reason = "refused the second time";
  EXPECT_TRUE(answers.remember({"a", 1}, again).accepted);  // the first answer stands
  ASSERT_NE(answers.find({"a", 1}), nullptr);
  EXPECT_EQ(answers.find({"a", 1})->applied_round, 4U);
  EXPECT_EQ(answers.find({"b", 1}), nullptr);  // another issuer's seq 1
  EXPECT_EQ(answers.size(), 1U);
}

TEST(CommandAnswers, TheOldestAreForgottenBeyondWhatIsKept) {
  CommandAnswers answers(3);
  for (std::uint32_t seq = 0; seq < 5; ++seq) answers.remember({"a", seq}, {});
  EXPECT_EQ(answers.size(), 3U);
  EXPECT_EQ(answers.find({"a", 0}), nullptr);
  EXPECT_EQ(answers.find({"a", 1}), nullptr);
  EXPECT_NE(answers.find({"a", 2}), nullptr);
  EXPECT_NE(answers.find({"a", 4}), nullptr);
}

}  // namespace
}  // namespace otaform::channel
