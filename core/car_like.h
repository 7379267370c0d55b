#pragma once
#include "core/dynamics_models.h"
#include "core/tracking_system.h"

namespace otaform::core {

/// Car-like robot as a kinematic bicycle, state (x, y, th) with p the rear-axle midpoint:
///   p' = v e(th),  th' = v c,  c = tan(delta) / Lw,  |delta| <= delta_max < pi/2,
/// so the path curvature |c| is at most 1 / R_min, R_min = Lw / tan(delta_max).
///
/// Tracking law (pure pursuit with exponential arc length). With d = ||r - p||, phi the signed
/// angle from e(th) to r - p, the circle through p tangent to e(th) and through r has curvature
/// k = 2 sin(phi) / d and, from p to r, arc length s = d phi / sin(phi) (s = d at phi = 0).
///   ahead, |phi| <= pi/2:  v = gamma s, c = k clipped to +-1/R_min (pure pursuit; region A is
///       the part where k needs no clipping: r reachable on one forward arc);
///   behind, |phi| > pi/2:  v = gamma (d + pi R_min), c = sign(phi) g / R_min toward r, with
///       g = clamp(2 (1 - |k| R_min), 0, 1): the tightest turn while r is well outside that
///       turning circle, straight once r is inside it, continuous in between (no chattering).
/// In A the car stays on its arc (k is constant along it: k' = 2 v cos(phi) (k - c) / d), so
/// s(t) = e^{-gamma t} s(0) and d <= s <= (phi/sin phi) d: Assumption 1 holds from every start in A
/// with C = pi/2, lambda = gamma (closed form; A is forward invariant). The manoeuvres bring
/// every other state into A: with r ahead but inside the turning circle the car passes r, with r
/// behind and inside it the car drives on until r is outside, then turns toward it. Their
/// excursion is of order R_min, so ||p(t) - r|| / ||p(tau) - r|| is not bounded uniformly as
/// ||p(tau) - r|| -> 0 with r beside or behind the car (no law can do better than ~sqrt(R_min d)
/// for a sideways step d, even reversing): no (C, lambda) holds for all states, bound() is
/// nullopt (the pair above holds on A; docs/platforms.md gives pairs measured from step
/// responses for d >= R_min).
/// This is not the paper's headway law: that law turns in place (v = 0, omega != 0 where
/// e.(r - p)/||r - p|| = kappa), which a car cannot; clipping its steering stalls there for good,
/// and raising its speed to fit the curvature makes it orbit the reference (docs/platforms.md).
class CarLike final : public TrackingSystem {
 public:
  explicit CarLike(const CarLikeParams& params);

  std::string_view name() const override { return ModelTraits<CarLikeParams>::kName; }
  int state_dim() const override { return 3; }
  State initial_state(const Vec2& p, double heading) const override;
  void derivative(const State& x, const Vec2& r, State& dx) const override;
  Vec2 position(const State& x) const override { return x.head<2>(); }
  std::optional<double> heading(const State& x) const override { return x(2); }
  /// nullopt: no pair holds for every state (see above); pursuit_bound() holds on region A.
  std::optional<TrackingBound> bound() const override { return std::nullopt; }

  /// C = pi/2, lambda = gamma: Assumption 1 for every start in region A.
  TrackingBound pursuit_bound() const;
  /// True when r is reachable from x on one forward arc within the steering limit (region A).
  bool in_pursuit_region(const State& x, const Vec2& r) const;
  /// Applied (v, c): speed (m/s, >= 0) and path curvature (1/m, |c| <= 1/R_min).
  Vec2 control(const State& x, const Vec2& r) const;
  /// Steering angle delta = atan(Lw c), |delta| <= delta_max.
  double steering(const State& x, const Vec2& r) const;
  /// R_min = Lw / tan(delta_max), the smallest turning radius.
  double min_turning_radius() const;

 private:
  CarLikeParams params_;
  double max_curvature_;  ///< 1 / R_min
};

}  // namespace otaform::core
