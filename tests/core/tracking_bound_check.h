#pragma once
/// Test helper: checks Assumption 1, ||p(t) - r|| <= C e^{-lambda t} ||p(0) - r||, along a
/// finely sampled trajectory of any TrackingSystem.

#include <algorithm>
#include <cmath>

#include "core/integrator.h"
#include "core/tracking_system.h"

namespace otaform::core::testing {

struct BoundCheck {
  double worst_excess =
      0.0;  ///< max_t (||p(t) - r|| - C e^{-lambda t} ||p(0) - r||) / ||p(0) - r||
  double final_distance = 0.0;  ///< ||p(horizon) - r||
};

/// Integrates from x0 toward r with RK4 (dt = grid / 5), sampling every `grid` seconds.
inline BoundCheck check_tracking_bound(const TrackingSystem& system, State x, const Vec2& r,
                                       const TrackingBound& bound, double horizon,
                                       double grid = 1e-3) {
  const double d0 = (system.position(x) - r).norm();
  const IntegratorSpec fine{IntegratorMethod::kRk4, grid / 5.0};
  BoundCheck out;
  const int samples = static_cast<int>(std::lround(horizon / grid));
  for (int k = 1; k <= samples; ++k) {
    integrate(system, r, (k - 1) * grid, k * grid, fine, x);
    const double distance = (system.position(x) - r).norm();
    const double allowed = bound.C * std::exp(-bound.lambda * k * grid) * d0;
    out.worst_excess = std::max(out.worst_excess, (distance - allowed) / d0);
    out.final_distance = distance;
  }
  return out;
}

}  // namespace otaform::core::testing
