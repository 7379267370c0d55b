/// Channel commands (otaform inject): one timeline event as JSON, checked against the run in
/// progress like a timeline entry, plus what only an injection can get wrong (a round that has
/// been run, a run with no rounds left).

#include "config/channel_command.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <limits>
#include <string>
#include <vector>

#include "config/scenario_document.h"
#include "config/scenario_loader.h"
#include "scenario_samples.h"

namespace otaform::config {
namespace {

using nlohmann::json;
using ::testing::EndsWith;
using testing::error_of;
using ::testing::HasSubstr;
using ::testing::StartsWith;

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

/// A recorded rejoin of agent 2 at round 8 (the generator's agents are unicycles: 3 numbers).
json recorded_rejoin() {
  return json::parse(R"({"round": 8, "join": [2], "restore": [
      {"agent": 2, "state": [0.30000000000000004, 1e-300, -2], "reference": [0.1, 0.2]}]})");
}

TEST(ChannelCommand, ARestoreCannotBeInjected) {
  const std::string why =
      ", expected no restore in a command: a restore is recorded by a deployment when an agent "
      "rejoins (otaform-agent --rejoin), it cannot be injected (the running agents would not "
      "apply it)";
  EXPECT_THAT(refusal(recorded_rejoin().dump()), StartsWith("command.restore = [{\"agent\":2,"));
  EXPECT_THAT(refusal(recorded_rejoin().dump()), EndsWith(why));
  EXPECT_EQ(refusal(R"({"restore": []})"), "command.restore = []" + why);
}

TEST(RecordedEvent, ARecordedRestoreReadsBackFromItsEventDocument) {
  const core::ChannelEvent e = parse_recorded_event(recorded_rejoin(), small_run(), ".");
  EXPECT_EQ(e.round, 8);
  EXPECT_EQ(e.join, (std::vector<int>{2}));
  ASSERT_EQ(e.restore.size(), 1u);
  EXPECT_EQ(e.restore[0].state(0), 0.1 + 0.2);
  EXPECT_EQ(e.restore[0].state(1), 1e-300);
  EXPECT_EQ(e.restore[0].reference, core::Vec2(0.1, 0.2));
  const json document = event_document(e);
  EXPECT_EQ(event_document(parse_recorded_event(json::parse(document.dump()), small_run(), ".")),
            document);
}

TEST(RecordedEvent, ResolvesLikeATimelineEntryAtAnyRoundOfTheRun) {
  // What a command would be refused for as already run is a record of what happened.
  EXPECT_EQ(
      parse_recorded_event(json::parse(R"({"round": 0, "late": [1]})"), small_run(), ".").late,
      (std::vector<int>{1}));
  EXPECT_EQ(
      parse_recorded_event(json::parse(R"({"round": 2, "leave": [3]})"), small_run(), ".").round,
      2);
  const auto error = [](const std::string& text) {
    return error_of([&] { parse_recorded_event(json::parse(text), small_run(), "."); });
  };
  EXPECT_EQ(error(R"({"round": 10, "leave": [1]})"),
            "event.round = 10, expected a round in 0..9 (the run's 10 rounds)");
  EXPECT_EQ(
      error(R"({"round": 1, "restore": [{"agent": 2, "state": [0, 0], "reference": [0, 0]}]})"),
      "event.restore[0].state = [0,0], expected 3 numbers, the state of agent 2's unicycle "
      "dynamics");
  EXPECT_THAT(error(R"([1])"), HasSubstr("event = [1], expected a channel event object"));
  json nan_state = recorded_rejoin();
  nan_state["restore"][0]["state"][2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(error_of([&] { parse_recorded_event(nan_state, small_run(), "."); }),
            "event.restore[0].state[2] = null, expected a finite number");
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
