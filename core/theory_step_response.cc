#include "core/theory_step_response.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/integrator.h"

namespace otaform::core {

TrackingFit estimate_tracking_bound(const TrackingSystem& system,
                                    const StepResponseOptions& options) {
  constexpr double kTwoPi = 6.283185307179586;
  const Vec2 r = Vec2::Zero();
  const bool has_heading = system.heading(system.initial_state(Vec2(1, 0), 0.0)).has_value();
  const int headings = has_heading ? std::max(options.headings, 1) : 1;
  std::vector<State> states;
  for (int d = 0; d < std::max(options.directions, 1); ++d) {
    const double phi = kTwoPi * d / std::max(options.directions, 1);
    for (int h = 0; h < headings; ++h) {
      states.push_back(
          system.initial_state(Vec2(std::cos(phi), std::sin(phi)), kTwoPi * h / headings));
    }
  }
  const IntegratorSpec rk4{IntegratorMethod::kRk4, options.dt};
  std::vector<double> t{0.0}, envelope{1.0};
  const int max_samples = static_cast<int>(std::lround(options.horizon / options.sample));
  for (int j = 1; j <= max_samples && envelope.back() >= options.floor; ++j) {
    double e = 0.0;
    for (State& x : states) {
      integrate(system, r, (j - 1) * options.sample, j * options.sample, rk4, x);
      const double d = system.position(x).norm();
      e = std::isfinite(d) ? std::max(e, d) : HUGE_VAL;
    }
    t.push_back(j * options.sample);
    envelope.push_back(e);
  }
  // Least squares of y = ln E on t, over the samples above the floor.
  double st = 0, sy = 0, stt = 0, sty = 0, syy = 0;
  int m = 0;
  for (std::size_t j = 0; j < t.size(); ++j) {
    if (!(envelope[j] >= options.floor) || !std::isfinite(envelope[j])) continue;
    const double y = std::log(envelope[j]);
    st += t[j], sy += y, stt += t[j] * t[j], sty += t[j] * y, syy += y * y;
    ++m;
  }
  TrackingFit fit;
  fit.responses = static_cast<int>(states.size());
  fit.samples = m;
  fit.duration = t.back();
  const double var_t = stt - st * st / m, var_y = syy - sy * sy / m, cov = sty - st * sy / m;
  const double slope = m >= 2 && var_t > 0 ? cov / var_t : 0.0;
  fit.r_squared = var_t > 0 && var_y > 0 ? cov * cov / (var_t * var_y) : 0.0;
  fit.bound.lambda = std::max(0.0, -slope);
  double c = 1.0;
  for (std::size_t j = 0; j < t.size(); ++j) {
    c = std::max(c, envelope[j] * std::exp(fit.bound.lambda * t[j]));
  }
  fit.bound.C = std::isfinite(c) ? c : HUGE_VAL;
  return fit;
}

}  // namespace otaform::core
