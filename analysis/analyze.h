#pragma once
/// `otaform analyze DIR`: adds a `theory` object to every run of DIR/summary.json, writes each
/// run's theory.csv and mixing.csv, the analysis figures and DIR/report.html. Works on any output
/// directory of `otaform sim` or `otaform run` that holds scenario.json.

#include <cstddef>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "analysis/run_theory.h"
#include "core/scenario.h"

namespace otaform::analysis {

/// Largest summary.json analyze reads (a run's entry holds a few numbers per agent).
inline constexpr std::size_t kMaxSummaryBytes = std::size_t{64} << 20;

struct AnalyzeOptions {
  TheoryOptions theory;
  bool plots = true;
  bool report = true;
};

struct AnalyzeResult {
  nlohmann::json summary;  ///< summary.json as rewritten
  std::string warnings;    ///< figures that could not be drawn, one per line
};

/// Throws config::ScenarioError (scenario.json) or std::runtime_error (files) naming the file:
/// summary.json is read as hostile JSON (config/json_file.h) of at most kMaxSummaryBytes and
/// refused naming the field when a field analyze or the report reads has the wrong type; the CSVs
/// as in load_run_data (regular files of at most kMaxCsvBytes).
AnalyzeResult analyze_directory(const std::filesystem::path& dir,
                                const AnalyzeOptions& options = {});

/// What `otaform sim` and the orchestrator call after OutputDirectory::finish: records the
/// scenario (write_scenario_record) and analyzes the directory.
AnalyzeResult finish_analysis(const std::filesystem::path& dir, const core::Scenario& scenario,
                              bool plots);

/// One log-ready line per run: "slug: Theorem 1 not certified (T* = 61.2 s > T_min = 0.1 s);
/// Theorem 2 not certified (min margin -0.31)".
std::string theory_line(const nlohmann::json& run);

}  // namespace otaform::analysis
