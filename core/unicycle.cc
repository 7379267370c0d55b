#include "core/unicycle.h"

#include <cmath>

namespace otaform::core {
namespace {
Vec2 rotate_quarter(const Vec2& a) { return Vec2(-a.y(), a.x()); }  // J a
}  // namespace

Unicycle::Unicycle(const UnicycleParams& params) : params_(params) {}

State Unicycle::initial_state(const Vec2& p, double heading) const {
  State x(3);
  x << p, heading;
  return x;
}

Vec2 Unicycle::headway_point(const State& x, const Vec2& r) const {
  const Vec2 p = x.head<2>();
  const Vec2 e(std::cos(x(2)), std::sin(x(2)));
  return p + params_.kappa * (p - r).norm() * e;
}

Vec2 Unicycle::headway_field(const Vec2& z) const {
  return -params_.gamma * z + params_.mu * rotate_quarter(z);
}

Vec2 Unicycle::control(const State& x, const Vec2& r) const {
  const Vec2 p = x.head<2>();
  const Vec2 diff = p - r;
  const double dist = diff.norm();
  if (dist == 0.0) return Vec2::Zero();  // at the reference: eps = 0, omega undefined; stay put
  const Vec2 e(std::cos(x(2)), std::sin(x(2)));
  const double eps = params_.kappa * dist;
  const Vec2 f = headway_field(p + eps * e - r);
  const double v = e.dot(f) / (1.0 + params_.kappa * e.dot(diff) / dist);
  const double omega = rotate_quarter(e).dot(f) / eps;
  return Vec2(v, omega);
}

void Unicycle::derivative(const State& x, const Vec2& r, State& dx) const {
  const Vec2 u = control(x, r);
  dx.resize(3);
  dx << u(0) * std::cos(x(2)), u(0) * std::sin(x(2)), u(1);
}

std::optional<TrackingBound> Unicycle::bound() const {
  const double k = params_.kappa;
  return TrackingBound{(1.0 + k) / (1.0 - k), params_.gamma};
}

}  // namespace otaform::core
