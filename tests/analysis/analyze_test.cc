#include "analysis/analyze.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <fstream>
#include <functional>
#include <sstream>

#include "analysis/run_data.h"
#include "analysis/scenario_record.h"
#include "analysis/scenarios.h"
#include "config/scenario_error.h"
#include "config/scenario_loader.h"
#include "config/temp_dir.h"
#include "core/stochastic.h"
#include "output/output_directory.h"
#include "sim/simulator.h"

namespace otaform::analysis {
namespace {

using config::testing::TempDir;
using ::testing::HasSubstr;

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

/// An analyzed output directory of the straight-line scenario (its first run only, no figures).
class HostileDirectory : public ::testing::Test {
 protected:
  void SetUp() override {
    nlohmann::json doc = testing::straight_line_scenario();
    doc["runs"].erase(1);
    const core::Scenario s = config::parse_scenario(doc, tmp_.path());
    simulate_and_analyze(tmp_, s);
    summary_ = read_text(dir() / "summary.json");
  }

  std::filesystem::path dir() const { return tmp_.path(); }
  /// The runs[0] entry of summary.json (as sim wrote it, then analyze).
  nlohmann::json summary() const { return nlohmann::json::parse(summary_); }

  static std::string read_text(const std::filesystem::path& file) {
    std::ifstream in(file, std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
  }

  /// analyze_directory's error (a std::runtime_error naming file and field); "<no error>".
  std::string analyze_error() const {
    AnalyzeOptions options;
    options.plots = false;
    options.report = false;
    try {
      analyze_directory(dir(), options);
    } catch (const config::ScenarioError& e) {
      return std::string("ScenarioError: ") + e.what();
    } catch (const std::runtime_error& e) {
      return e.what();
    }
    return "<no error>";
  }

  std::string with_summary(const std::string& text) const {
    tmp_.write("summary.json", text);
    return analyze_error();
  }

  TempDir tmp_;
  std::string summary_;
};

TEST_F(HostileDirectory, SummaryJsonIsReadAsHostileJson) {
  const std::string file = (dir() / "summary.json").string();
  ASSERT_EQ(analyze_error(), "<no error>");
  // 100000 levels: nlohmann's parser recursed over it (SIGSEGV), or threw a raw type_error.
  std::string deep;
  for (int k = 0; k < 100000; ++k) deep += "{\"a\":";
  deep += "1" + std::string(100000, '}');
  EXPECT_THAT(with_summary(deep), HasSubstr(file + ": a.a.a.a"));
  EXPECT_THAT(with_summary(deep), HasSubstr("nesting deeper than 64 levels"));
  // [json.exception.out_of_range.406] before.
  std::string text = summary_;
  text.replace(text.find("\"mode\""), 6, "\"wall\": 1e999, \"mode\"");
  EXPECT_THAT(
      with_summary(text),
      HasSubstr(file + ": wall = 1e999, expected a number within +-1.7976931348623157e308"));
  // Taken silently before.
  text = summary_;
  text.replace(text.find("\"mode\""), 6, "\"mode\": \"run\", \"mode\"");
  EXPECT_THAT(with_summary(text), HasSubstr(file + ": mode: duplicate field 'mode'"));
}

TEST_F(HostileDirectory, SummaryFieldsOfTheWrongTypeAreNamed) {
  const std::string file = (dir() / "summary.json").string();
  const auto with = [&](const std::function<void(nlohmann::json&)>& change) {
    nlohmann::json doc = summary();
    change(doc);
    return with_summary(doc.dump());
  };
  // [json.exception.type_error.302] type must be string, but is number: before.
  EXPECT_EQ(with([](auto& d) { d["runs"][0]["label"] = 3; }),
            file + ": runs[0].label = 3, expected a string (as otaform sim or run writes it)");
  EXPECT_EQ(with([](auto& d) {
              d["runs"] = {{"slug", "straight"}};
            }),
            file +
                ": runs = {\"slug\":\"straight\"}, expected an array (as otaform sim or run "
                "writes it)");
  EXPECT_EQ(with([](auto& d) {
              d = nlohmann::json::array({1, 2});
            }),
            file + " = [1,2], expected an object (as otaform sim or run writes it)");
  EXPECT_EQ(with([](auto& d) { d["runs"][0].erase("transmissions"); }),
            file +
                ": runs[0]: missing required field 'transmissions' (as otaform sim or run "
                "writes it)");
  EXPECT_EQ(with([](auto& d) { d["runs"][0]["transmissions"]["ota"] = "3"; }),
            file +
                ": runs[0].transmissions.ota = \"3\", expected a number (as otaform sim or "
                "run writes it)");
  EXPECT_EQ(with([](auto& d) { d["runs"][0]["injections"] = {7}; }),
            file +
                ": runs[0].injections[0] = 7, expected an object (as otaform sim or run writes "
                "it)");
  EXPECT_EQ(with([](auto& d) {
              d["runs"][0]["tick_jitter_ms"] = {{"p50", 1}};
            }),
            file +
                ": runs[0].tick_jitter_ms: missing required field 'p99' (as otaform sim or "
                "run writes it)");
  EXPECT_EQ(with([](auto& d) {
              d["failure"] = {{"reason", 1}};
            }),
            file + ": failure.reason = 1, expected a string (as otaform sim or run writes it)");
  EXPECT_EQ(with([](auto& d) { d["runs"][0]["late_broadcasts"] = 0.5; }),
            file +
                ": runs[0].late_broadcasts = 0.5, expected an integer (as otaform sim or run "
                "writes it)");
}

TEST_F(HostileDirectory, FilesThatAreNotRegularAreRefusedAtOnce) {
  // Each used to block analyze (a FIFO without a writer) or read forever (/dev/zero).
  const auto fifo = [&](const std::filesystem::path& file) {
    std::filesystem::remove(file);
    ASSERT_EQ(::mkfifo(file.c_str(), 0600), 0) << file;
  };
  const std::string not_regular =
      "expected a regular file (not a directory, FIFO, socket or device)";
  fifo(dir() / "summary.json");
  EXPECT_EQ(analyze_error(), (dir() / "summary.json").string() + ": " + not_regular);
  std::filesystem::remove(dir() / "summary.json");  // an ofstream would block on the FIFO
  tmp_.write("summary.json", summary_);
  ASSERT_EQ(analyze_error(), "<no error>");

  for (const char* csv : {"agents.csv", "weights.csv", "rounds.csv"}) {
    SCOPED_TRACE(csv);
    const auto file = dir() / "straight" / csv;
    const std::string text = read_text(file);
    std::filesystem::remove(file);
    std::filesystem::create_symlink("/dev/zero", file);
    EXPECT_EQ(analyze_error(), file.string() + ": " + not_regular);
    fifo(file);
    EXPECT_EQ(analyze_error(), file.string() + ": " + not_regular);
    std::filesystem::remove(file);
    tmp_.write("straight/" + std::string(csv), text);
  }
  EXPECT_EQ(analyze_error(), "<no error>");
}

TEST_F(HostileDirectory, CsvIndexCellsAreCheckedBeforeTheyIndexMemory) {
  const auto agents = dir() / "straight" / "agents.csv";
  const std::string text = read_text(agents);
  const auto with_agents = [&](const std::string& first_cells) {
    std::string changed = text;
    const auto row = changed.find('\n') + 1;  // the first data row: "0,0,0,..."
    changed.replace(row, 6, first_cells);
    tmp_.write("straight/agents.csv", changed);
    return analyze_error();
  };
  // An empty k read as NaN and indexed a vector with it (a crash).
  EXPECT_THAT(with_agents(",0,0,"), HasSubstr("agents.csv: k = nan, expected an integer in 0.."));
  EXPECT_THAT(with_agents("-1,0,0,"), HasSubstr("agents.csv: k = -1, expected an integer"));
  EXPECT_THAT(with_agents("0,0,1e300,"),
              HasSubstr("agents.csv: agent = 1e+300, expected an integer in 0..99999"));
  // 2 billion instants for 33 rows: allocated before.
  EXPECT_THAT(with_agents("2e9,0,0,"),
              HasSubstr("agents.csv: k = 2000000000, expected an integer in 0..32"));
  EXPECT_THAT(
      with_agents("32,0,0,"),
      HasSubstr("33 rows for 33 instants of 3 agents, expected one row per agent and instant"));
  tmp_.write("straight/agents.csv", text);
  EXPECT_EQ(analyze_error(), "<no error>");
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
