/// Channel models in scenario files: coefficient kinds, topologies, impairments and the timeline
/// (config/scenario.schema.json, config/run_resolver.cc), their errors and their documents.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <limits>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "config/scenario_document.h"
#include "config/scenario_loader.h"
#include "core/scenario.h"
#include "scenario_samples.h"
#include "temp_dir.h"

namespace otaform::config {
namespace {

using nlohmann::json;
using testing::error_of;
using testing::generator_scenario;
using ::testing::HasSubstr;

/// The generator scenario (4 agents, T = 0.1, horizon 1: 10 rounds) with `channel` as base channel.
json with_channel(const json& channel) {
  json doc = generator_scenario();
  doc["base"]["channel"] = channel;
  return doc;
}

core::ChannelSpec channel_of(const json& channel) {
  return parse_scenario(with_channel(channel), ".").runs.at(0).channel;
}

std::string channel_error(const json& channel) {
  return error_of([&] { parse_scenario(with_channel(channel), "."); });
}

TEST(ChannelConfig, WithoutNewFieldsTheChannelIsThePapers) {
  const core::ChannelSpec spec = channel_of(json::object());
  EXPECT_EQ(spec.topology.kind, core::TopologyKind::kErdosRenyi);
  ASSERT_TRUE(std::holds_alternative<core::UniformCoefficients>(spec.coefficients));
  EXPECT_EQ(std::get<core::UniformCoefficients>(spec.coefficients).xi_min, 0.0);
  EXPECT_FALSE(spec.impairments.outages.enabled());
  EXPECT_EQ(spec.impairments.dropout, 0.0);
  EXPECT_EQ(spec.impairments.slot_drift, 0.0);
  EXPECT_FALSE(spec.impairments.noise);
  EXPECT_TRUE(spec.timeline.empty());
  // ... and the resolved document has no impairments or timeline (hashes of older files hold).
  const json doc = run_document(parse_scenario(with_channel(json::object()), ".").runs.at(0));
  EXPECT_FALSE(doc["channel"].contains("impairments"));
  EXPECT_FALSE(doc["channel"].contains("timeline"));
}

TEST(ChannelConfig, FadingKindsTakeTheirParametersAndSchemaDefaults) {
  const auto rayleigh = std::get<core::RayleighCoefficients>(
      channel_of({{"coefficients", {{"kind", "rayleigh"}}}}).coefficients);
  EXPECT_EQ(rayleigh.saturation, core::RayleighCoefficients{}.saturation);
  EXPECT_EQ(rayleigh.floor, core::RayleighCoefficients{}.floor);

  const auto rician = std::get<core::RicianCoefficients>(
      channel_of({{"coefficients", {{"kind", "rician"}, {"k_factor", 6}, {"saturation", 2}}}})
          .coefficients);
  EXPECT_EQ(rician.k_factor, 6.0);
  EXPECT_EQ(rician.saturation, 2.0);
  EXPECT_EQ(rician.floor, core::RicianCoefficients{}.floor);

  const auto path = std::get<core::PathLossCoefficients>(
      channel_of(
          {{"coefficients", {{"kind", "path_loss"}, {"exponent", 2.5}, {"shadowing_db", 6}}}})
          .coefficients);
  EXPECT_EQ(path.exponent, 2.5);
  EXPECT_EQ(path.shadowing_db, 6.0);
  EXPECT_EQ(path.reference_distance, 1.0);
  EXPECT_EQ(path.floor, core::PathLossCoefficients{}.floor);

  const auto fixed = std::get<core::StaticCoefficients>(
      channel_of({{"coefficients", {{"kind", "static"}, {"xi_min", 0.2}}}}).coefficients);
  EXPECT_EQ(fixed.xi_min, 0.2);
}

TEST(ChannelConfig, GeometricAndSwitchingTopologiesResolve) {
  const auto geo = channel_of({{"topology", {{"kind", "geometric"}, {"radius", 4}}}}).topology;
  EXPECT_EQ(geo.kind, core::TopologyKind::kGeometric);
  EXPECT_EQ(geo.radius, 4.0);

  const auto generated = channel_of({{"topology", {{"kind", "switching"}}}}).topology;
  EXPECT_EQ(generated.kind, core::TopologyKind::kSwitching);
  EXPECT_EQ(generated.period, 3);
  EXPECT_TRUE(generated.sequence.empty());

  const json graphs = json::array({json::array({{0, 1}, {1, 2}}), json::array({{2, 3}, {3, 0}})});
  const auto listed =
      channel_of({{"topology", {{"kind", "switching"}, {"graphs", graphs}}}}).topology;
  EXPECT_EQ(listed.period, 2);
  ASSERT_EQ(listed.sequence.size(), 2u);
  EXPECT_EQ(listed.sequence[0](1, 0), 1.0);  // [transmitter 0, receiver 1]
  EXPECT_EQ(listed.sequence[0](0, 1), 0.0);
  EXPECT_EQ(listed.sequence[1](0, 3), 1.0);
  EXPECT_EQ(listed.sequence[1](2, 2), 1.0);  // self-loops implied
}

TEST(ChannelConfig, ImpairmentsResolve) {
  const auto imp = channel_of({{"impairments",
                                {{"outages", {{"p_good_bad", 0.1}, {"p_bad_good", 0.4}}},
                                 {"dropout", 0.05},
                                 {"slot_drift", 0.2},
                                 {"noise", {{"snr_db", 15}}}}}})
                       .impairments;
  EXPECT_EQ(imp.outages.p_good_bad, 0.1);
  EXPECT_EQ(imp.outages.p_bad_good, 0.4);
  EXPECT_EQ(imp.dropout, 0.05);
  EXPECT_EQ(imp.slot_drift, 0.2);
  EXPECT_TRUE(imp.noise);
  EXPECT_EQ(imp.snr_db, 15.0);
}

TEST(ChannelConfig, TimelineEventsAtRoundsAndTimesAreSortedByRound) {
  const json timeline =
      json::array({{{"time", 0.45}, {"coefficients", {{"kind", "rayleigh"}}}},
                   {{"round", 2}, {"leave", {1, 3}}},
                   {{"round", 7}, {"join", {1}}, {"topology", {{"kind", "ring"}}}},
                   {{"round", 3}, {"impairments", {{"dropout", 0.1}}}}});
  const auto events = channel_of({{"timeline", timeline}}).timeline;
  ASSERT_EQ(events.size(), 4u);
  EXPECT_EQ(events[0].round, 2);
  EXPECT_EQ(events[0].leave, (std::vector<int>{1, 3}));
  EXPECT_EQ(events[1].round, 3);
  ASSERT_TRUE(events[1].impairments);
  EXPECT_EQ(events[1].impairments->dropout, 0.1);
  EXPECT_EQ(events[2].round, 5);  // t_5 = 0.5 is the first instant >= 0.45
  ASSERT_TRUE(events[2].coefficients);
  ASSERT_TRUE(std::holds_alternative<core::RayleighCoefficients>(*events[2].coefficients));
  // defaults inside events too
  EXPECT_EQ(std::get<core::RayleighCoefficients>(*events[2].coefficients).saturation, 3.0);
  EXPECT_FALSE(events[2].topology);
  EXPECT_EQ(events[3].round, 7);
  ASSERT_TRUE(events[3].topology);
  EXPECT_EQ(events[3].topology->kind, core::TopologyKind::kRing);
}

TEST(ChannelConfig, ResolvedDocumentLoadsBackToTheSameSystemAndHash) {
  const json channel = {
      {"topology",
       {{"kind", "switching"},
        {"graphs", json::array({json::array({{0, 1}, {1, 2}}), json::array({{2, 3}, {3, 0}})})}}},
      {"coefficients", {{"kind", "rician"}, {"k_factor", 2}}},
      {"impairments",
       {{"outages", {{"p_good_bad", 0.1}, {"p_bad_good", 0.4}}}, {"noise", {{"snr_db", 20}}}}},
      {"timeline",
       json::array({{{"time", 0.3},
                     {"topology", {{"kind", "geometric"}, {"radius", 2}}},
                     {"coefficients", {{"kind", "path_loss"}}}},
                    {{"round", 1}, {"leave", {2}}},
                    {{"round", 4}, {"join", {2}}, {"impairments", {{"dropout", 0.2}}}}})}};
  const core::Scenario original = parse_scenario(with_channel(channel), ".");
  const core::Scenario reloaded = parse_scenario(resolved_document(original), ".");
  ASSERT_EQ(reloaded.runs.size(), 1u);
  EXPECT_TRUE(core::same_system(original.runs[0], reloaded.runs[0]));
  EXPECT_EQ(original.hash, reloaded.hash);
}

TEST(ChannelConfig, EveryChannelFieldChangesTheHashAndTheSystem) {
  const core::Scenario plain = parse_scenario(with_channel(json::object()), ".");
  const std::vector<json> changed = {
      {{"coefficients", {{"kind", "rayleigh"}}}},
      {{"topology", {{"kind", "geometric"}, {"radius", 1}}}},
      {{"impairments", {{"dropout", 0.1}}}},
      {{"impairments", {{"slot_drift", 0.1}}}},
      {{"impairments", {{"noise", {{"snr_db", 10}}}}}},
      {{"impairments", {{"outages", {{"p_good_bad", 0.1}, {"p_bad_good", 0.5}}}}}},
      {{"timeline", json::array({{{"round", 1}, {"leave", {0}}}})}},
  };
  for (const json& channel : changed) {
    const core::Scenario other = parse_scenario(with_channel(channel), ".");
    EXPECT_NE(other.hash, plain.hash) << channel.dump();
    EXPECT_FALSE(core::same_system(plain.runs[0], other.runs[0])) << channel.dump();
  }
}

/// A timeline with one event at round 4: agent 2 joins with the states `restore`.
json rejoin_timeline(const std::vector<json>& restore) {
  return {{"timeline", json::array({{{"round", 4}, {"join", {2}}, {"restore", restore}}})}};
}

/// Agent `agent`'s restore entry with `state` and the reference [1/3, 2].
json restore_entry(int agent, const json& state) {
  return {{"agent", agent}, {"state", state}, {"reference", {1.0 / 3.0, 2.0}}};
}

TEST(ChannelConfig, RestoreEntriesResolveToTheAgentsStatesExactly) {
  const json state = {0.1 + 0.2, 1e-300, -3.5};
  const auto events =
      channel_of(rejoin_timeline({restore_entry(2, state), restore_entry(0, state)})).timeline;
  ASSERT_EQ(events.size(), 1u);
  ASSERT_EQ(events[0].restore.size(), 2u);
  const core::StateRestore& r = events[0].restore[0];
  EXPECT_EQ(r.agent, 2);
  ASSERT_EQ(r.state.size(), 3);
  EXPECT_EQ(r.state(0), 0.1 + 0.2);
  EXPECT_EQ(r.state(1), 1e-300);
  EXPECT_EQ(r.state(2), -3.5);
  EXPECT_EQ(r.reference, core::Vec2(1.0 / 3.0, 2.0));
  EXPECT_EQ(events[0].restore[1].agent, 0);
  // A restore alone is no change of the channel.
  const json alone = {
      {"timeline",
       json::array({{{"round", 4}, {"restore", json::array({restore_entry(1, state)})}}})}};
  EXPECT_FALSE(channel_of(alone).timeline.at(0).changes_channel());
}

TEST(ChannelConfig, RestoreLoadsBackBitForBitFromTheResolvedDocumentText) {
  const json state = {0.1 + 0.2, 1e-300, 7.0 / 3.0};
  const core::Scenario original =
      parse_scenario(with_channel(rejoin_timeline({restore_entry(2, state)})), ".");
  const core::Scenario reloaded =
      parse_scenario(json::parse(resolved_document(original).dump()), ".");
  EXPECT_TRUE(core::same_system(original.runs[0], reloaded.runs[0]));
  EXPECT_EQ(original.hash, reloaded.hash);
  const core::StateRestore& r = reloaded.runs[0].channel.timeline.at(0).restore.at(0);
  EXPECT_EQ(r.state(0), 0.1 + 0.2);
  EXPECT_EQ(r.state(1), 1e-300);
  EXPECT_EQ(r.state(2), 7.0 / 3.0);
  EXPECT_EQ(r.reference.x(), 1.0 / 3.0);
}

TEST(ChannelConfig, ARestoredValueChangesTheHashAndTheSystem) {
  // 0.1 + 0.2 and 0.3 are one ulp apart.
  const core::Scenario a =
      parse_scenario(with_channel(rejoin_timeline({restore_entry(2, {0.1 + 0.2, 0, 0})})), ".");
  const core::Scenario b =
      parse_scenario(with_channel(rejoin_timeline({restore_entry(2, {0.3, 0, 0})})), ".");
  json other_reference = rejoin_timeline({restore_entry(2, {0.3, 0, 0})});
  other_reference["timeline"][0]["restore"][0]["reference"][1] = 2.5;
  const core::Scenario c = parse_scenario(with_channel(other_reference), ".");
  EXPECT_NE(a.hash, b.hash);
  EXPECT_NE(b.hash, c.hash);
  EXPECT_FALSE(core::same_system(a.runs[0], b.runs[0]));
  EXPECT_FALSE(core::same_system(b.runs[0], c.runs[0]));
}

// --- errors ---------------------------------------------------------------------------------

TEST(ChannelConfigErrors, RestoreAgentMustBeInTheSwarmAndRestoredOnce) {
  const json state = {0, 0, 0};
  EXPECT_EQ(channel_error(rejoin_timeline({restore_entry(4, state)})),
            "base.channel.timeline[0].restore[0].agent = 4, expected an agent id in 0..3 (of 4 "
            "agents)");
  EXPECT_EQ(channel_error(rejoin_timeline(
                {restore_entry(2, state), restore_entry(0, state), restore_entry(2, state)})),
            "base.channel.timeline[0].restore[2].agent = 2, expected each agent once per event "
            "(base.channel.timeline[0].restore[0] restores it already)");
}

TEST(ChannelConfigErrors, RestoreStateHasTheLengthOfTheAgentsPlatform) {
  const std::vector<std::pair<std::string, int>> platforms = {{"single_integrator", 2},
                                                              {"unicycle", 3},
                                                              {"differential_drive", 3},
                                                              {"car_like", 3},
                                                              {"double_integrator", 4}};
  for (const auto& [model, dim] : platforms) {
    json doc = with_channel(rejoin_timeline({restore_entry(2, {1, 2, 3, 4, 5})}));
    doc["base"]["agents"]["dynamics"] = {{"model", model}};
    EXPECT_EQ(error_of([&] { parse_scenario(doc, "."); }),
              "base.channel.timeline[0].restore[0].state = [1,2,3,4,5], expected " +
                  std::to_string(dim) + " numbers, the state of agent 2's " + model + " dynamics");
    doc["base"]["channel"]["timeline"][0]["restore"][0]["state"] = json(std::vector<int>(dim, 1));
    EXPECT_EQ(error_of([&] { parse_scenario(doc, "."); }), "<no error>") << model;
  }
}

TEST(ChannelConfigErrors, RestoreNeedsFiniteNumbersAndItsThreeFields) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(channel_error(rejoin_timeline({restore_entry(2, {0, nan, 0})})),
            "base.channel.timeline[0].restore[0].state[1] = null, expected a finite number");
  json infinite = restore_entry(2, {0, 0, 0});
  infinite["reference"][0] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(channel_error(rejoin_timeline({infinite})),
            "base.channel.timeline[0].restore[0].reference[0] = null, expected a finite number");
  EXPECT_EQ(channel_error(rejoin_timeline({{{"agent", 2}, {"state", {0, 0, 0}}}})),
            "base.channel.timeline[0].restore[0]: missing required field 'reference'");
  json short_reference = restore_entry(2, {0, 0, 0});
  short_reference["reference"] = json::array({1});
  EXPECT_THAT(channel_error(rejoin_timeline({short_reference})),
              HasSubstr("base.channel.timeline[0].restore[0].reference = [1], expected"));
  json extra = restore_entry(2, {0, 0, 0});
  extra["velocity"] = 1;
  EXPECT_THAT(channel_error(rejoin_timeline({extra})),
              HasSubstr("base.channel.timeline[0].restore[0]: unknown field 'velocity'"));
  EXPECT_THAT(channel_error(rejoin_timeline({restore_entry(2, {0, "x", 0})})),
              HasSubstr("base.channel.timeline[0].restore[0].state[1] = \"x\", expected"));
}

TEST(ChannelConfigErrors, RicianNeedsItsKFactor) {
  EXPECT_EQ(channel_error({{"coefficients", {{"kind", "rician"}}}}),
            "base.channel.coefficients: missing required field 'k_factor'");
}

TEST(ChannelConfigErrors, OutOfRangeFadingParametersAreNamed) {
  EXPECT_THAT(channel_error({{"coefficients", {{"kind", "rayleigh"}, {"floor", 0}}}}),
              HasSubstr("base.channel.coefficients.floor = 0, expected a floor 0 < floor <= 1"));
  EXPECT_THAT(channel_error({{"coefficients", {{"kind", "path_loss"}, {"k_factor", 1}}}}),
              HasSubstr("unknown field 'k_factor'"));
}

TEST(ChannelConfigErrors, GeometricNeedsARadius) {
  EXPECT_EQ(channel_error({{"topology", {{"kind", "geometric"}}}}),
            "base.channel.topology: missing required field 'radius'");
}

TEST(ChannelConfigErrors, SwitchingPeriodAboveTheSwarmSizeIsRejected) {
  EXPECT_EQ(channel_error({{"topology", {{"kind", "switching"}, {"period", 5}}}}),
            "base.channel.topology.period = 5, expected 2 <= period <= n = 4 (each round's "
            "receivers are the agents i = k mod period)");
}

TEST(ChannelConfigErrors, SwitchingGraphsMustUniteIntoAStronglyConnectedGraph) {
  const json graphs = json::array({json::array({{0, 1}}), json::array({{1, 2}, {2, 3}})});
  EXPECT_THAT(channel_error({{"topology", {{"kind", "switching"}, {"graphs", graphs}}}}),
              HasSubstr("expected graphs whose union is strongly connected"));
  const json bad_id = json::array({json::array({{0, 9}}), json::array({{1, 2}})});
  EXPECT_EQ(
      channel_error({{"topology", {{"kind", "switching"}, {"graphs", bad_id}}}}),
      "base.channel.topology.graphs[0][0][1] = 9, expected an agent id in 0..3 (of 4 agents)");
  EXPECT_THAT(
      channel_error({{"topology",
                      {{"kind", "switching"},
                       {"period", 3},
                       {"graphs", json::array({json::array({{0, 1}}), json::array({{1, 0}})})}}}}),
      HasSubstr("base.channel.topology.period = 3, expected period = 2"));
}

TEST(ChannelConfigErrors, ImpairmentRangesAreChecked) {
  EXPECT_EQ(channel_error({{"impairments", {{"dropout", 1}}}}),
            "base.channel.impairments.dropout = 1, expected a dropout probability 0 <= q < 1 (a "
            "transmitter misses a round)");
  EXPECT_EQ(channel_error({{"impairments", {{"noise", json::object()}}}}),
            "base.channel.impairments.noise: missing required field 'snr_db'");
  EXPECT_THAT(channel_error({{"impairments", {{"fading", 1}}}}),
              HasSubstr("base.channel.impairments: unknown field 'fading'"));
}

TEST(ChannelConfigErrors, EventNeedsExactlyOneOfRoundAndTime) {
  EXPECT_THAT(
      channel_error({{"timeline", json::array({{{"round", 1}, {"time", 0.1}, {"leave", {0}}}})}}),
      HasSubstr("base.channel.timeline[0] = "));
  EXPECT_THAT(channel_error({{"timeline", json::array({{{"leave", {0}}, {"join", {1}}}})}}),
              HasSubstr("expected exactly one of \"round\" and \"time\""));
}

TEST(ChannelConfigErrors, EventsBeyondTheRunAreRejected) {
  EXPECT_EQ(channel_error({{"timeline", json::array({{{"round", 10}, {"leave", {0}}}})}}),
            "base.channel.timeline[0].round = 10, expected a round in 0..9 (the run's 10 rounds)");
  EXPECT_THAT(channel_error({{"timeline", json::array({{{"time", 0.95}, {"leave", {0}}}})}}),
              HasSubstr("base.channel.timeline[0].time = 0.95, expected a time <= t_9"));
}

TEST(ChannelConfigErrors, EventAgentIdsMustBeInTheSwarm) {
  EXPECT_EQ(channel_error({{"timeline", json::array({{{"round", 1}, {"leave", {4}}}})}}),
            "base.channel.timeline[0].leave[0] = 4, expected an agent id in 0..3 (of 4 agents)");
}

TEST(ChannelConfigErrors, EventWithNothingToDoIsRejected) {
  EXPECT_THAT(channel_error({{"timeline", json::array({{{"round", 1}}})}}),
              HasSubstr("base.channel.timeline[0]"));
}

TEST(ChannelConfigErrors, EventModelsAreCheckedLikeTheBaseChannel) {
  EXPECT_EQ(
      channel_error(
          {{"timeline", json::array({{{"round", 1}, {"coefficients", {{"kind", "rician"}}}}})}}),
      "base.channel.timeline[0].coefficients: missing required field 'k_factor'");
}

TEST(ChannelConfig, ReadyScenariosLoad) {
  for (const char* name :
       {"static.json", "rayleigh.json", "rician.json", "path_loss.json", "outages.json",
        "dropout.json", "slot_impairments.json", "switching.json", "timeline.json"}) {
    SCOPED_TRACE(name);
    EXPECT_NO_THROW(load_scenario(std::filesystem::path(OTAFORM_REPO_DIR) / "scenarios" / name));
  }
}

}  // namespace
}  // namespace otaform::config

