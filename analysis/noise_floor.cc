#include "analysis/noise_floor.h"

#include <algorithm>
#include <cmath>

#include "core/dynamics_factory.h"

namespace otaform::analysis {
namespace {

bool has_noise(const core::ChannelSpec& channel) {
  if (channel.protocol != core::Protocol::kOverTheAir) return false;
  if (channel.impairments.noise) return true;
  return std::any_of(
      channel.timeline.begin(), channel.timeline.end(),
      [](const core::ChannelEvent& e) { return e.impairments && e.impairments->noise; });
}

}  // namespace

FloorWatch::FloorWatch(const core::RunSpec& run) : schedule_(run.timing, run.seed) {
  if (!has_noise(run.channel) ||
      run.agents.size() > static_cast<std::size_t>(core::NoiseFloorPredictor::kMaxAgents)) {
    return;
  }
  const double period = 0.5 * (run.timing.T_min + run.timing.T_max);
  std::vector<core::PeriodResponse> agents;
  std::vector<core::Vec2> shifted;
  for (const core::AgentSpec& agent : run.agents) {
    agents.push_back(core::period_response(*core::make_tracking_system(agent.dynamics), period));
    shifted.push_back(agent.position - agent.displacement);
  }
  predictor_.emplace(agents, shifted);
}

void FloorWatch::observe(int /*k*/, const core::RoundOutcome& round) {
  if (predictor_) predictor_->add_round(round.weights, round.zeta_noise_variance);
}

FloorEstimate FloorWatch::estimate(const std::vector<double>& mse) const {
  FloorEstimate e;
  const double from = schedule_.end() / 2.0;
  double measured = 0.0, predicted = 0.0;
  int count = 0;
  for (std::size_t k = 0; k < mse.size(); ++k) {
    if (schedule_.t(static_cast<int>(k)) < from) continue;
    measured += mse[k];
    // The prediction for instant k >= 1 follows round k - 1.
    if (predictor_ && k >= 1 && k - 1 < predictor_->mse().size())
      predicted += predictor_->mse()[k - 1];
    ++count;
  }
  e.measured = count ? measured / count : std::nan("");
  e.predicted = predictor_ && count ? predicted / count : std::nan("");
  return e;
}

}  // namespace otaform::analysis
