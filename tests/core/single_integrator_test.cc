#include "core/single_integrator.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/integrator.h"
#include "tracking_bound_check.h"

namespace otaform::core {
namespace {

TEST(SingleIntegrator, BoundIsUnitConstantAndGainAsRate) {
  const SingleIntegrator system(SingleIntegratorParams{2.5});

  const auto bound = system.bound();

  ASSERT_TRUE(bound.has_value());
  EXPECT_EQ(bound->C, 1.0);
  EXPECT_EQ(bound->lambda, 2.5);
}

TEST(SingleIntegrator, DerivativeIsMinusGainTimesError) {
  const SingleIntegrator system(SingleIntegratorParams{3.0});
  const State x = system.initial_state(Vec2(1.0, -2.0), 0.7);
  State dx;

  system.derivative(x, Vec2(0.5, 1.0), dx);

  ASSERT_EQ(dx.size(), 2);
  EXPECT_DOUBLE_EQ(dx(0), -1.5);
  EXPECT_DOUBLE_EQ(dx(1), 9.0);
}

TEST(SingleIntegrator, StartsAtGivenPositionWithoutHeading) {
  const SingleIntegrator system(SingleIntegratorParams{});

  const State x = system.initial_state(Vec2(4.0, 5.0), 1.0);

  EXPECT_EQ(system.state_dim(), 2);
  EXPECT_EQ(system.position(x), Vec2(4.0, 5.0));
  EXPECT_FALSE(system.heading(x).has_value());
}

TEST(SingleIntegrator, TrajectoryMatchesClosedFormExponential) {
  const double k = 1.7;
  const SingleIntegrator system(SingleIntegratorParams{k});
  const Vec2 p0(3.0, -4.0);
  const Vec2 r(-1.0, 2.0);
  State x = system.initial_state(p0, 0.0);

  integrate(system, r, 0.0, 1.3, IntegratorSpec{}, x);

  const Vec2 expected = r + std::exp(-k * 1.3) * (p0 - r);
  EXPECT_LT((system.position(x) - expected).norm(), 1e-12);
}

TEST(SingleIntegrator, TracksReferenceWithinItsBound) {
  for (double k : {0.3, 1.0, 4.0}) {
    const SingleIntegrator system(SingleIntegratorParams{k});
    const Vec2 r(2.0, 1.0);

    const auto check = testing::check_tracking_bound(
        system, system.initial_state(Vec2(-3.0, 4.0), 0.0), r, *system.bound(), 2.0);

    EXPECT_LE(check.worst_excess, 1e-9) << "k = " << k;
    EXPECT_LT(check.final_distance, (Vec2(-3.0, 4.0) - r).norm()) << "k = " << k;
  }
}

}  // namespace
}  // namespace otaform::core
