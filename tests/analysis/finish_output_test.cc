#include "analysis/finish_output.h"

#include <gtest/gtest.h>
#include <spdlog/sinks/ringbuffer_sink.h>
#include <spdlog/spdlog.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "analysis/scenarios.h"
#include "config/scenario_loader.h"
#include "config/temp_dir.h"
#include "output/output_directory.h"
#include "sim/simulator.h"

namespace otaform::analysis {
namespace {

using config::testing::TempDir;

/// Captures what the default logger prints while it lives.
class CapturedLog {
 public:
  CapturedLog() : sink_(std::make_shared<spdlog::sinks::ringbuffer_sink_mt>(256)) {
    previous_ = spdlog::default_logger();
    auto logger = std::make_shared<spdlog::logger>("captured", sink_);
    logger->set_pattern("[%l] %v");
    spdlog::set_default_logger(logger);
  }
  ~CapturedLog() { spdlog::set_default_logger(previous_); }
  /// The lines logged so far, without their line ends.
  std::vector<std::string> lines() const {
    std::vector<std::string> lines = sink_->last_formatted();
    for (auto& line : lines) {
      while (!line.empty() && (line.back() == '\n' || line.back() == '\r')) line.pop_back();
    }
    return lines;
  }
  /// The lines that contain `text`.
  std::vector<std::string> with(const std::string& text) const {
    std::vector<std::string> found;
    for (const auto& line : lines()) {
      if (line.find(text) != std::string::npos) found.push_back(line);
    }
    return found;
  }

 private:
  std::shared_ptr<spdlog::sinks::ringbuffer_sink_mt> sink_;
  std::shared_ptr<spdlog::logger> previous_;
};

/// Every run of `s` simulated into `out`, as `otaform sim` does before it finishes.
void simulate_all(output::OutputDirectory& out, const core::Scenario& s) {
  for (const auto& run : s.runs) {
    sim::simulate_run(run, out.begin_run(run));
    out.end_run({{"wall_ms", 12.0}});
  }
}

TEST(FinishOutput, WritesTheRecordAndTheTheoryThenSaysWhere) {
  TempDir tmp;
  const core::Scenario s = config::parse_scenario(testing::straight_line_scenario(), tmp.path());
  output::OutputDirectory out(tmp.path() / "out", s, "sim");
  simulate_all(out, s);
  const CapturedLog log;
  finish_output(out, s, false);
  EXPECT_TRUE(std::filesystem::exists(tmp.path() / "out" / "scenario.json"));
  std::ifstream f(tmp.path() / "out" / "summary.json");
  const auto summary = nlohmann::json::parse(f);
  for (const auto& run : summary["runs"]) EXPECT_TRUE(run.contains("theory")) << run["slug"];
  EXPECT_EQ(log.with("[info] theory: ").size(), s.runs.size());
  const auto lines = log.lines();
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(lines.back(), "[info] wrote " + (tmp.path() / "out" / "summary.json").string());
  EXPECT_TRUE(log.with("[warning]").empty());
}

TEST(FinishOutput, AFailedAnalysisIsAWarningAndTheSummaryStands) {
  TempDir tmp;
  const core::Scenario s = config::parse_scenario(testing::straight_line_scenario(), tmp.path());
  output::OutputDirectory out(tmp.path() / "out", s, "sim");
  simulate_all(out, s);
  core::Scenario ran = s;  // a record that does not match the directory: the analysis throws
  ran.runs[0].slug = "elsewhere";
  const CapturedLog log;
  EXPECT_NO_THROW(finish_output(out, ran, false));
  const auto warnings = log.with("[warning] analysis of ");
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("no run with slug 'straight'"), std::string::npos) << warnings[0];
  EXPECT_FALSE(log.with("[info] wrote ").empty());
  EXPECT_TRUE(std::filesystem::exists(tmp.path() / "out" / "summary.json"));
}

TEST(FinishOutput, RunSummaryLineNamesOutcomeMseRoundsTimeAndTransmissions) {
  const nlohmann::json run = {{"slug", "paper-1"},
                              {"outcome", "converged"},
                              {"mse_initial", 12.5},
                              {"mse_final", 3.25e-9},
                              {"rounds", 300},
                              {"wall_ms", 51.6},
                              {"transmissions", {{"ota", 900}, {"node_to_node", 6018}}}};
  const CapturedLog log;
  log_run_summary(run);
  ASSERT_EQ(log.lines().size(), 1u);
  EXPECT_EQ(log.lines()[0],
            "[info] paper-1: converged (MSE 1.250e+01 -> 3.250e-09), 300 rounds in 52 ms, OTA "
            "900 vs node-to-node 6018");
}

TEST(FinishOutput, EachPlotFailureIsOneWarning) {
  const CapturedLog log;
  warn_plot_failures("mse.png: gnuplot not found\n\ntrajectories.png: gnuplot not found\n");
  EXPECT_EQ(log.lines(), (std::vector<std::string>{"[warning] plots: mse.png: gnuplot not found",
                                                   "[warning] plots: trajectories.png: gnuplot not "
                                                   "found"}));
}

}  // namespace
}  // namespace otaform::analysis
