#include "analysis/analyze.h"

#include <gtest/gtest.h>

#include <fstream>

#include "analysis/run_data.h"
#include "analysis/scenario_record.h"
#include "analysis/scenarios.h"
#include "config/scenario_loader.h"
#include "config/temp_dir.h"
#include "core/stochastic.h"
#include "output/output_directory.h"
#include "sim/simulator.h"

namespace otaform::analysis {
namespace {

using config::testing::TempDir;

/// What `otaform sim` does, without the CLI: every run, finish, then the analysis.
nlohmann::json simulate_and_analyze(const TempDir& tmp, const core::Scenario& s) {
  output::OutputDirectory out(tmp.path(), s, "sim");
  for (const auto& run : s.runs) {
    sim::simulate_run(run, out.begin_run(run));
    out.end_run();
  }
  out.finish(false);
  return finish_analysis(tmp.path(), s, false).summary;
}

TEST(ScenarioRecord, LoadsBackToTheSameRuns) {
  TempDir tmp;
  const core::Scenario s = config::parse_scenario(testing::straight_line_scenario(), tmp.path());
  write_scenario_record(tmp.path(), s);
  const core::Scenario back = read_scenario_record(tmp.path());
  EXPECT_EQ(back.hash, s.hash);
  ASSERT_EQ(back.runs.size(), 2u);
  EXPECT_EQ(back.runs[1].slug, "critical");
}

TEST(RunData, WeightsFileHoldsEveryRoundsRealisedH) {
  TempDir tmp;
  const core::Scenario s = config::parse_scenario(testing::straight_line_scenario(), tmp.path());
  output::OutputDirectory out(tmp.path(), s, "sim");
  sim::simulate_run(s.runs[0], out.begin_run(s.runs[0]));
  out.end_run();
  const RunData data = load_run_data(tmp.path() / "straight");
  ASSERT_TRUE(data.has_weights);
  EXPECT_EQ(data.rounds(), 10);
  EXPECT_EQ(data.realised.positions.size(), 11u);
  EXPECT_EQ(data.n_agents, 3);
  for (const auto& h : data.weights) EXPECT_TRUE(core::is_row_stochastic(h, 1e-12));
}

TEST(AnalyzeDirectory, StraightLinesOnAMixingChannelAreCertifiedByBothTheorems) {
  TempDir tmp;
  const core::Scenario s = config::parse_scenario(testing::straight_line_scenario(), tmp.path());
  const nlohmann::json summary = simulate_and_analyze(tmp, s);
  const nlohmann::json& t = summary["runs"][0]["theory"];
  EXPECT_EQ(t["theorem1"]["status"], "certified");
  EXPECT_LT(t["theorem1"]["T_star"].get<double>(), 0.5);
  EXPECT_EQ(t["tracking"]["agents"][0]["source"], "closed_form");
  EXPECT_EQ(t["tracking"]["C_max"], 1.0);
  EXPECT_EQ(t["theorem2"]["status"], "certified");
  // Straight lines: delta = 0 up to the sigma_min grid step (1/400) the slack search may take.
  EXPECT_LT(t["theorem2"]["max_sigma_beta"].get<double>(), 1.0 / 400);
  EXPECT_EQ(t["theorem2"]["rounds_holding"], 10);
  EXPECT_TRUE(std::filesystem::exists(tmp.path() / "straight" / "theory.csv"));
  EXPECT_TRUE(std::filesystem::exists(tmp.path() / "report.html"));
}

TEST(AnalyzeDirectory, ModelsWithoutClosedFormGetAStepResponseFit) {
  TempDir tmp;
  const core::Scenario s = config::parse_scenario(testing::straight_line_scenario(), tmp.path());
  const nlohmann::json summary = simulate_and_analyze(tmp, s);
  const nlohmann::json& agent = summary["runs"][1]["theory"]["tracking"]["agents"][0];
  EXPECT_EQ(agent["source"], "step_response_fit");
  EXPECT_GT(agent["fit"]["r_squared"].get<double>(), 0.99);
  EXPECT_GT(agent["lambda"].get<double>(), 1.0);  // kd^2 = 4 kp: e(t) = (1 + 2t) e^{-2t}
  EXPECT_LT(agent["lambda"].get<double>(), 2.0);
}

TEST(AnalyzeDirectory, RerunningReplacesTheTheoryObject) {
  TempDir tmp;
  const core::Scenario s = config::parse_scenario(testing::straight_line_scenario(), tmp.path());
  simulate_and_analyze(tmp, s);
  AnalyzeOptions options;
  options.plots = false;
  options.theory.max_window = 2;
  const auto again = analyze_directory(tmp.path(), options);
  EXPECT_EQ(again.summary["runs"][0]["theory"]["mixing"]["curve"].size(), 2u);
  EXPECT_FALSE(theory_line(again.summary["runs"][0]).empty());
}

TEST(AnalyzeDirectory, MissingScenarioRecordIsAnError) {
  TempDir tmp;
  EXPECT_ANY_THROW(analyze_directory(tmp.path()));
}

}  // namespace
}  // namespace otaform::analysis

namespace otaform::analysis {
namespace {

TEST(AnalyzePaper, MuZeroHasBetterTheorem2MarginsAndNothingIsCalledDivergent) {
  TempDir tmp;
  const core::Scenario s =
      config::load_scenario(std::filesystem::path(OTAFORM_REPO_DIR) / "scenarios/paper.json");
  const nlohmann::json summary = simulate_and_analyze(tmp, s);
  ASSERT_EQ(summary["runs"].size(), 3u);
  const nlohmann::json& mu0 = summary["runs"][0]["theory"]["theorem2"];
  const nlohmann::json& mu_pi = summary["runs"][1]["theory"]["theorem2"];
  // The paper's argument: the rotating field (mu = pi/(2T)) bends the paths away from the
  // segments toward the references, so its a-posteriori margins are worse at the same T.
  EXPECT_GT(mu0["min_margin"].get<double>(), mu_pi["min_margin"].get<double>());
  EXPECT_GT(mu0["median_margin"].get<double>(), mu_pi["median_margin"].get<double>());
  for (const auto& run : summary["runs"]) {
    for (const char* theorem : {"theorem1", "theorem2"}) {
      const std::string status = run["theory"][theorem]["status"];
      EXPECT_TRUE(status == "certified" || status == "not certified") << status;
    }
  }
  EXPECT_EQ(summary["runs"][1]["outcome"], "diverging");  // what happened, not what a bound says
}

}  // namespace
}  // namespace otaform::analysis
