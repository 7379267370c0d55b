#pragma once
/// Assumption 1's (C, lambda) estimated from step responses, for models whose bound() is nullopt.
///
/// Method: from rest at unit distance from r = 0, in `directions` directions (and, for models with
/// a heading, `headings` initial headings each), integrate the closed loop with RK4 and sample the
/// envelope E(t_j) = max over responses of ||p(t_j) - r|| / ||p(0) - r|| every `sample` seconds
/// until E < `floor` or t = `horizon`. lambda is minus the least-squares slope of ln E(t) against t
/// (fit quality: its R^2); C = max_j E(t_j) e^{lambda t_j}, so C e^{-lambda t} bounds every sample.
/// An estimate, not a proof: it holds on the sampled responses only.

#include "core/tracking_system.h"

namespace otaform::core {

struct StepResponseOptions {
  int directions = 8;
  int headings = 8;
  double sample = 0.01;   ///< s between envelope samples
  double dt = 1e-3;       ///< RK4 step
  double horizon = 60.0;  ///< s, longest response
  double floor = 1e-9;    ///< stop once the envelope is this small
};

struct TrackingFit {
  TrackingBound bound;     ///< lambda = 0 when the envelope did not decay (nothing certified)
  double r_squared = 0.0;  ///< of the log-linear fit of the envelope
  int responses = 0;
  int samples = 0;
  double duration = 0.0;  ///< s of response used
};

TrackingFit estimate_tracking_bound(const TrackingSystem& system,
                                    const StepResponseOptions& options = {});

}  // namespace otaform::core
