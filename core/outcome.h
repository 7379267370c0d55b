#pragma once
/// Classifies a run from its MSE history (the rule is documented in docs/outputs.md).

#include <string_view>
#include <vector>

namespace otaform::core {

enum class Outcome { kConverging, kDiverging, kUndecided };

struct OutcomeRule {
  double min_rate = 0.01;         ///< |decay rate| in 1/s below which the trend is undecided
  double absolute_floor = 1e-20;  ///< an MSE at or below this counts as formed
};

/// From MSE_0..MSE_K at times t_0..t_K, with rate = decay_rate(times, mse), in this order:
///   diverging   if MSE_K is not finite;
///   converging  if MSE_K <= absolute_floor;
///   diverging   if rate >= min_rate and MSE_K > MSE_0;
///   converging  if rate <= -min_rate and MSE_K < MSE_0;
///   undecided   otherwise (the trend is too flat over the horizon to tell).
Outcome classify_outcome(const std::vector<double>& times, const std::vector<double>& mse_history,
                         const OutcomeRule& rule = {});
std::string_view outcome_name(Outcome outcome);

/// Least-squares slope of ln MSE against time over the second half of the history, in 1/s
/// (negative: decaying). NaN when fewer than two usable points.
double decay_rate(const std::vector<double>& times, const std::vector<double>& mse_history);

}  // namespace otaform::core
