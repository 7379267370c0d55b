#include "core/double_integrator.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <unsupported/Eigen/MatrixFunctions>

#include "core/integrator.h"
#include "test_constants.h"
#include "tracking_bound_check.h"

namespace otaform::core {
namespace {

using testing::kPi;

/// M = [[0, 1], [-kp, -kd]]: the error e = (p - r, v) of each axis obeys e' = M e.
Eigen::Matrix2d axis_matrix(double kp, double kd) {
  Eigen::Matrix2d m;
  m << 0.0, 1.0, -kp, -kd;
  return m;
}

/// Full state error (p - r, v) of the state [px, py, vx, vy].
Eigen::Vector4d state_error(const State& x, const Vec2& r) {
  return Eigen::Vector4d(x(0) - r.x(), x(1) - r.y(), x(2), x(3));
}

const Vec2 kDoubleIntegratorReference(1.0, -2.0);

struct PdCase {
  double kp;
  double kd;
  double lambda;  ///< -max Re(eig M) by the quadratic formula
};

/// Overdamped: lambda = kd/2 - sqrt(kd^2/4 - kp); underdamped: lambda = kd/2.
const PdCase kCases[] = {
    {1.0, 3.0, 1.5 - std::sqrt(1.25)},
    {2.0, 5.0, 2.5 - std::sqrt(4.25)},
    {4.0, 1.0, 0.5},
    {9.0, 0.6, 0.3},
};

TEST(DoubleIntegrator, RateIsSlowestEigenvalueOfPdLoop) {
  for (const PdCase& c : kCases) {
    const DoubleIntegrator system(DoubleIntegratorParams{c.kp, c.kd});

    const auto bound = system.bound();

    ASSERT_TRUE(bound.has_value()) << "kp " << c.kp << ", kd " << c.kd;
    EXPECT_NEAR(bound->lambda, c.lambda, 1e-12) << "kp " << c.kp << ", kd " << c.kd;
    EXPECT_GE(bound->C, 1.0);
  }
}

TEST(DoubleIntegrator, ConstantDominatesMatrixExponentialNorm) {
  for (const PdCase& c : kCases) {
    const DoubleIntegrator system(DoubleIntegratorParams{c.kp, c.kd});
    const auto bound = system.bound();
    ASSERT_TRUE(bound.has_value());
    const Eigen::Matrix2d m = axis_matrix(c.kp, c.kd);
    double worst = 0.0;
    for (int k = 0; k <= 2000; ++k) {
      const double t = k * 5e-3;
      const Eigen::Matrix2d mt = m * t;
      const Eigen::Matrix2d phi = mt.exp();

      // sup_t ||exp(M t)||_2 e^{lambda t} must not exceed C.
      const double norm = Eigen::JacobiSVD<Eigen::Matrix2d>(phi).singularValues()(0);
      worst = std::max(worst, norm * std::exp(bound->lambda * t));
    }
    EXPECT_LE(worst, bound->C * (1.0 + 1e-9)) << "kp " << c.kp << ", kd " << c.kd;
  }
}

TEST(DoubleIntegrator, NoClosedFormBoundWhenCriticallyDamped) {
  for (double kp : {1.0, 2.25, 16.0}) {
    const DoubleIntegrator system(DoubleIntegratorParams{kp, 2.0 * std::sqrt(kp)});

    EXPECT_FALSE(system.bound().has_value()) << "kp " << kp;
  }
}

TEST(DoubleIntegrator, DerivativeIsPdLaw) {
  const DoubleIntegrator system(DoubleIntegratorParams{2.0, 3.0});
  State x(4);
  x << 2.0, 0.0, 0.5, -1.0;
  State dx;

  system.derivative(x, kDoubleIntegratorReference, dx);

  ASSERT_EQ(dx.size(), 4);
  EXPECT_DOUBLE_EQ(dx(0), 0.5);
  EXPECT_DOUBLE_EQ(dx(1), -1.0);
  EXPECT_DOUBLE_EQ(dx(2), -2.0 * 1.0 - 3.0 * 0.5);
  EXPECT_DOUBLE_EQ(dx(3), -2.0 * 2.0 - 3.0 * -1.0);
}

TEST(DoubleIntegrator, TrajectoryMatchesMatrixExponential) {
  const double kp = 4.0;
  const double kd = 1.0;
  const DoubleIntegrator system(DoubleIntegratorParams{kp, kd});
  State x(4);
  x << 3.0, 1.0, -1.0, 2.0;
  const Eigen::Vector4d e0 = state_error(x, kDoubleIntegratorReference);

  integrate(system, kDoubleIntegratorReference, 0.0, 2.0, IntegratorSpec{}, x);

  const Eigen::Matrix2d mt = axis_matrix(kp, kd) * 2.0;
  const Eigen::Matrix2d phi = mt.exp();
  const Eigen::Vector2d ex = phi * Eigen::Vector2d(e0(0), e0(2));
  const Eigen::Vector2d ey = phi * Eigen::Vector2d(e0(1), e0(3));
  const Eigen::Vector4d expected(ex(0), ey(0), ex(1), ey(1));
  EXPECT_LT((state_error(x, kDoubleIntegratorReference) - expected).norm(), 1e-10 * e0.norm());
}

TEST(DoubleIntegrator, TracksReferenceFromRestWithinBound) {
  for (const PdCase& c : kCases) {
    const DoubleIntegrator system(DoubleIntegratorParams{c.kp, c.kd});
    const State x0 = system.initial_state(Vec2(-3.0, 4.0), 0.0);

    const auto check =
        testing::check_tracking_bound(system, x0, kDoubleIntegratorReference, *system.bound(), 4.0);

    EXPECT_LE(check.worst_excess, 1e-9) << "kp " << c.kp << ", kd " << c.kd;
    EXPECT_LT(check.final_distance, (Vec2(-3.0, 4.0) - kDoubleIntegratorReference).norm());
  }
}

TEST(DoubleIntegrator, StateErrorWithInitialVelocityStaysWithinBound) {
  for (const PdCase& c : kCases) {
    const DoubleIntegrator system(DoubleIntegratorParams{c.kp, c.kd});
    const auto bound = system.bound();
    ASSERT_TRUE(bound.has_value());
    State x(4);
    x << 2.0, -1.0, 3.0, 1.5;
    const double e0 = state_error(x, kDoubleIntegratorReference).norm();
    double worst_excess = 0.0;
    for (int k = 1; k <= 3000; ++k) {
      integrate(system, kDoubleIntegratorReference, (k - 1) * 1e-3, k * 1e-3, IntegratorSpec{}, x);

      const double allowed = bound->C * std::exp(-bound->lambda * k * 1e-3) * e0;
      worst_excess = std::max(worst_excess,
                              (state_error(x, kDoubleIntegratorReference).norm() - allowed) / e0);
    }
    EXPECT_LE(worst_excess, 1e-9) << "kp " << c.kp << ", kd " << c.kd;
  }
}

TEST(DoubleIntegrator, HeadingFollowsVelocityAndIsUndefinedAtRest) {
  const DoubleIntegrator system(DoubleIntegratorParams{});
  State moving(4);
  moving << 0.0, 0.0, 0.0, 2.0;

  const State rest = system.initial_state(Vec2(1.0, 1.0), 0.3);

  EXPECT_FALSE(system.heading(rest).has_value());
  ASSERT_TRUE(system.heading(moving).has_value());
  EXPECT_NEAR(*system.heading(moving), kPi / 2.0, 1e-15);
  EXPECT_EQ(system.state_dim(), 4);
}

}  // namespace
}  // namespace otaform::core
