#pragma once
#include "core/dynamics_models.h"
#include "core/tracking_system.h"

namespace otaform::core {

/// Headway point q = p + kappa ||p - r|| e(th), e(th) = [cos th, sin th].
Vec2 headway_point(const HeadwayLaw& law, const Vec2& p, double th, const Vec2& r);
/// F(z) = -gamma z + mu J z.
Vec2 headway_field(const HeadwayLaw& law, const Vec2& z);
/// Assumption 1 of the unsaturated law: C = (1+kappa)/(1-kappa), lambda = gamma.
TrackingBound headway_bound(const HeadwayLaw& law);

/// The paper's headway law for a unicycle-like base at position p with heading th, reference r:
/// the inputs (v, omega) below (eps = kappa ||p - r||), giving q' = F(z) for q = p + eps e(th).
/// q' is linear in (v, omega): scaling both by s gives q' = s F(z). Shared by every platform
/// driven by the law (Unicycle, DifferentialDrive, CarLike). At p = r: (0, 0).
Vec2 headway_control(const HeadwayLaw& law, const Vec2& p, double th, const Vec2& r);

/// Unicycle kinematics with inputs u = (v, omega): dx = (v cos th, v sin th, omega), dx sized 3.
void unicycle_rates(double th, const Vec2& u, State& dx);

/// Unicycle p' = v e(th), th' = omega, e = [cos th, sin th], driven by the paper's headway law:
///   eps = kappa ||p - r||, q = p + eps e, z = q - r, F(z) = -gamma z + mu J z, J = [[0,-1],[1,0]],
///   v = e.F / (1 + kappa e.(p-r)/||p-r||),  omega = (J e).F / eps.
/// The paper prints omega = e.F / eps; only (J e).F gives q' = F(z) (docs/design.md §1). Then
/// ||z(t)|| = e^{-gamma t} ||z(0)|| and (1-kappa)||p-r|| <= ||z|| <= (1+kappa)||p-r|| give
/// Assumption 1 with C = (1+kappa)/(1-kappa), lambda = gamma. At p = r: v = omega = 0.
class Unicycle final : public TrackingSystem {
 public:
  explicit Unicycle(const UnicycleParams& params);

  std::string_view name() const override { return ModelTraits<UnicycleParams>::kName; }
  int state_dim() const override { return 3; }
  State initial_state(const Vec2& p, double heading) const override;
  void derivative(const State& x, const Vec2& r, State& dx) const override;
  Vec2 position(const State& x) const override { return x.head<2>(); }
  std::optional<double> heading(const State& x) const override { return x(2); }
  std::optional<TrackingBound> bound() const override;

  /// Inputs (v, omega) of the law at state x; exposed for tests.
  Vec2 control(const State& x, const Vec2& r) const;
  /// Headway point q = p + kappa ||p - r|| e(th).
  Vec2 headway_point(const State& x, const Vec2& r) const;
  /// F(z) = -gamma z + mu J z.
  Vec2 headway_field(const Vec2& z) const;

 private:
  HeadwayLaw law_;
};

}  // namespace otaform::core
