#include "core/double_integrator.h"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <cmath>
#include <memory>

namespace otaform::core {
namespace {

std::optional<TrackingBound> pd_bound(double kp, double kd) {
  const double discriminant = kd * kd - 4.0 * kp;
  if (std::abs(discriminant) <= 1e-12 * kd * kd) return std::nullopt;  // repeated eigenvalue
  Eigen::Matrix2d a;
  a << 0.0, 1.0, -kp, -kd;
  const Eigen::EigenSolver<Eigen::Matrix2d> eig(a);
  const Eigen::JacobiSVD<Eigen::Matrix2cd> svd(eig.eigenvectors());
  const auto& s = svd.singularValues();
  return TrackingBound{s(0) / s(1), -eig.eigenvalues().real().maxCoeff()};
}

}  // namespace

DoubleIntegrator::DoubleIntegrator(const DoubleIntegratorParams& params)
    : params_(params), bound_(pd_bound(params.kp, params.kd)) {}

State DoubleIntegrator::initial_state(const Vec2& p, double /*heading*/) const {
  State x(4);
  x << p, 0.0, 0.0;
  return x;
}

void DoubleIntegrator::derivative(const State& x, const Vec2& r, State& dx) const {
  dx.resize(4);
  dx.head<2>() = x.segment<2>(2);
  dx.tail<2>() = -params_.kp * (x.head<2>() - r) - params_.kd * x.segment<2>(2);
}

std::optional<double> DoubleIntegrator::heading(const State& x) const {
  const Vec2 v = x.segment<2>(2);
  if (v.squaredNorm() <= 1e-24) return std::nullopt;
  return std::atan2(v.y(), v.x());
}

std::unique_ptr<TrackingSystem> ModelTraits<DoubleIntegratorParams>::build(
    const DoubleIntegratorParams& params) {
  return std::make_unique<DoubleIntegrator>(params);
}

}  // namespace otaform::core
