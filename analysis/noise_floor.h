#pragma once
/// The steady-state formation error of a run with receiver noise, measured and predicted
/// (core/noise_floor.h): what `otaform sweep` puts in sweep.csv and draws in floor.png.
///
/// Steady state: the instants t_k >= horizon / 2. Measured: the mean MSE_k over them. Predicted:
/// the mean of core::NoiseFloorPredictor's MSE_k over the same instants, fed with the run's
/// realised H_k and the variances its noise gives each zeta, with each agent's response from
/// core::period_response at the mean period (T_min + T_max) / 2.

#include <optional>
#include <vector>

#include "core/channel_round.h"
#include "core/noise_floor.h"
#include "core/scenario.h"
#include "core/schedule.h"

namespace otaform::analysis {

struct FloorEstimate {
  double measured = 0.0;
  double predicted = 0.0;  ///< NaN when the run has no drawn noise or too many agents
};

class FloorWatch {
 public:
  /// Predicts when some round of `run` has drawn receiver noise over the air and n is at most
  /// core::NoiseFloorPredictor::kMaxAgents; else only measures.
  explicit FloorWatch(const core::RunSpec& run);

  /// Round k's outcome (rounds in order, as sim::simulate_run's observer).
  void observe(int k, const core::RoundOutcome& round);

  /// From the run's MSE history (instants 0..K, RunRecorder::mse_history).
  FloorEstimate estimate(const std::vector<double>& mse) const;

 private:
  core::Schedule schedule_;
  std::optional<core::NoiseFloorPredictor> predictor_;
};

}  // namespace otaform::analysis
