#pragma once
/// Figures from an output directory's files, drawn by gnuplot (scripts are kept beside the PNGs
/// so users can restyle them). Each function returns an empty string on success, else the reason.

#include <filesystem>
#include <string>
#include <vector>

namespace otaform::output {

struct PlottedRun {
  std::string label;
  std::string slug;
};

/// DIR/mse.png: MSE over time on a log axis, every run overlaid and labelled (the paper's figure).
std::string plot_mse(const std::filesystem::path& out_dir, const std::vector<PlottedRun>& runs);

/// DIR/<slug>/trajectories.png: each agent's path, its final position and its target in the
/// formation reached (mean final shifted position + d_i).
std::string plot_trajectories(const std::filesystem::path& out_dir, const PlottedRun& run);

/// Both figures for every run; failures are returned one per line.
std::string plot_all(const std::filesystem::path& out_dir, const std::vector<PlottedRun>& runs);

}  // namespace otaform::output
