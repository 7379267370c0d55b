#pragma once
/// Fixed-step integration of a closed loop over one flow interval (t0, t1].

#include "core/scenario.h"
#include "core/tracking_system.h"

namespace otaform::core {

/// Number of equal steps of at most dt that cover (t0, t1]: the last step lands exactly on t1.
int step_count(double t0, double t1, double dt);

/// Integrates x' = f(x, r) from t0 to t1 in place, with steps h = (t1 - t0) / step_count(...).
/// RK4 (classical, order 4) or forward Euler (order 1). Allocation-free.
void integrate(const TrackingSystem& system, const Vec2& r, double t0, double t1,
               const IntegratorSpec& spec, State& x);

}  // namespace otaform::core
