#include "core/car_like.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include "core/unicycle.h"

namespace otaform::core {
namespace {
constexpr double kPi = 3.14159265358979323846;

/// d = ||r - p|| and phi, the signed angle from e(th) to r - p, in (-pi, pi].
struct Bearing {
  double d;
  double phi;
};
Bearing bearing(const State& x, const Vec2& r) {
  const Vec2 to_r = r - x.head<2>();
  const Vec2 e(std::cos(x(2)), std::sin(x(2)));
  return {to_r.norm(), std::atan2(e.x() * to_r.y() - e.y() * to_r.x(), e.dot(to_r))};
}

/// phi / sin(phi), the ratio of arc length to chord (1 at phi = 0).
double arc_over_chord(double phi) { return phi == 0.0 ? 1.0 : phi / std::sin(phi); }
}  // namespace

CarLike::CarLike(const CarLikeParams& params)
    : params_(params), max_curvature_(std::tan(params.max_steering) / params.wheelbase) {}

State CarLike::initial_state(const Vec2& p, double heading) const { return pose_state(p, heading); }

double CarLike::min_turning_radius() const { return 1.0 / max_curvature_; }

TrackingBound CarLike::pursuit_bound() const { return TrackingBound{kPi / 2.0, params_.gamma}; }

bool CarLike::in_pursuit_region(const State& x, const Vec2& r) const {
  const Bearing b = bearing(x, r);
  // |k| <= 1/R_min written without dividing by d: 2 |sin phi| <= d / R_min.
  return b.d > 0.0 && std::abs(b.phi) <= kPi / 2.0 &&
         2.0 * std::abs(std::sin(b.phi)) <= b.d * max_curvature_;
}

Vec2 CarLike::control(const State& x, const Vec2& r) const {
  const Bearing b = bearing(x, r);
  if (b.d == 0.0) return Vec2::Zero();
  const double k = 2.0 * std::sin(b.phi) / b.d;  // the arc through r
  const double r_min = min_turning_radius();
  if (std::abs(b.phi) <= kPi / 2.0) {  // ahead: pursuit, the arc clipped to the steering limit
    const double c = std::clamp(k, -max_curvature_, max_curvature_);
    return Vec2(params_.gamma * b.d * arc_over_chord(b.phi), c);
  }
  // Behind: the tightest turn toward r while r is well outside that turning circle
  // (|k| R_min <= 1/2), straight once it is inside (|k| R_min >= 1), linear in between, so the
  // curvature is continuous in the state (no chattering along the circle's edge).
  const double turn = std::clamp(2.0 * (1.0 - std::abs(k) * r_min), 0.0, 1.0);
  return Vec2(params_.gamma * (b.d + kPi * r_min), std::copysign(turn * max_curvature_, b.phi));
}

double CarLike::steering(const State& x, const Vec2& r) const {
  return std::atan(params_.wheelbase * control(x, r)(1));
}

void CarLike::derivative(const State& x, const Vec2& r, State& dx) const {
  const Vec2 u = control(x, r);
  unicycle_rates(x(2), Vec2(u(0), u(0) * u(1)), dx);  // th' = v c = v tan(delta) / Lw
}

std::unique_ptr<TrackingSystem> ModelTraits<CarLikeParams>::build(const CarLikeParams& params) {
  return std::make_unique<CarLike>(params);
}

}  // namespace otaform::core
