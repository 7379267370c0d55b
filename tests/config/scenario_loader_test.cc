#include "config/scenario_loader.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <variant>

#include "config/scenario_document.h"
#include "config/scenario_error.h"
#include "core/random_stream.h"
#include "scenario_samples.h"
#include "temp_dir.h"

namespace otaform::config {
namespace {

using nlohmann::json;
using testing::error_of;
using testing::explicit_scenario;
using testing::generator_scenario;
using ::testing::HasSubstr;
using ::testing::StartsWith;
using testing::TempDir;

constexpr double kPi = 3.14159265358979323846;
const std::filesystem::path kPaper =
    std::filesystem::path(OTAFORM_REPO_DIR) / "scenarios/paper.json";

/// The headway law of a unicycle agent.
const core::HeadwayLaw& unicycle(const core::AgentSpec& agent) {
  return std::get<core::UnicycleParams>(agent.dynamics).law;
}

/// One run of `doc` with `patch` as its override.
json with_run(json doc, const json& patch, const std::string& slug = "r") {
  doc["runs"] = json::array({{{"slug", slug}, {"override", patch}}});
  return doc;
}

// --- the paper's experiment ---------------------------------------------------------------------

TEST(PaperScenario, LoadsThreeRunsOfSixUnicycles) {
  const core::Scenario paper = load_scenario(kPaper);

  EXPECT_EQ(paper.name, "paper");
  EXPECT_EQ(paper.seed, 1u);
  ASSERT_EQ(paper.runs.size(), 3u);
  EXPECT_EQ(paper.runs[0].slug, "run1-mu0-T0.1");
  EXPECT_EQ(paper.runs[1].slug, "run2-mu-pi-2T-T0.1");
  EXPECT_EQ(paper.runs[2].slug, "run3-mu-pi-2T-T1");
  EXPECT_EQ(paper.runs[1].label, "mu = pi/(2T), T = 0.1");
  for (const core::RunSpec& run : paper.runs) {
    ASSERT_EQ(run.agents.size(), 6u);
    for (const core::AgentSpec& agent : run.agents) {
      ASSERT_TRUE(std::holds_alternative<core::UnicycleParams>(agent.dynamics));
      EXPECT_EQ(unicycle(agent).kappa, 0.9);
    }
  }
}

TEST(PaperScenario, ResolvesMuAsPiOverTwoT) {
  const core::Scenario paper = load_scenario(kPaper);

  for (const core::AgentSpec& agent : paper.runs[0].agents) EXPECT_EQ(unicycle(agent).mu, 0.0);
  for (const core::AgentSpec& agent : paper.runs[1].agents) {
    EXPECT_DOUBLE_EQ(unicycle(agent).mu, kPi / (2 * 0.1));
  }
  for (const core::AgentSpec& agent : paper.runs[2].agents) {
    EXPECT_DOUBLE_EQ(unicycle(agent).mu, kPi / (2 * 1.0));
  }
}

TEST(PaperScenario, DrawsGammasAsMinusTenLnOfUniformPointFourToOne) {
  const core::Scenario paper = load_scenario(kPaper);

  for (const core::AgentSpec& agent : paper.runs[0].agents) {
    EXPECT_GT(unicycle(agent).gamma, 0.0);
    EXPECT_LE(unicycle(agent).gamma, -10.0 * std::log(0.4));
    // Cross-check against the documented stream: a_i from RandomStream(seed, kGain, 0, i, 0).
    core::RandomStream stream(1, core::StreamPurpose::kGain, 0, agent.id, 0);
    EXPECT_EQ(unicycle(agent).gamma, -10.0 * std::log(stream.uniform(0.4, 1.0)));
  }
}

TEST(PaperScenario, PlacesAHexagonOfRadiusFive) {
  const core::Scenario paper = load_scenario(kPaper);

  for (const core::AgentSpec& agent : paper.runs[0].agents) {
    const double angle = 2 * kPi * agent.id / 6.0;
    EXPECT_NEAR(agent.displacement.x(), 5 * std::cos(angle), 1e-12);
    EXPECT_NEAR(agent.displacement.y(), 5 * std::sin(angle), 1e-12);
  }
}

TEST(PaperScenario, DrawsPositionsInTheBoxAndHeadingsInAFullTurn) {
  const core::Scenario paper = load_scenario(kPaper);

  for (const core::AgentSpec& agent : paper.runs[0].agents) {
    core::RandomStream position(1, core::StreamPurpose::kInitialPosition, 0, agent.id);
    EXPECT_EQ(agent.position.x(), position.uniform(-5, 5));
    EXPECT_EQ(agent.position.y(), position.uniform(-5, 5));
    EXPECT_GE(agent.heading, 0.0);
    EXPECT_LT(agent.heading, 2 * kPi);
  }
}

TEST(PaperScenario, UsesThePapersChannelTimingAndIntegrator) {
  const core::Scenario paper = load_scenario(kPaper);

  const double periods[] = {0.1, 0.1, 1.0};
  for (std::size_t k = 0; k < 3; ++k) {
    const core::RunSpec& run = paper.runs[k];
    EXPECT_TRUE(run.timing.fixed());
    EXPECT_EQ(run.timing.T_min, periods[k]);
    EXPECT_EQ(run.timing.horizon, 30.0);
    EXPECT_EQ(run.integrator.method, core::IntegratorMethod::kRk4);
    EXPECT_EQ(run.integrator.dt, 1e-3);
    EXPECT_EQ(run.channel.protocol, core::Protocol::kOverTheAir);
    EXPECT_EQ(run.channel.topology.kind, core::TopologyKind::kErdosRenyi);
    EXPECT_EQ(run.channel.topology.edge_probability, 0.2);
    ASSERT_TRUE(std::holds_alternative<core::UniformCoefficients>(run.channel.coefficients));
    EXPECT_EQ(std::get<core::UniformCoefficients>(run.channel.coefficients).xi_min, 0.0);
  }
}

TEST(PaperScenario, RunsShareInitialConditionsAndGainsThroughTheSharedSeed) {
  const core::Scenario paper = load_scenario(kPaper);

  for (const core::RunSpec& run : paper.runs) {
    EXPECT_EQ(run.seed, 1u);
    for (std::size_t i = 0; i < 6; ++i) {
      EXPECT_EQ(run.agents[i].position, paper.runs[0].agents[i].position);
      EXPECT_EQ(run.agents[i].heading, paper.runs[0].agents[i].heading);
      EXPECT_EQ(unicycle(run.agents[i]).gamma, unicycle(paper.runs[0].agents[i]).gamma);
    }
  }
}

// --- explicit lists, defaults, runs -------------------------------------------------------------

TEST(ExplicitAgents, AreSortedByIdWithTheirOwnModels) {
  const core::Scenario scenario = parse_scenario(explicit_scenario(), ".");

  const std::vector<core::AgentSpec>& agents = scenario.runs.at(0).agents;
  ASSERT_EQ(agents.size(), 4u);
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(agents[i].id, i);
    EXPECT_EQ(agents[i].position, core::Vec2(i, 0));
  }
  const auto& u = unicycle(agents[0]);
  EXPECT_EQ(u.gamma, 2.0);
  EXPECT_EQ(u.mu, -1.0);
  EXPECT_EQ(u.kappa, 0.5);
  EXPECT_EQ(agents[0].displacement, core::Vec2(1, 1));
  EXPECT_EQ(agents[0].heading, 0.5);
  EXPECT_EQ(std::get<core::SingleIntegratorParams>(agents[1].dynamics).k, 4.0);
  EXPECT_EQ(std::get<core::DoubleIntegratorParams>(agents[2].dynamics).kp, 3.0);
}

TEST(ExplicitAgents, OmittedFieldsTakeTheSchemaDefaultsWhichAreCoreDefaults) {
  const core::Scenario scenario = parse_scenario(explicit_scenario(), ".");

  const core::RunSpec& run = scenario.runs.at(0);
  const core::RunSpec defaults;
  EXPECT_EQ(run.agents[3].displacement, core::Vec2::Zero());
  EXPECT_EQ(run.agents[3].heading, 0.0);
  EXPECT_EQ(std::get<core::SingleIntegratorParams>(run.agents[3].dynamics).k,
            core::SingleIntegratorParams{}.k);
  EXPECT_EQ(std::get<core::DoubleIntegratorParams>(run.agents[2].dynamics).kd,
            core::DoubleIntegratorParams{}.kd);
  EXPECT_EQ(run.integrator.method, defaults.integrator.method);
  EXPECT_EQ(run.integrator.dt, defaults.integrator.dt);
  EXPECT_EQ(run.channel.protocol, defaults.channel.protocol);
  EXPECT_EQ(run.channel.topology.kind, defaults.channel.topology.kind);
  EXPECT_EQ(run.channel.topology.edge_probability, defaults.channel.topology.edge_probability);
  EXPECT_EQ(run.channel.coefficients.index(), defaults.channel.coefficients.index());
  EXPECT_EQ(std::get<core::UniformCoefficients>(run.channel.coefficients).xi_min,
            std::get<core::UniformCoefficients>(defaults.channel.coefficients).xi_min);
  EXPECT_EQ(scenario.seed, core::Scenario{}.seed);

  json unicycle_only = generator_scenario();
  unicycle_only["base"]["agents"]["dynamics"] = {{"model", "unicycle"}};
  const core::Scenario defaulted = parse_scenario(unicycle_only, ".");
  const auto& u = unicycle(defaulted.runs[0].agents[0]);
  EXPECT_EQ(u.gamma, core::HeadwayLaw{}.gamma);
  EXPECT_EQ(u.mu, core::HeadwayLaw{}.mu);
  EXPECT_EQ(u.kappa, core::HeadwayLaw{}.kappa);
}

TEST(Runs, WithoutARunsArrayTheBaseIsTheSingleDefaultRun) {
  const core::Scenario scenario = parse_scenario(generator_scenario(), ".");

  ASSERT_EQ(scenario.runs.size(), 1u);
  EXPECT_EQ(scenario.runs[0].label, "default");
  EXPECT_EQ(scenario.runs[0].slug, "default");
  EXPECT_EQ(scenario.runs[0].seed, 3u);
}

TEST(Runs, LabelDefaultsToSlugAndSeedToTheScenarioSeed) {
  json doc = generator_scenario();
  doc["runs"] = json::parse(R"([{"slug": "a"}, {"slug": "b", "label": "B", "seed": 9}])");

  const core::Scenario scenario = parse_scenario(doc, ".");

  EXPECT_EQ(scenario.runs[0].label, "a");
  EXPECT_EQ(scenario.runs[0].seed, 3u);
  EXPECT_EQ(scenario.runs[1].label, "B");
  EXPECT_EQ(scenario.runs[1].seed, 9u);
  EXPECT_NE(scenario.runs[0].agents[0].position, scenario.runs[1].agents[0].position);
}

TEST(Runs, OverridesAreMergePatchesOverBase) {
  const json doc = with_run(generator_scenario(), json::parse(R"({
    "timing": {"T": {"min": 0.05, "max": 0.2}},
    "agents": {"dynamics": {"model": "single_integrator", "gamma": null, "k": 5}},
    "channel": {"topology": {"kind": "ring"}}
  })"));

  const core::RunSpec run = parse_scenario(doc, ".").runs.at(0);

  EXPECT_EQ(run.timing.T_min, 0.05);
  EXPECT_EQ(run.timing.T_max, 0.2);
  EXPECT_FALSE(run.timing.fixed());
  EXPECT_EQ(run.timing.horizon, 1.0);
  EXPECT_EQ(std::get<core::SingleIntegratorParams>(run.agents[0].dynamics).k, 5.0);
  EXPECT_EQ(run.channel.topology.kind, core::TopologyKind::kRing);
}

// --- invalid input: every class gets its own clear message --------------------------------------

TEST(ScenarioErrors, BadRangeNamesTheFullPathTheValueAndTheExpectation) {
  json doc = explicit_scenario();
  json agents = doc["base"]["agents"];
  agents[3]["dynamics"] = {{"model", "unicycle"}, {"kappa", 1.2}};
  doc["runs"] =
      json::array({{{"slug", "ok"}}, {{"slug", "bad"}, {"override", {{"agents", agents}}}}});

  try {
    parse_scenario(doc, ".");
    FAIL() << "no error";
  } catch (const ScenarioError& e) {
    EXPECT_STREQ(e.what(), "runs[1].agents[3].dynamics.kappa = 1.2, expected 0 < kappa < 1");
    EXPECT_EQ(e.field_path(), "runs[1].agents[3].dynamics.kappa");
    EXPECT_EQ(e.value(), "1.2");
    EXPECT_EQ(e.expectation(), "expected 0 < kappa < 1");
  }
}

TEST(ScenarioErrors, BadRangeInAGeneratorNamesTheGeneratorField) {
  const json doc = with_run(generator_scenario(), {{"agents", {{"dynamics", {{"gamma", -2}}}}}});

  EXPECT_EQ(error_of([&] { parse_scenario(doc, "."); }),
            "runs[0].agents.dynamics.gamma = -2, expected gamma > 0");
}

TEST(ScenarioErrors, DrawnValueOutOfRangeNamesTheAgentThatDrewIt) {
  const json doc =
      with_run(generator_scenario(),
               json::parse(R"({"agents": {"dynamics": {"kappa": {"uniform": [1.5, 2]}}}})"));

  EXPECT_THAT(
      error_of([&] { parse_scenario(doc, "."); }),
      ::testing::MatchesRegex("runs\\[0\\]\\.agents\\[0\\]\\.dynamics\\.kappa = 1\\.[0-9]+, "
                              "expected 0 < kappa < 1 \\(a value drawn .*\\)"));
}

TEST(ScenarioErrors, BaseErrorsWithoutRunsSayBase) {
  json doc = generator_scenario();
  doc["base"]["timing"]["horizon"] = 0;

  EXPECT_EQ(error_of([&] { parse_scenario(doc, "."); }),
            "base.timing.horizon = 0, expected a horizon > 0 in seconds");
}

TEST(ScenarioErrors, UnknownFieldIsNamedWithTheAllowedOnes) {
  const json doc = with_run(generator_scenario(), {{"agents", {{"dynamics", {{"kapa", 0.5}}}}}});

  EXPECT_EQ(error_of([&] { parse_scenario(doc, "."); }),
            "runs[0].agents.dynamics: unknown field 'kapa' (expected one of gamma, kappa, model, "
            "mu)");
}

TEST(ScenarioErrors, UnknownTopLevelFieldIsNamed) {
  json doc = generator_scenario();
  doc["sed"] = 3;

  EXPECT_THAT(error_of([&] { parse_scenario(doc, "."); }),
              StartsWith("(top level): unknown field 'sed'"));
}

TEST(ScenarioErrors, WrongTypeSaysWhatTypeWasExpected) {
  json doc = generator_scenario();
  doc["base"]["timing"]["T"] = "fast";
  EXPECT_EQ(error_of([&] { parse_scenario(doc, "."); }),
            "base.timing.T = \"fast\", expected a period T > 0 in seconds, or a range "
            "{\"min\": T_min, \"max\": T_max}");

  doc = explicit_scenario();
  doc["base"]["agents"][1]["position"] = json::array({0, "a"});
  EXPECT_EQ(error_of([&] { parse_scenario(doc, "."); }),
            "base.agents[1].position[1] = \"a\", expected a number within +-1e9");
}

TEST(ScenarioErrors, MissingFieldIsNamed) {
  const json doc = with_run(generator_scenario(), {{"timing", {{"T", nullptr}}}});

  EXPECT_EQ(error_of([&] { parse_scenario(doc, "."); }),
            "runs[0].timing: missing required field 'T'");
}

TEST(ScenarioErrors, EnumListsTheAllowedValues) {
  const json doc = with_run(generator_scenario(), {{"integrator", {{"method", "rk5"}}}});

  EXPECT_EQ(error_of([&] { parse_scenario(doc, "."); }),
            "runs[0].integrator.method = \"rk5\", expected one of rk4, euler");
}

TEST(ScenarioErrors, IdsMustBeExactlyZeroToNMinusOne) {
  json doc = explicit_scenario();
  doc["base"]["agents"][2]["id"] = 7;
  EXPECT_EQ(error_of([&] { parse_scenario(doc, "."); }),
            "base.agents[2].id = 7, expected an id in 0..3 (the ids of 4 agents are 0..n-1)");

  doc = explicit_scenario();
  doc["base"]["agents"][3]["id"] = 2;  // agents[0] is id 2
  EXPECT_EQ(error_of([&] { parse_scenario(doc, "."); }),
            "base.agents[3].id = 2, expected each id in 0..3 once (base.agents[0].id has it too)");
}

TEST(ScenarioErrors, AtLeastTwoAgents) {
  json doc = generator_scenario();
  doc["base"]["agents"]["count"] = 1;

  EXPECT_EQ(error_of([&] { parse_scenario(doc, "."); }),
            "base.agents.count = 1, expected an integer count >= 2");
}

TEST(ScenarioErrors, DuplicateSlugNamesBothRuns) {
  json doc = generator_scenario();
  doc["runs"] = json::parse(R"([{"slug": "a"}, {"slug": "b"}, {"slug": "a"}])");

  EXPECT_EQ(error_of([&] { parse_scenario(doc, "."); }),
            "runs[2].slug = \"a\", expected a unique slug (runs[0] has it too)");
}

TEST(ScenarioErrors, TheNameIsBoundedTextWithoutControlCharacters) {
  // The name reaches terminals and logs unescaped: no escape sequences, no 200000-character line.
  for (const std::string& name : {std::string("a\x1b[2Jb"), std::string("two\nlines"),
                                  std::string("tab\there"), std::string("del\x7f")}) {
    json doc = generator_scenario();
    doc["name"] = name;
    EXPECT_EQ(error_of([&] { parse_scenario(doc, "."); }),
              "name = " + error_value_text(json(name)) +
                  ", expected text without control characters (tabs, newlines, escape sequences)")
        << name;
  }
  json doc = generator_scenario();
  doc["name"] = std::string(201, 'n');
  EXPECT_EQ(error_of([&] { parse_scenario(doc, "."); }),
            "name = " + error_value_text(json(std::string(201, 'n'))) +
                ", expected a non-empty string of at most 200 characters, no control characters");
  doc["name"] = std::string(200, 'n');
  EXPECT_NO_THROW(parse_scenario(doc, "."));
  doc["name"] = "Formation: mu = pi/(2T), \u00e9t\u00e9";  // printable, any script
  EXPECT_NO_THROW(parse_scenario(doc, "."));
}

TEST(ScenarioErrors, ALabelIsAtMost200Characters) {
  json doc = generator_scenario();
  doc["runs"] = json::array({{{"slug", "a"}, {"label", std::string(201, 'l')}}});
  EXPECT_EQ(error_of([&] { parse_scenario(doc, "."); }),
            "runs[0].label = " + error_value_text(json(std::string(201, 'l'))) +
                ", expected a human label of at most 200 characters (defaults to the slug)");
  doc["runs"][0]["label"] = "x`touch PWNED`\n";  // text for figures: quoted there, not refused
  EXPECT_NO_THROW(parse_scenario(doc, "."));
}

TEST(ScenarioErrors, SlugMustBeFileSystemSafe) {
  const std::string too_long(101, 'a');
  const std::string huge(200000, 'a');  // std::regex over it would overflow the stack
  for (const std::string& slug : {std::string("a b"), std::string("a/b"), std::string(".."),
                                  std::string(""), std::string("a\x01b"), too_long, huge}) {
    json doc = generator_scenario();
    doc["runs"] = json::array({{{"slug", slug}}});
    EXPECT_EQ(error_of([&] { parse_scenario(doc, "."); }),
              "runs[0].slug = " + error_value_text(json(slug)) +
                  ", expected a file-system safe name of at most 100 characters: letters, "
                  "digits, '.', '_' or '-' (not '.' or '..')")
        << slug.substr(0, 20);
  }
  json doc = generator_scenario();
  doc["runs"] = json::array({{{"slug", std::string(100, 'b')}}});
  EXPECT_NO_THROW(parse_scenario(doc, "."));
}

TEST(ScenarioErrors, MissingTraceFileNamesTheFieldAndWhereItLooked) {
  const TempDir dir;
  const json doc =
      with_run(generator_scenario(),
               {{"channel",
                 {{"coefficients",
                   {{"kind", "trace"}, {"file", "traces/none.json"}, {"xi_min", nullptr}}}}}});

  EXPECT_EQ(error_of([&] { parse_scenario(doc, dir.path()); }),
            "runs[0].channel.coefficients.file = \"traces/none.json\", expected an existing "
            "trace file (looked for \"" +
                (dir.path() / "traces/none.json").string() +
                "\": cannot open the file (it does not exist))");
}

TEST(ScenarioErrors, ATraceFileNameTooLongForTheFileSystemNamesTheField) {
  // 300 characters: std::filesystem::is_regular_file threw "filesystem error: status: File name
  // too long [<the whole path>]", which named no field.
  const TempDir dir;
  const std::string name = std::string(300, 't') + ".json";
  const json doc = with_run(
      generator_scenario(),
      {{"channel", {{"coefficients", {{"kind", "trace"}, {"file", name}, {"xi_min", nullptr}}}}}});

  const std::string error = error_of([&] { parse_scenario(doc, dir.path()); });
  EXPECT_THAT(error, ::testing::StartsWith("runs[0].channel.coefficients.file = \"ttttt"));
  EXPECT_THAT(error, HasSubstr("expected an existing trace file"));
  EXPECT_THAT(error, HasSubstr("cannot open the file (File name too long)"));
  EXPECT_LT(error.size(), 400U) << "the value and the path are shortened";
}

/// A trace of `rounds` rounds for `n` agents: 1 on the diagonal, 0.5 elsewhere.
json trace(int n, int rounds) {
  json xi = json::array();
  for (int i = 0; i < n; ++i) {
    json row = json::array();
    for (int j = 0; j < n; ++j) row.push_back(i == j ? 1.0 : 0.5);
    xi.push_back(row);
  }
  json doc = {{"n", n}, {"rounds", json::array()}};
  for (int k = 0; k < rounds; ++k) doc["rounds"].push_back({{"xi", xi}});
  return doc;
}

json trace_run(const std::string& file) {
  return with_run(generator_scenario(),
                  {{"channel", {{"coefficients", {{"kind", "trace"}, {"file", file}}}}}});
}

TEST(TraceReplay, LoadsTheTraceRelativeToTheScenario) {
  const TempDir dir;
  dir.write_json("traces/t.json", trace(4, 10));

  const core::RunSpec run = parse_scenario(trace_run("traces/t.json"), dir.path()).runs.at(0);

  const auto* replayed = std::get_if<core::TraceCoefficients>(&run.channel.coefficients);
  ASSERT_NE(replayed, nullptr);
  ASSERT_NE(replayed->trace, nullptr);
  EXPECT_EQ(replayed->trace->n, 4);
  EXPECT_EQ(replayed->trace->rounds.size(), 10u);
  EXPECT_EQ(replayed->path, (dir.path() / "traces/t.json").string());
}

TEST(ScenarioErrors, TraceForAnotherSwarmSizeIsRejected) {
  const TempDir dir;
  dir.write_json("t.json", trace(3, 10));

  EXPECT_EQ(error_of([&] { parse_scenario(trace_run("t.json"), dir.path()); }),
            "runs[0].channel.coefficients.file = \"t.json\", expected a trace for the run's 4 "
            "agents, the file has n = 3");
}

TEST(ScenarioErrors, TraceShorterThanTheRunIsRejected) {
  const TempDir dir;
  dir.write_json("t.json", trace(4, 9));  // horizon 1 / T 0.1 = 10 rounds

  EXPECT_EQ(error_of([&] { parse_scenario(trace_run("t.json"), dir.path()); }),
            "runs[0].channel.coefficients.file = \"t.json\", expected a trace of at least 10 "
            "rounds (floor(horizon / T_min) = floor(1.0 / 0.1)), the file has 9");
}

TEST(ScenarioErrors, TraceWithAZeroDiagonalNamesTheTraceFileAndEntry) {
  const TempDir dir;
  json bad = trace(4, 10);
  bad["rounds"][7]["xi"][2][2] = 0;
  const std::filesystem::path file = dir.write_json("t.json", bad);

  EXPECT_EQ(error_of([&] { parse_scenario(trace_run("t.json"), dir.path()); }),
            file.string() +
                ": rounds[7].xi[2][2] = 0, expected a diagonal coefficient > 0 (every receiver "
                "hears itself under full duplex; with channel.duplex.groups >= 2 the diagonal "
                "is not used)");
}

TEST(ScenarioErrors, TMinAboveTMaxIsRejected) {
  const json doc =
      with_run(generator_scenario(), json::parse(R"({"timing": {"T": {"min": 0.2, "max": 0.1}}})"));

  EXPECT_EQ(error_of([&] { parse_scenario(doc, "."); }),
            "runs[0].timing.T = {\"max\":0.1,\"min\":0.2}, expected T_min <= T_max");
}

TEST(ScenarioErrors, DtAboveTMinIsRejected) {
  const json doc = with_run(generator_scenario(), json::parse(R"({"integrator": {"dt": 0.5}})"));

  EXPECT_EQ(error_of([&] { parse_scenario(doc, "."); }),
            "runs[0].integrator.dt = 0.5, expected dt <= T_min = 0.1 (a step fits in every "
            "interval)");
}

TEST(ScenarioErrors, HorizonBelowTMaxIsRejected) {
  const json doc = with_run(generator_scenario(), json::parse(R"({"timing": {"horizon": 0.05}})"));

  EXPECT_EQ(error_of([&] { parse_scenario(doc, "."); }),
            "runs[0].timing.horizon = 0.05, expected horizon >= T_max = 0.1 (at least one round)");
}

TEST(ScenarioErrors, OverTNeedsAFixedPeriod) {
  const json doc = with_run(generator_scenario(), json::parse(R"({
    "timing": {"T": {"min": 0.05, "max": 0.2}},
    "agents": {"dynamics": {"mu": {"over_T": 1.5707963267948966}}}
  })"));

  EXPECT_EQ(error_of([&] { parse_scenario(doc, "."); }),
            "runs[0].agents.dynamics.mu = {\"over_T\":1.5707963267948966}, expected a number or "
            "a draw: {\"over_T\": c} means c / T and needs a fixed T (timing.T is a range)");
}

TEST(ScenarioErrors, OverTIsOnlyForMu) {
  const json doc = with_run(generator_scenario(),
                            json::parse(R"({"agents": {"dynamics": {"gamma": {"over_T": 1}}}})"));

  EXPECT_EQ(error_of([&] { parse_scenario(doc, "."); }),
            "runs[0].agents.dynamics.gamma: unknown field 'over_T' (expected one of "
            "minus_log_uniform, uniform)");
}

TEST(ScenarioErrors, IntervalWithLoAboveHiIsRejected) {
  const json doc = with_run(generator_scenario(), json::parse(R"({
    "agents": {"initial_position": {"uniform_box": {"x": [1, -1]}}}
  })"));

  EXPECT_EQ(error_of([&] { parse_scenario(doc, "."); }),
            "runs[0].agents.initial_position.uniform_box.x = [1,-1], expected an interval "
            "[lo, hi] with lo <= hi");
}

TEST(ScenarioErrors, MalformedJsonNamesTheFileLineAndByte) {
  const TempDir dir;
  const std::filesystem::path file =
      dir.write("bad.json", "{\n  \"name\": \"x\",\n  \"seed\": ,\n}\n");

  const std::string message = error_of([&] { load_scenario(file); });

  EXPECT_THAT(message, StartsWith(file.string() + ": invalid JSON at line 3, column 11 (byte "));
  EXPECT_THAT(message, HasSubstr("syntax error"));
}

TEST(ScenarioErrors, MissingScenarioFileIsNamed) {
  const TempDir dir;

  EXPECT_EQ(error_of([&] { load_scenario(dir.path() / "none.json"); }),
            (dir.path() / "none.json").string() + ": cannot open the file (it does not exist)");
}

TEST(ScenarioErrors, SeedMustBeANonNegativeInteger) {
  json doc = generator_scenario();
  doc["seed"] = -1;

  EXPECT_EQ(error_of([&] { parse_scenario(doc, "."); }),
            "seed = -1, expected an integer seed in [0, 2^63)");
}

// --- determinism --------------------------------------------------------------------------------

TEST(Determinism, SameSeedGivesTheSameResolvedScenario) {
  const core::Scenario a = load_scenario(kPaper);
  const core::Scenario b = load_scenario(kPaper);

  EXPECT_EQ(resolved_document(a), resolved_document(b));
  EXPECT_EQ(a.hash, b.hash);
}

TEST(Determinism, DifferentSeedGivesDifferentInitialPositions) {
  const core::Scenario a = load_scenario(kPaper);
  const core::Scenario b = load_scenario(kPaper, 2);

  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_NE(a.runs[0].agents[i].position, b.runs[0].agents[i].position);
    EXPECT_EQ(a.runs[0].agents[i].displacement, b.runs[0].agents[i].displacement);
  }
  EXPECT_NE(a.hash, b.hash);
}

