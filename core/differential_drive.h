#pragma once
#include "core/dynamics_models.h"
#include "core/tracking_system.h"

namespace otaform::core {

/// Differential-drive base, state (x, y, th): p' = v e(th), th' = omega with
///   v = R (wr + wl) / 2,  omega = R (wr - wl) / L   (wheel radius R, axle length L),
/// driven by the paper's headway law (headway_control): the law's (v, omega) become the demanded
/// wheel speeds wl, wr = (v -/+ omega L/2) / R; if max(|wl|, |wr|) > w_max both are scaled by
/// s = w_max / max(|wl|, |wr|) (the ratio, hence the path curvature, is kept) and mapped back.
///
/// What saturation does to Assumption 1: q' is linear in (v, omega), so the saturated base has
/// q' = s F(z) with 0 < s <= 1 and ||z||' = -s gamma ||z|| (the rotation mu J z keeps the norm).
/// ||z|| still decreases monotonically and (1-kappa)||p-r|| <= ||z|| <= (1+kappa)||p-r|| holds, so
/// C = (1+kappa)/(1-kappa) is kept, but the rate drops to gamma s while saturated. The unicycle's
/// lambda = gamma holds only while unsaturated. Since |omega| <= G (1+kappa)/kappa does not vanish
/// at the reference (G = sqrt(gamma^2 + mu^2)) and |v| grows with ||p - r||, no single rate holds
/// for every initial distance: bound() is nullopt, bound_within(D) gives the proven pair for
/// starting distances ||p(tau) - r|| <= D.
class DifferentialDrive final : public TrackingSystem {
 public:
  explicit DifferentialDrive(const DifferentialDriveParams& params);

  std::string_view name() const override { return ModelTraits<DifferentialDriveParams>::kName; }
  int state_dim() const override { return 3; }
  State initial_state(const Vec2& p, double heading) const override;
  void derivative(const State& x, const Vec2& r, State& dx) const override;
  Vec2 position(const State& x) const override { return x.head<2>(); }
  std::optional<double> heading(const State& x) const override { return x(2); }
  /// nullopt: with finite w_max no rate holds uniformly in the initial distance (see above).
  std::optional<TrackingBound> bound() const override { return std::nullopt; }

  /// Assumption 1 for ||p(tau) - r|| <= D: C = (1+kappa)/(1-kappa) and
  ///   lambda = gamma min(1, w_max / W(D)),  W(D) = G (1+kappa)/R (C D/(1-kappa) + L/(2 kappa)),
  /// W(D) bounding the demanded wheel speed along every such trajectory (||p(t) - r|| <= C D).
  /// lambda = gamma (the unicycle's pair) whenever W(D) <= w_max. Throws std::invalid_argument
  /// for D < 0.
  TrackingBound bound_within(double max_distance) const;

  /// Applied (saturated) wheel speeds (wl, wr), rad/s: |wl|, |wr| <= w_max.
  Vec2 wheel_speeds(const State& x, const Vec2& r) const;
  /// Applied (v, omega) after saturation.
  Vec2 control(const State& x, const Vec2& r) const;
  /// s in (0, 1]: the factor saturation scaled the law's wheel speeds by (1 = unsaturated).
  double saturation_scale(const State& x, const Vec2& r) const;

 private:
  /// Demanded wheel speeds of the headway law (before saturation).
  Vec2 demanded_wheel_speeds(const State& x, const Vec2& r) const;

  DifferentialDriveParams params_;
};

}  // namespace otaform::core
