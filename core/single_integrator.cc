#include "core/single_integrator.h"

#include <memory>

namespace otaform::core {

SingleIntegrator::SingleIntegrator(const SingleIntegratorParams& params) : k_(params.k) {}

State SingleIntegrator::initial_state(const Vec2& p, double /*heading*/) const {
  State x(2);
  x << p;
  return x;
}

void SingleIntegrator::derivative(const State& x, const Vec2& r, State& dx) const {
  dx.resize(2);
  dx = -k_ * (x - r);
}

std::unique_ptr<TrackingSystem> ModelTraits<SingleIntegratorParams>::build(
    const SingleIntegratorParams& params) {
  return std::make_unique<SingleIntegrator>(params);
}

}  // namespace otaform::core
