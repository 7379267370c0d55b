#pragma once
/// One run's files read back from an output directory: DIR/<slug>/agents.csv, weights.csv and
/// rounds.csv, in the shapes the theory needs.

#include <filesystem>
#include <string>
#include <vector>

#include "core/theory.h"
#include "core/types.h"

namespace otaform::analysis {

struct RunData {
  std::vector<double> times;          ///< t_0..t_K
  core::RealisedRun realised;         ///< p_i,k (k = 0..K), r_i,k+ (k = 0..K-1)
  std::vector<core::Matrix> weights;  ///< H_0..H_{K-1}; empty when weights.csv is absent
  bool has_weights = false;
  int n_agents = 0;
  int rounds() const { return static_cast<int>(realised.references.size()); }
};

/// Reads DIR/<slug>/. Throws std::runtime_error naming the file on a missing or malformed
/// agents.csv or weights.csv (a missing weights.csv only clears has_weights).
RunData load_run_data(const std::filesystem::path& run_dir);

}  // namespace otaform::analysis
