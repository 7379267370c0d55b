#pragma once
/// A plant closed with its tracking controller, driven toward a constant reference r.
/// Assumption 1 of the paper: ||p(t) - r|| <= C e^{-lambda (t - tau)} ||p(tau) - r||.

#include <optional>
#include <string_view>

#include "core/types.h"

namespace otaform::core {

/// The (C, lambda) of Assumption 1, where a model knows them in closed form.
struct TrackingBound {
  double C = 1.0;
  double lambda = 0.0;
};

/// The state [x, y, th] of the planar pose models (unicycle, differential drive, car-like).
inline State pose_state(const Vec2& p, double heading) {
  State x(3);
  x << p, heading;
  return x;
}

class TrackingSystem {
 public:
  virtual ~TrackingSystem() = default;

  virtual std::string_view name() const = 0;
  virtual int state_dim() const = 0;
  /// State at rest at position p with heading th (velocities zero).
  virtual State initial_state(const Vec2& p, double heading) const = 0;
  /// Closed-loop vector field x' = f(x, u(x, r)) for a constant reference r.
  virtual void derivative(const State& x, const Vec2& r, State& dx) const = 0;
  virtual Vec2 position(const State& x) const = 0;
  /// Heading in radians where the state defines one (a point mass at rest has none).
  virtual std::optional<double> heading(const State& x) const = 0;
  /// Closed-form (C, lambda) of Assumption 1, or nullopt when the model has none.
  virtual std::optional<TrackingBound> bound() const = 0;
};

}  // namespace otaform::core
