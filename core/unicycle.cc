#include "core/unicycle.h"

#include <cmath>
#include <memory>

namespace otaform::core {
namespace {
Vec2 rotate_quarter(const Vec2& a) { return Vec2(-a.y(), a.x()); }  // J a
}  // namespace

Vec2 headway_point(const HeadwayLaw& law, const Vec2& p, double th, const Vec2& r) {
  return p + law.kappa * (p - r).norm() * Vec2(std::cos(th), std::sin(th));
}

Vec2 headway_field(const HeadwayLaw& law, const Vec2& z) {
  return -law.gamma * z + law.mu * rotate_quarter(z);
}

TrackingBound headway_bound(const HeadwayLaw& law) {
  const double k = law.kappa;
  return TrackingBound{(1.0 + k) / (1.0 - k), law.gamma};
}

Vec2 headway_control(const HeadwayLaw& law, const Vec2& p, double th, const Vec2& r) {
  const Vec2 diff = p - r;
  const double dist = diff.norm();
  if (dist == 0.0) return Vec2::Zero();  // at the reference: eps = 0, omega undefined; stay put
  const Vec2 e(std::cos(th), std::sin(th));
  const double eps = law.kappa * dist;
  const Vec2 f = headway_field(law, p + eps * e - r);
  const double v = e.dot(f) / (1.0 + law.kappa * e.dot(diff) / dist);
  const double omega = rotate_quarter(e).dot(f) / eps;
  return Vec2(v, omega);
}

Unicycle::Unicycle(const UnicycleParams& params) : law_(params.law) {}

State Unicycle::initial_state(const Vec2& p, double heading) const {
  return pose_state(p, heading);
}

Vec2 Unicycle::headway_point(const State& x, const Vec2& r) const {
  return core::headway_point(law_, x.head<2>(), x(2), r);
}

Vec2 Unicycle::headway_field(const Vec2& z) const { return core::headway_field(law_, z); }

Vec2 Unicycle::control(const State& x, const Vec2& r) const {
  return headway_control(law_, x.head<2>(), x(2), r);
}

void unicycle_rates(double th, const Vec2& u, State& dx) {
  dx.resize(3);
  dx << u(0) * std::cos(th), u(0) * std::sin(th), u(1);
}

void Unicycle::derivative(const State& x, const Vec2& r, State& dx) const {
  unicycle_rates(x(2), control(x, r), dx);
}

std::optional<TrackingBound> Unicycle::bound() const { return headway_bound(law_); }

std::unique_ptr<TrackingSystem> ModelTraits<UnicycleParams>::build(const UnicycleParams& params) {
  return std::make_unique<Unicycle>(params);
}

}  // namespace otaform::core
