/// Channel commands (otaform inject): one timeline event as JSON, checked against the run in
/// progress like a timeline entry, plus what only an injection can get wrong (a round that has
/// been run, a run with no rounds left).

#include "config/channel_command.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "config/scenario_document.h"
#include "config/scenario_loader.h"
#include "scenario_samples.h"

namespace otaform::config {
namespace {

using nlohmann::json;
using testing::error_of;
using ::testing::HasSubstr;

/// The generator scenario's run: 4 agents, T = 0.1, horizon 1 (10 rounds).
core::RunSpec small_run() { return parse_scenario(testing::generator_scenario(), ".").runs.at(0); }

core::ChannelEvent command(const std::string& body, int next_round = 3) {
  return parse_channel_command(body, small_run(), next_round, ".");
}

std::string refusal(const std::string& body, int next_round = 3) {
  return error_of([&] { command(body, next_round); });
}

TEST(ChannelCommand, WithoutRoundOrTimeItAppliesAtTheNextRoundBoundary) {
  const core::ChannelEvent e = command(R"({"coefficients": {"kind": "rayleigh"}})", 7);
  EXPECT_EQ(e.round, 7);
  ASSERT_TRUE(e.coefficients);
  ASSERT_TRUE(std::holds_alternative<core::RayleighCoefficients>(*e.coefficients));
  EXPECT_FALSE(e.topology);
  // The schema's defaults are filled in, as for a timeline entry, and the event document is
  // what a timeline would hold to replay it.
  EXPECT_EQ(std::get<core::RayleighCoefficients>(*e.coefficients).floor,
            core::RayleighCoefficients{}.floor);
  EXPECT_EQ(event_document(e)["round"], 7);
  EXPECT_EQ(event_document(e)["coefficients"]["kind"], "rayleigh");
}

TEST(ChannelCommand, ALaterRoundOrTimeIsKept) {
  EXPECT_EQ(command(R"({"leave": [1, 2], "round": 8})").round, 8);
  EXPECT_EQ(command(R"({"leave": [1, 2], "round": 8})").leave, (std::vector<int>{1, 2}));
  EXPECT_EQ(command(R"({"join": [0], "time": 0.55})").round, 6);  // first t_k >= 0.55
  EXPECT_EQ(command(R"({"impairments": {"slot_drift": 0.3}})").impairments->slot_drift, 0.3);
  EXPECT_EQ(command(R"({"topology": {"kind": "ring"}})").topology->kind, core::TopologyKind::kRing);
}

TEST(ChannelCommand, AnAcceptedCommandReadsBackFromItsEventDocument) {
  // What the orchestrator does for DIR/scenario.json: the resolved event, read as a command.
  for (const char* body :
       {R"({"leave": [1], "join": [], "round": 5})", R"({"coefficients": {"kind": "rayleigh"}})",
        R"({"join": [2]})", R"({"late": [0, 3], "held": [1], "round": 6})"}) {
    const json document = event_document(command(body));
    EXPECT_EQ(event_document(command(document.dump())), document) << body;
  }
}

TEST(ChannelCommand, SlotOutcomesAreEventsOfTheirRoundOnly) {
  const core::ChannelEvent e = command(R"({"late": [2], "held": [0, 1], "round": 9})");
  EXPECT_EQ(e.round, 9);
  EXPECT_EQ(e.late, (std::vector<int>{2}));
  EXPECT_EQ(e.held, (std::vector<int>{0, 1}));
  EXPECT_FALSE(e.changes_channel());
  EXPECT_THAT(refusal(R"({"late": [], "held": []})", 3), HasSubstr("expected at least one of"));
  EXPECT_THAT(refusal(R"({"late": [9]})", 3), HasSubstr("command.late[0] = 9"));
}

TEST(ChannelCommand, ARoundThatHasBeenRunIsRefused) {
  EXPECT_EQ(refusal(R"({"leave": [1], "round": 2})", 3),
            "command.round = 2, expected a round >= 3 (rounds before it have been run)");
  EXPECT_THAT(refusal(R"({"leave": [1], "time": 0.1})", 3),
              HasSubstr("command.time = 0.1, expected a round >= 3 (the first t_k >= time is "
                        "round 1, which has been run)"));
}

TEST(ChannelCommand, ARunWithNoRoundsLeftRefusesEveryCommand) {
  EXPECT_THAT(refusal(R"({"leave": [1]})", 10),
              HasSubstr("no round left to apply it to: run default has run all its 10 rounds"));
}

TEST(ChannelCommand, MalformedCommandsNameTheFieldAndTheExpectation) {
  EXPECT_THAT(refusal(R"({"coefficients": {"kind": "raleigh"}})"),
              HasSubstr("command.coefficients.kind = \"raleigh\", expected one of"));
  EXPECT_EQ(refusal(R"({"leave": [4]})"),
            "command.leave[0] = 4, expected an agent id in 0..3 (of 4 agents)");
  EXPECT_THAT(refusal(R"({"leave": [1], "round": 10})"),
              HasSubstr("command.round = 10, expected a round in 0..9 (the run's 10 rounds)"));
  EXPECT_THAT(refusal(R"({"leave": [1], "colour": "red"})"), HasSubstr("colour"));
  EXPECT_THAT(refusal(R"({"leave": [1)"), HasSubstr("command: invalid JSON at line 1"));
  EXPECT_THAT(refusal(R"([1, 2])"), HasSubstr("expected a channel event object"));
  EXPECT_THAT(refusal(R"({"round": 5})"),
              HasSubstr("expected at least one of \"topology\", \"coefficients\""));
  EXPECT_THAT(refusal(R"({"leave": [], "join": [], "round": 5})"),
              HasSubstr("expected at least one of \"topology\", \"coefficients\""));
  EXPECT_THAT(refusal(std::string(kMaxCommandBytes + 1, ' ')),
              HasSubstr("bytes, expected at most 65536"));
}

}  // namespace
}  // namespace otaform::config
