#pragma once
/// The analysis figures of an output directory, drawn by gnuplot (scripts kept beside the PNGs):
///   DIR/transmissions.png  cumulative orthogonal transmissions, OTA vs node-to-node, every run
///   DIR/tau1.png           tau_1(H_k) per round and of Theorem 2's window product, one panel a run
///   DIR/mixing.png         the mixing curve mu_L = 1 - max_k tau_1(window of L), every run
///   DIR/margins.png        Theorem 2: max_i sigma*beta per round against the bound, a panel a run
/// Each function returns an empty string on success, else the reason.

#include <filesystem>
#include <string>
#include <vector>

namespace otaform::analysis {

struct FigureRun {
  std::string label;
  std::string slug;
};

std::string plot_transmissions(const std::filesystem::path& dir,
                               const std::vector<FigureRun>& runs);
std::string plot_tau1(const std::filesystem::path& dir, const std::vector<FigureRun>& runs);
std::string plot_mixing(const std::filesystem::path& dir, const std::vector<FigureRun>& runs);
std::string plot_margins(const std::filesystem::path& dir, const std::vector<FigureRun>& runs);
/// All four; failures one per line.
std::string plot_theory_figures(const std::filesystem::path& dir,
                                const std::vector<FigureRun>& runs);

}  // namespace otaform::analysis
