/// Scenario values that would wrap an integer around, run for hours, exhaust memory or loop
/// forever are refused when the scenario is loaded, naming the field, the value and the limit
/// (config/limits.h, docs/limits.md).

#include "config/limits.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "config/channel_command.h"
#include "config/json_file.h"
#include "config/scenario_loader.h"
#include "scenario_samples.h"

namespace otaform::config {
namespace {

using nlohmann::json;
using testing::error_of;
using testing::explicit_scenario;
using testing::generator_scenario;
using ::testing::HasSubstr;

/// The error of loading the generator scenario with `patch` merged into its base.
std::string error_with(const json& patch, json doc = generator_scenario()) {
  doc["base"].merge_patch(patch);
  return error_of([&] { parse_scenario(doc, "."); });
}

/// The same, from the text of a document (integers too wide for json literals in C++).
std::string error_of_text(const std::string& text) {
  return error_of([&] { parse_scenario(parse_json_text(text, "doc.json"), "."); });
}

json timeline_event(const json& event) {
  return {{"channel", {{"timeline", json::array({event})}}}};
}

TEST(Limits, IntegersAreCheckedAtTheirFullWidth) {
  // 4294967296 = 2^32 and 4294967496 = 2^32 + 200 used to become round 0 and round 200.
  EXPECT_THAT(error_with(timeline_event({{"round", 4294967296ULL}, {"leave", {1}}})),
              HasSubstr("base.channel.timeline[0].round = 4294967296, expected a round in 0..9"));
  EXPECT_THAT(error_with(timeline_event({{"round", 4294967496ULL}, {"leave", {1}}})),
              HasSubstr("expected a round in 0..9"));
  EXPECT_THAT(error_with(timeline_event({{"round", 1}, {"leave", {4294967296ULL}}})),
              HasSubstr("timeline[0].leave[0] = 4294967296, expected an agent id in 0..3"));
  EXPECT_THAT(error_with(timeline_event({{"round", 1}, {"join", {4294967297ULL}}})),
              HasSubstr("join[0] = 4294967297, expected an agent id in 0..3"));
  EXPECT_THAT(error_with({{"channel",
                           {{"topology",
                             {{"kind", "switching"},
                              {"graphs", {{{0, 1}, {1, 2}}, {{2, 3}, {4294967296ULL, 0}}}}}}}}}),
              HasSubstr("graphs[1][1][0] = 4294967296, expected an agent id in 0..3"));
  EXPECT_THAT(
      error_with({{"channel", {{"topology", {{"kind", "switching"}, {"period", 4294967298ULL}}}}}}),
      HasSubstr("period = 4294967298, expected an integer period"));
  json listed = explicit_scenario();
  listed["base"]["agents"][0]["id"] = 4294967298ULL;
  EXPECT_THAT(error_of([&] { parse_scenario(listed, "."); }),
              HasSubstr("agents[0].id = 4294967298, expected an id in 0..3"));
}

TEST(Limits, IntegersBeyond2To63AreRefusedWhereTheyAre) {
  // 2^64 and up, written as integers: nlohmann reads them as doubles, refused as integers all
  // the same (not "count = 1.8446744073709552e+19, expected an integer count >= 2").
  EXPECT_THAT(
      error_of_text(R"({"name": "x", "base": {"agents": {"count": 18446744073709551616}}})"),
      HasSubstr("base.agents.count = 18446744073709551616, expected an integer below 2^63"));
  EXPECT_THAT(error_of_text(R"({"name": "x", "seed": 18446744073709551615, "base": {}})"),
              HasSubstr("doc.json: seed = 18446744073709551615, expected an integer below 2^63"));
  EXPECT_THAT(error_of_text(R"({"name": "x", "base": {"agents": {"count": 9223372036854775808}}})"),
              HasSubstr("base.agents.count = 9223372036854775808, expected an integer below 2^63"));
}

TEST(Limits, SwarmsRunsAndTimelinesAreBounded) {
  EXPECT_THAT(error_with({{"agents", {{"count", 200000}}}}),
              HasSubstr("base.agents.count = 200000, expected an integer count in 2..100000"));
  EXPECT_THAT(error_with({{"agents", {{"count", 2147483648LL}}}}),
              HasSubstr("expected an integer count in 2..100000"));
  json many = explicit_scenario();
  const json agent = many["base"]["agents"][2];
  many["base"]["agents"] = json::array();
  for (int i = 0; i < kMaxAgents + 1; ++i) {
    json a = agent;
    a["id"] = i;
    many["base"]["agents"].push_back(a);
  }
  EXPECT_THAT(error_of([&] { parse_scenario(many, "."); }),
              HasSubstr("base.agents: has 100001 agents, expected at most 100000"));
  json runs = generator_scenario();
  for (int r = 0; r <= kMaxRuns; ++r) runs["runs"].push_back({{"slug", "r" + std::to_string(r)}});
  EXPECT_THAT(error_of([&] { parse_scenario(runs, "."); }),
              HasSubstr("runs: has 1001 runs, expected at most 1000"));
  json timeline = json::array();
  for (int e = 0; e <= kMaxTimelineEvents; ++e) timeline.push_back({{"round", 1}, {"leave", {1}}});
  EXPECT_THAT(error_with({{"channel", {{"timeline", timeline}}}}),
              HasSubstr("base.channel.timeline: has 4097 events, expected at most 4096"));
}

TEST(Limits, TooManyRoundsOrStepsAreRefusedBeforeAnythingCountsThem) {
  // T = 1e-9 over 30 s: 3e10 rounds used to wrap around to 0 rounds and "succeed".
  EXPECT_THAT(error_with({{"timing", {{"T", 1e-9}, {"horizon", 30}}}}),
              HasSubstr("base.timing.horizon = 30, expected at most 10000000 rounds"));
  EXPECT_THAT(error_with({{"timing", {{"T", 0.1}, {"horizon", 3e9}}}}),
              HasSubstr("expected at most 10000000 rounds"));
  // A random period over a horizon of 1e308 used to loop forever drawing periods.
  EXPECT_THAT(error_with({{"timing", {{"T", {{"min", 0.1}, {"max", 0.2}}}, {"horizon", 1e308}}}}),
              HasSubstr("expected at most 10000000 rounds"));
  // dt = 1e-12: 1e11 steps per interval used to wrap around to one RK4 step.
  EXPECT_THAT(
      error_with({{"integrator", {{"dt", 1e-12}}}}),
      HasSubstr("base.integrator.dt = 1e-12, expected at most 10000000 steps per interval"));
  EXPECT_THAT(
      error_with({{"timing", {{"T", 1.0}, {"horizon", 1e6}}}, {"integrator", {{"dt", 1e-6}}}}),
      HasSubstr("expected at most 10000000000 integrator steps per agent and run"));
  // At the limits: accepted.
  EXPECT_EQ(
      error_with({{"timing", {{"T", 1.0}, {"horizon", 1e4}}}, {"integrator", {{"dt", 1e-6}}}}),
      "<no error>");
  // horizon / T_min beyond a double: the message said "horizon / T_min = null" (JSON's infinity).
  EXPECT_THAT(error_with({{"timing", {{"T", 5e-324}, {"horizon", 30}}}}),
              HasSubstr("base.timing.horizon = 30, expected at most 10000000 rounds, horizon / "
                        "T_min = inf (docs/limits.md)"));
}

TEST(Limits, AnErdosRenyiPThatPracticallyNeverConnectsIsRefused) {
  EXPECT_THAT(error_with({{"channel", {{"topology", {{"kind", "erdos_renyi"}, {"p", 1e-300}}}}}}),
              HasSubstr("base.channel.topology.p = 1e-300, expected a p >= 0.1191 for 4 agents"));
  EXPECT_EQ(error_with({{"channel", {{"topology", {{"kind", "erdos_renyi"}, {"p", 0.3}}}}}}),
            "<no error>");
}

TEST(Limits, ValuesWhoseSumsWouldOverflowAreRefused) {
  EXPECT_THAT(error_with({{"channel", {{"impairments", {{"noise", {{"snr_db", -1e308}}}}}}}}),
              HasSubstr("snr_db = -1e+308, expected an SNR in dB, -100 <= snr_db <= 300"));
  EXPECT_THAT(
      error_with({{"agents", {{"initial_position", {{"uniform_box", {{"x", {-1e308, 1e308}}}}}}}}}),
      HasSubstr("uniform_box.x[0] = -1e+308, expected a number within +-1e9"));
  json listed = explicit_scenario();
  listed["base"]["agents"][0]["position"] = {0, 2e9};
  EXPECT_THAT(error_of([&] { parse_scenario(listed, "."); }),
              HasSubstr("agents[0].position[1] = 2000000000.0, expected a number within +-1e9"));
}

TEST(Limits, AnInjectedCommandIsCheckedTheSameWay) {
  const core::Scenario scenario = parse_scenario(generator_scenario(), ".");
  const core::RunSpec& run = scenario.runs.front();
  const auto command = [&](const std::string& body) {
    return error_of([&] { parse_channel_command(body, run, 0, "."); });
  };

  EXPECT_THAT(command(R"({"round": 4294967496, "leave": [1]})"),
              HasSubstr("command.round = 4294967496, expected a round in 0..9"));
  EXPECT_THAT(command(R"({"leave": [4294967296]})"), HasSubstr("expected an agent id in 0..3"));
  EXPECT_THAT(command(R"({"leave": [1], "leave": [2]})"), HasSubstr("duplicate field 'leave'"));
  EXPECT_THAT(command(R"({"time": 1e999})"), HasSubstr("expected a number within"));
  // Through the same reader: 2^64 written as an integer is refused as one, naming the field.
  EXPECT_THAT(command(R"({"round": 18446744073709551616, "leave": [1]})"),
              HasSubstr("command: round = 18446744073709551616, expected an integer below 2^63"));
  EXPECT_THAT(command(R"({"topology": {"kind": "erdos_renyi", "p": 1e-9}})"),
              HasSubstr("command.topology.p = 1e-09, expected a p >="));
  EXPECT_THAT(command(R"({"impairments": {"noise": {"snr_db": -1e308}}})"),
              HasSubstr("-100 <= snr_db <= 300"));
}

TEST(Limits, ALargeSwarmTakesOnlyASparseChannel) {
  const auto large = [](const json& channel) {
    return json{
        {"agents",
         {{"count", 3000}, {"dynamics", {{"model", "single_integrator"}, {"gamma", nullptr}}}}},
        {"channel", channel}};
  };
  for (const char* kind : {"erdos_renyi", "complete", "switching"}) {
    json topology = {{"kind", kind}};
    if (std::string(kind) == "erdos_renyi") topology["p"] = 0.01;
    EXPECT_THAT(error_with(large({{"topology", topology}})),
                HasSubstr("base.channel.topology.kind = \"" + std::string(kind) +
                          "\", expected erdos_renyi_sparse or ring for 3000 > 2048 agents"));
  }
  EXPECT_THAT(error_with(large({{"topology", {{"kind", "geometric"}, {"radius", 1}}}})),
              HasSubstr("expected erdos_renyi_sparse or ring for 3000 > 2048 agents"));
  EXPECT_THAT(
      error_with(
          large({{"topology", {{"kind", "erdos_renyi_sparse"}, {"mean_degree", 20}}},
                 {"impairments", {{"outages", {{"p_good_bad", 0.1}, {"p_bad_good", 0.5}}}}}})),
      HasSubstr("base.channel.impairments.outages: expected no outages for 3000 > 2048 agents"));
  json crowded = large({{"topology", {{"kind", "erdos_renyi_sparse"}, {"p", 0.9}}}});
  crowded["agents"]["count"] = 10000;  // 9e7 links a round expected
  EXPECT_THAT(
      error_with(crowded),
      HasSubstr("base.channel.topology.p = 0.9, expected at most 50000000 links a round for "
                "10000 agents (a mean in-degree <= 5000"));
  // What a large swarm may have: erdos_renyi_sparse by mean in-degree, or a ring.
  json fine = generator_scenario();
  fine["base"].merge_patch(
      large({{"topology", {{"kind", "erdos_renyi_sparse"}, {"mean_degree", 16}}}}));
  const core::Scenario s = parse_scenario(fine, ".");
  EXPECT_DOUBLE_EQ(s.runs.front().channel.topology.edge_probability, 16.0 / 2999);
  fine["base"]["channel"]["topology"] = {{"kind", "ring"}};
  EXPECT_NO_THROW(parse_scenario(fine, "."));
}

TEST(Limits, SparseErdosRenyiTakesExactlyOneOfPAndMeanDegree) {
  EXPECT_THAT(error_with({{"channel", {{"topology", {{"kind", "erdos_renyi_sparse"}}}}}}),
              HasSubstr("base.channel.topology.kind = \"erdos_renyi_sparse\", expected exactly one "
                        "of p (the edge probability) and mean_degree"));
  EXPECT_THAT(
      error_with(
          {{"channel",
            {{"topology", {{"kind", "erdos_renyi_sparse"}, {"p", 0.5}, {"mean_degree", 1.5}}}}}}),
      HasSubstr("expected exactly one of p (the edge probability) and mean_degree"));
  EXPECT_THAT(error_with({{"channel",
                           {{"topology", {{"kind", "erdos_renyi_sparse"}, {"mean_degree", 4}}}}}}),
              HasSubstr("base.channel.topology.mean_degree = 4, expected a mean in-degree <= n - 1 "
                        "= 3"));
  EXPECT_THAT(
      error_with(
          {{"channel", {{"topology", {{"kind", "erdos_renyi_sparse"}, {"mean_degree", 0.01}}}}}}),
      HasSubstr("base.channel.topology.mean_degree = 0.01, expected a mean_degree >= "));
  EXPECT_THAT(
      error_with({{"channel", {{"topology", {{"kind", "erdos_renyi"}, {"mean_degree", 2}}}}}}),
      HasSubstr("mean_degree"));  // erdos_renyi takes p only (the schema)
}

}  // namespace
}  // namespace otaform::config
