#pragma once
#include "core/dynamics_models.h"
#include "core/tracking_system.h"

namespace otaform::core {

/// p' = u, u = -k (p - r). Assumption 1 with C = 1, lambda = k (exactly: p - r = e^{-kt}(p0 - r)).
class SingleIntegrator final : public TrackingSystem {
 public:
  explicit SingleIntegrator(const SingleIntegratorParams& params);

  std::string_view name() const override { return ModelTraits<SingleIntegratorParams>::kName; }
  int state_dim() const override { return 2; }
  State initial_state(const Vec2& p, double heading) const override;
  void derivative(const State& x, const Vec2& r, State& dx) const override;
  Vec2 position(const State& x) const override { return x.head<2>(); }
  std::optional<double> heading(const State& /*x*/) const override { return std::nullopt; }
  std::optional<TrackingBound> bound() const override { return TrackingBound{1.0, k_}; }

 private:
  double k_;
};

}  // namespace otaform::core