namespace otaform::config {
namespace {

using nlohmann::json;
using testing::error_of;

TEST(RadioConfig, ReadsPowerAndRangeInBothSpellings) {
  const core::ChannelSpec box = channel_of(
      json::parse(R"({"radio": {"power": 2.5, "range": {"x": [-10, 30], "y": [-5, 5]}}})"));
  ASSERT_TRUE(box.radio.has_value());
  EXPECT_EQ(box.radio->power, 2.5);
  EXPECT_EQ(box.radio->lo, core::Vec2(-10, -5));
  EXPECT_EQ(box.radio->hi, core::Vec2(30, 5));

  const core::ChannelSpec square =
      channel_of(json::parse(R"({"radio": {"range": {"half_width": 20, "center": [1, -2]}}})"));
  ASSERT_TRUE(square.radio.has_value());
  EXPECT_EQ(square.radio->power, 1.0) << "the schema's default";
  EXPECT_EQ(square.radio->lo, core::Vec2(-19, -22));
  EXPECT_EQ(square.radio->hi, core::Vec2(21, 18));
  EXPECT_EQ(channel_of(json::parse(R"({"radio": {"range": {"half_width": 3}}})")).radio->lo,
            core::Vec2(-3, -3))
      << "centred at the origin by default";
}

TEST(RadioConfig, ReadsDuplexWithItsDefaults) {
  const core::ChannelSpec plain = channel_of(json::object());
  EXPECT_FALSE(plain.radio.has_value());
  EXPECT_EQ(plain.duplex.groups, 1);
  EXPECT_FALSE(plain.duplex.half());

  const core::DuplexSpec two = channel_of(json::parse(R"({"duplex": {"groups": 2}})")).duplex;
  EXPECT_EQ(two.groups, 2);
  EXPECT_EQ(two.assignment, core::GroupAssignment::kRandom);
  EXPECT_EQ(two.self_weight, 1.0);

  const core::DuplexSpec rotating =
      channel_of(json::parse(
                     R"({"duplex": {"groups": 4, "assignment": "rotating", "self_weight": 0.25}})"))
          .duplex;
  EXPECT_EQ(rotating.groups, 4);
  EXPECT_EQ(rotating.assignment, core::GroupAssignment::kRotating);
  EXPECT_EQ(rotating.self_weight, 0.25);
}

TEST(RadioConfig, BadRadioAndDuplexNameTheFieldTheValueAndWhatWasExpected) {
  EXPECT_EQ(channel_error(json::parse(R"({"radio": {"power": 0, "range": {"half_width": 1}}})")),
            "base.channel.radio.power = 0, expected a transmit power budget 0 < P <= 1e9");
  EXPECT_EQ(channel_error(json::parse(R"({"radio": {"power": -3, "range": {"half_width": 1}}})")),
            "base.channel.radio.power = -3, expected a transmit power budget 0 < P <= 1e9");
  EXPECT_EQ(channel_error(json::parse(R"({"radio": {"range": {"x": [5, 5], "y": [0, 1]}}})")),
            "base.channel.radio.range.x = [5,5], expected a range [lo, hi] with lo < hi (the x "
            "powers map lo to 0 and hi to the budget P)");
  EXPECT_EQ(channel_error(json::parse(R"({"radio": {"range": {"x": [0, 1], "y": [2, -2]}}})")),
            "base.channel.radio.range.y = [2,-2], expected a range [lo, hi] with lo < hi (the y "
            "powers map lo to 0 and hi to the budget P)");
  EXPECT_EQ(channel_error(json::parse(R"({"radio": {"range": {"half_width": 0}}})")),
            "base.channel.radio.range.half_width = 0, expected a half-width 0 < h <= 1e9 in "
            "metres");
  EXPECT_EQ(channel_error(json::parse(R"({"radio": {"power": 1}})")),
            "base.channel.radio: missing required field 'range'");
  EXPECT_EQ(channel_error(json::parse(R"({"duplex": {"groups": 0}})")),
            "base.channel.duplex.groups = 0, expected an integer group count G >= 1 (1: full "
            "duplex)");
  EXPECT_EQ(channel_error(json::parse(R"({"duplex": {"groups": 5}})")),
            "base.channel.duplex.groups = 5, expected a group count 1 <= G <= n = 4 (1: full "
            "duplex; each of G sub-rounds has its transmitters)");
  EXPECT_EQ(channel_error(json::parse(R"({"duplex": {"groups": 2, "self_weight": 0}})")),
            "base.channel.duplex.self_weight = 0, expected a self weight 0 < w <= 1e9");
  EXPECT_EQ(channel_error(json::parse(R"({"duplex": {"groups": 2, "assignment": "fixed"}})")),
            "base.channel.duplex.assignment = \"fixed\", expected one of random, rotating");
}

TEST(RadioConfig, TheNodeToNodeProtocolRefusesARadio) {
  EXPECT_EQ(
      channel_error(
          json::parse(R"({"protocol": "node_to_node", "radio": {"range": {"half_width": 9}}})")),
      "base.channel.radio: expected no radio with protocol node_to_node (its link messages are "
      "decoded digitally; the over-the-air run counts node-to-node transmissions beside its "
      "own)");
  EXPECT_THAT(
      channel_error(json::parse(R"({"protocol": "node_to_node", "duplex": {"groups": 2}})")),
      ::testing::StartsWith("base.channel.duplex: expected no duplex with protocol node_to_node"));
}

TEST(RadioConfig, TheResolvedDocumentCarriesRadioAndDuplexAndReadsBackTheSame) {
  const json channel = json::parse(
      R"({"radio": {"power": 3, "range": {"half_width": 7}},
          "duplex": {"groups": 3, "assignment": "rotating", "self_weight": 2},
          "impairments": {"noise": {"snr_db": 20}}})");
  const core::Scenario scenario = parse_scenario(with_channel(channel), ".");
  const json doc = run_document(scenario.runs.at(0));
  EXPECT_EQ(doc["channel"]["radio"],
            json::parse(R"({"power": 3.0, "range": {"x": [-7.0, 7.0], "y": [-7.0, 7.0]},
                            "min_power": 0.0})"));
  EXPECT_EQ(doc["channel"]["duplex"],
            json::parse(R"({"groups": 3, "assignment": "rotating", "self_weight": 2.0})"));
  // The document is a scenario base again (what a deadline run writes to DIR/scenario.json).
  json again = with_channel(doc["channel"]);
  again["base"]["agents"] = doc["agents"];
  const core::RunSpec back = parse_scenario(again, ".").runs.at(0);
  EXPECT_TRUE(core::same_system(back, scenario.runs.at(0)));
  // Without them the document is as before (hashes of older files hold).
  const json plain = run_document(parse_scenario(with_channel(json::object()), ".").runs.at(0));
  EXPECT_FALSE(plain["channel"].contains("radio"));
  EXPECT_FALSE(plain["channel"].contains("duplex"));
}

}  // namespace
}  // namespace otaform::config
