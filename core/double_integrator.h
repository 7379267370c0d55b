#pragma once
#include "core/dynamics_models.h"
#include "core/tracking_system.h"

namespace otaform::core {

/// Double integrator p'' = u with the PD law u = -kp (p - r) - kd p'. State [p, v].
/// The error e = (p - r, v) obeys e' = A e, A = [[0, I], [-kp I, -kd I]], so
/// ||e(t)|| <= cond(V) e^{-lambda t} ||e(0)|| with V the eigenvectors of [[0,1],[-kp,-kd]] and
/// lambda = -max Re(eig). This is Assumption 1 for the full state error; it is the paper's
/// position form whenever the agent is at rest at tau. No closed form when kd^2 = 4 kp
/// (defective A): bound() is then nullopt.
class DoubleIntegrator final : public TrackingSystem {
 public:
  explicit DoubleIntegrator(const DoubleIntegratorParams& params);

  std::string_view name() const override { return ModelTraits<DoubleIntegratorParams>::kName; }
  int state_dim() const override { return 4; }
  State initial_state(const Vec2& p, double heading) const override;
  void derivative(const State& x, const Vec2& r, State& dx) const override;
  Vec2 position(const State& x) const override { return x.head<2>(); }
  /// Direction of the velocity; none while at rest.
  std::optional<double> heading(const State& x) const override;
  std::optional<TrackingBound> bound() const override { return bound_; }

 private:
  DoubleIntegratorParams params_;
  std::optional<TrackingBound> bound_;
};

}  // namespace otaform::core
