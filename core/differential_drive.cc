#include "core/differential_drive.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

#include "core/unicycle.h"

namespace otaform::core {
namespace {
/// s = min(1, w_max / max(|wl|, |wr|)): scales both wheels, keeping their ratio.
double scale_for(const Vec2& wheels, double max_wheel_speed) {
  const double peak = wheels.cwiseAbs().maxCoeff();
  return peak > max_wheel_speed ? max_wheel_speed / peak : 1.0;
}
}  // namespace

DifferentialDrive::DifferentialDrive(const DifferentialDriveParams& params) : params_(params) {}

State DifferentialDrive::initial_state(const Vec2& p, double heading) const {
  return pose_state(p, heading);
}

Vec2 DifferentialDrive::demanded_wheel_speeds(const State& x, const Vec2& r) const {
  const Vec2 u = headway_control(params_.law, x.head<2>(), x(2), r);
  const double half_turn = 0.5 * u(1) * params_.axle_length;  // omega L / 2
  return Vec2(u(0) - half_turn, u(0) + half_turn) / params_.wheel_radius;
}

double DifferentialDrive::saturation_scale(const State& x, const Vec2& r) const {
  return scale_for(demanded_wheel_speeds(x, r), params_.max_wheel_speed);
}

Vec2 DifferentialDrive::wheel_speeds(const State& x, const Vec2& r) const {
  const Vec2 w = demanded_wheel_speeds(x, r);
  return w * scale_for(w, params_.max_wheel_speed);
}

Vec2 DifferentialDrive::control(const State& x, const Vec2& r) const {
  const Vec2 w = wheel_speeds(x, r);
  const double R = params_.wheel_radius;
  return Vec2(R * (w(1) + w(0)) / 2.0, R * (w(1) - w(0)) / params_.axle_length);
}

void DifferentialDrive::derivative(const State& x, const Vec2& r, State& dx) const {
  unicycle_rates(x(2), control(x, r), dx);
}

TrackingBound DifferentialDrive::bound_within(double max_distance) const {
  if (!(max_distance >= 0.0)) {
    throw std::invalid_argument("DifferentialDrive::bound_within: max_distance = " +
                                std::to_string(max_distance) + ", expected >= 0");
  }
  const HeadwayLaw& law = params_.law;
  const double k = law.kappa;
  TrackingBound bound = headway_bound(law);
  const double G = std::hypot(law.gamma, law.mu);
  const double W = G * (1.0 + k) / params_.wheel_radius *
                   (bound.C * max_distance / (1.0 - k) + params_.axle_length / (2.0 * k));
  bound.lambda = law.gamma * std::min(1.0, params_.max_wheel_speed / W);
  return bound;
}

std::unique_ptr<TrackingSystem> ModelTraits<DifferentialDriveParams>::build(
    const DifferentialDriveParams& params) {
  return std::make_unique<DifferentialDrive>(params);
}

}  // namespace otaform::core
