#pragma once
/// One run's files read back from an output directory: DIR/<slug>/agents.csv, weights.csv and
/// rounds.csv, in the shapes the theory needs.

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "core/theory.h"
#include "core/types.h"

namespace otaform::analysis {

/// Largest CSV file of an output directory analyze reads or hands to gnuplot (read whole:
/// about its own size in memory).
inline constexpr std::size_t kMaxCsvBytes = std::size_t{2} << 30;

/// Throws std::runtime_error naming `file` unless it is a regular file of at most kMaxCsvBytes
/// (config::regular_file_error): a FIFO or a link to /dev/zero in the directory would block or
/// never end.
void check_csv_file(const std::filesystem::path& file);

struct RunData {
  std::vector<double> times;                ///< t_0..t_K
  core::RealisedRun realised;               ///< p_i,k (k = 0..K), r_i,k+ (k = 0..K-1)
  std::vector<core::SparseMatrix> weights;  ///< H_0..H_{K-1}; empty when weights.csv is absent
  bool has_weights = false;
  int n_agents = 0;
  int rounds() const { return static_cast<int>(realised.references.size()); }
};

/// Reads DIR/<slug>/. Throws std::runtime_error naming the file on a missing or malformed
/// agents.csv or weights.csv (a missing weights.csv only clears has_weights), or one that
/// check_csv_file refuses.
RunData load_run_data(const std::filesystem::path& run_dir);

}  // namespace otaform::analysis
