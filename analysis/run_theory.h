#pragma once
/// What the paper's conditions certify for one realised run (docs/design.md §1 Theory; formulas in
/// core/theory.h, method and wording in docs/theory.md).

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "analysis/run_data.h"
#include "core/scenario.h"
#include "core/theory.h"
#include "core/theory_step_response.h"

namespace otaform::analysis {

struct TheoryOptions {
  int max_window = 10;   ///< L_max of the mixing curve
  int sigma_grid = 400;  ///< grid of sigma_min in (0, 1] for Theorem 2
};

/// Assumption 1 constants of one agent: the model's closed form, or a step-response fit.
struct AgentTracking {
  core::TrackingBound bound;
  std::optional<core::TrackingFit> fit;  ///< set when estimated
};

/// Per agent of the run, in id order. Identical dynamics specs share one fit.
std::vector<AgentTracking> tracking_constants(const core::RunSpec& run);

struct RunTheory {
  std::vector<AgentTracking> tracking;
  std::vector<core::MixingWindow> curve;  ///< empty without weights
  core::Theorem1Result theorem1;
  core::Theorem2Result theorem2;
  std::vector<double> tau1_rounds;  ///< tau_1(H_k)
  std::vector<double> tau1_window;  ///< tau_1 of the window of Theorem 2's L starting at k
  bool has_weights = false;
};

RunTheory compute_run_theory(const core::RunSpec& run, const RunData& data,
                             const TheoryOptions& options = {});

/// The run's `theory` object for summary.json.
nlohmann::json theory_json(const RunTheory& theory, const core::RunSpec& run);

/// DIR/<slug>/theory.csv (per round) and mixing.csv (per window length).
void write_theory_tables(const std::filesystem::path& run_dir, const RunTheory& theory,
                         const RunData& data);

/// "certified" / "not certified".
std::string status_word(bool certified);

}  // namespace otaform::analysis
