#include "core/integrator.h"

#include <algorithm>
#include <cmath>

namespace otaform::core {

int step_count(double t0, double t1, double dt) {
  const double span = t1 - t0;
  if (span <= 0.0) return 0;
  // The small slack keeps T = 0.1, dt = 1e-3 at 100 steps despite rounding in T / dt.
  return std::max(1, static_cast<int>(std::ceil(span / dt - 1e-9)));
}

void integrate(const TrackingSystem& system, const Vec2& r, double t0, double t1,
               const IntegratorSpec& spec, State& x) {
  const int steps = step_count(t0, t1, spec.dt);
  if (steps == 0) return;
  const double h = (t1 - t0) / steps;
  State k1(x.size()), k2(x.size()), k3(x.size()), k4(x.size()), tmp(x.size());
  for (int s = 0; s < steps; ++s) {
    system.derivative(x, r, k1);
    if (spec.method == IntegratorMethod::kEuler) {
      x += h * k1;
      continue;
    }
    tmp = x + 0.5 * h * k1;
    system.derivative(tmp, r, k2);
    tmp = x + 0.5 * h * k2;
    system.derivative(tmp, r, k3);
    tmp = x + h * k3;
    system.derivative(tmp, r, k4);
    x += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
}

}  // namespace otaform::core