TEST(Determinism, SeedOverrideReplacesTheScenarioSeedAndEveryRunSeed) {
  json doc = generator_scenario();
  doc["runs"] = json::parse(R"([{"slug": "a"}, {"slug": "b", "seed": 9}])");

  const core::Scenario scenario = parse_scenario(doc, ".", 42);

  EXPECT_EQ(scenario.seed, 42u);
  for (const core::RunSpec& run : scenario.runs) EXPECT_EQ(run.seed, 42u);
  EXPECT_EQ(scenario.runs[0].agents[0].position, scenario.runs[1].agents[0].position);
}

}  // namespace
}  // namespace otaform::config

namespace otaform::config {
namespace {

TEST(SeedOption, AcceptsTheFileRangeAndNamesAnythingElse) {
  EXPECT_EQ(seed_option_error("0"), "");
  EXPECT_EQ(seed_option_error("9223372036854775807"), "");
  EXPECT_EQ(seed_option_error("-1"), "--seed = -1, expected an integer in [0, 2^63)");
  EXPECT_EQ(seed_option_error("9223372036854775808"),
            "--seed = 9223372036854775808, expected an integer in [0, 2^63)");
  EXPECT_EQ(seed_option_error("7x"), "--seed = 7x, expected an integer in [0, 2^63)");
  EXPECT_EQ(seed_option_error(""), "--seed = , expected an integer in [0, 2^63)");
}

}  // namespace
}  // namespace otaform::config
