#include "core/differential_drive.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "core/integrator.h"
#include "core/random_stream.h"
#include "core/unicycle.h"
#include "test_constants.h"
#include "tracking_bound_check.h"

namespace otaform::core {
namespace {

using testing::kPi;
using testing::kReference;

DifferentialDriveParams params(double max_wheel_speed, double mu = 0.0, double kappa = 0.9) {
  DifferentialDriveParams p;
  p.law = HeadwayLaw{2.0, mu, kappa};
  p.wheel_radius = 0.1;
  p.axle_length = 0.5;
  p.max_wheel_speed = max_wheel_speed;
  return p;
}

/// Random states around kReference: positions in [-5, 5]^2, headings in [0, 2 pi).
std::vector<State> random_states(std::uint64_t seed, int count) {
  RandomStream rng(seed, StreamPurpose::kTest);
  std::vector<State> states;
  for (int s = 0; s < count; ++s) {
    State x(3);
    x << rng.uniform(-5.0, 5.0), rng.uniform(-5.0, 5.0), rng.uniform(0.0, 2.0 * kPi);
    states.push_back(x);
  }
  return states;
}

/// q' by the chain rule from x' (as in unicycle_test): q = p + kappa ||p - r|| e(th).
Vec2 headway_velocity(const State& x, const State& dx, const Vec2& r, double kappa) {
  const Vec2 d = x.head<2>() - r;
  const Vec2 e(std::cos(x(2)), std::sin(x(2)));
  const Vec2 je(-e.y(), e.x());
  return dx.head<2>() + kappa * (d.dot(dx.head<2>()) / d.norm()) * e +
         kappa * d.norm() * dx(2) * je;
}

TEST(DifferentialDrive, UnsaturatedItIsThePapersUnicycle) {
  const DifferentialDriveParams p = params(1e9, 1.3, 0.7);
  const DifferentialDrive drive(p);
  const Unicycle unicycle(UnicycleParams{p.law});
  for (const State& x : random_states(1, 50)) {
    State dx_drive;
    State dx_unicycle;
    drive.derivative(x, kReference, dx_drive);
    unicycle.derivative(x, kReference, dx_unicycle);

    ASSERT_EQ(drive.saturation_scale(x, kReference), 1.0);
    EXPECT_TRUE(dx_drive.isApprox(dx_unicycle, 1e-12));
  }
}

TEST(DifferentialDrive, HeadwayPointMovesWithFieldWhileUnsaturated) {
  const DifferentialDriveParams p = params(1e9, 2.0, 0.8);
  const DifferentialDrive drive(p);
  for (const State& x : random_states(2, 50)) {
    State dx;
    drive.derivative(x, kReference, dx);

    const Vec2 q_dot = headway_velocity(x, dx, kReference, p.law.kappa);
    const Vec2 f =
        headway_field(p.law, headway_point(p.law, x.head<2>(), x(2), kReference) - kReference);

    EXPECT_LT((q_dot - f).norm(), 1e-12 * f.norm());
  }
}

TEST(DifferentialDrive, SaturatedHeadwayPointMovesWithScaledField) {
  const DifferentialDriveParams p = params(3.0, 1.0, 0.9);
  const DifferentialDrive drive(p);
  int saturated = 0;
  for (const State& x : random_states(3, 50)) {
    State dx;
    drive.derivative(x, kReference, dx);
    const double s = drive.saturation_scale(x, kReference);
    saturated += s < 1.0;

    // q' is linear in (v, omega): scaling both wheels by s gives q' = s F(z).
    const Vec2 q_dot = headway_velocity(x, dx, kReference, p.law.kappa);
    const Vec2 f =
        headway_field(p.law, headway_point(p.law, x.head<2>(), x(2), kReference) - kReference);
    EXPECT_LT((q_dot - s * f).norm(), 1e-12 * f.norm());
  }
  EXPECT_GE(saturated, 45);
}

TEST(DifferentialDrive, WheelSpeedsNeverExceedTheLimitAndKeepTheirRatio) {
  const double w_max = 4.0;
  const DifferentialDriveParams p = params(w_max, 3.0);
  const DifferentialDrive drive(p);
  const DifferentialDrive unlimited(params(1e12, 3.0));
  for (State x : random_states(4, 20)) {
    for (int step = 0; step < 200; ++step) {
      const Vec2 w = drive.wheel_speeds(x, kReference);
      const Vec2 demanded = unlimited.wheel_speeds(x, kReference);

      ASSERT_LE(w.cwiseAbs().maxCoeff(), w_max * (1.0 + 1e-15));
      EXPECT_LT((w - drive.saturation_scale(x, kReference) * demanded).norm(),
                1e-12 * demanded.norm() + 1e-300);
      integrate(drive, kReference, 0.0, 0.01, IntegratorSpec{}, x);
    }
  }
}

TEST(DifferentialDrive, ControlMapsWheelSpeedsBackThroughRadiusAndAxle) {
  const DifferentialDriveParams p = params(5.0);
  const DifferentialDrive drive(p);
  const State x = random_states(5, 1).front();

  const Vec2 w = drive.wheel_speeds(x, kReference);
  const Vec2 u = drive.control(x, kReference);

  EXPECT_NEAR(u(0), p.wheel_radius * (w(0) + w(1)) / 2.0, 1e-12);
  EXPECT_NEAR(u(1), p.wheel_radius * (w(1) - w(0)) / p.axle_length, 1e-12);
}

TEST(DifferentialDrive, HasNoUniformBoundButTheUnicyclesPairWhenWheelsNeverSaturate) {
  const DifferentialDrive limited(params(20.0));
  const DifferentialDrive unlimited(params(1e12));

  const TrackingBound slow = limited.bound_within(10.0);
  const TrackingBound fast = unlimited.bound_within(10.0);

  EXPECT_FALSE(limited.bound().has_value());
  EXPECT_DOUBLE_EQ(fast.C, 1.9 / 0.1);
  EXPECT_DOUBLE_EQ(fast.lambda, 2.0);
  EXPECT_DOUBLE_EQ(slow.C, fast.C);
  EXPECT_LT(slow.lambda, 2.0);
  EXPECT_GT(slow.lambda, 0.0);
  EXPECT_THROW(limited.bound_within(-1.0), std::invalid_argument);
}

struct SaturationCase {
  double max_wheel_speed;
  double mu;
  double kappa;
};

class DifferentialDriveTracking : public ::testing::TestWithParam<SaturationCase> {};

TEST_P(DifferentialDriveTracking, StaysWithinProvenBoundForItsStartingDistance) {
  const DifferentialDrive drive(
      params(GetParam().max_wheel_speed, GetParam().mu, GetParam().kappa));
  for (const State& x0 : random_states(6, 6)) {
    const TrackingBound bound = drive.bound_within((x0.head<2>() - kReference).norm());

    const auto check = testing::check_tracking_bound(drive, x0, kReference, bound, 3.0);

    // Heavily saturated drives may still be farther than d0 after 3 s: C = 19 allows it.
    EXPECT_LE(check.worst_excess, 1e-9);
  }
}

TEST_P(DifferentialDriveTracking, HeadwayErrorNeverGrows) {
  const DifferentialDriveParams p =
      params(GetParam().max_wheel_speed, GetParam().mu, GetParam().kappa);
  const DifferentialDrive drive(p);
  for (State x : random_states(7, 4)) {
    double z = (headway_point(p.law, x.head<2>(), x(2), kReference) - kReference).norm();
    for (int step = 0; step < 300; ++step) {
      integrate(drive, kReference, 0.0, 0.01, IntegratorSpec{}, x);
      const double next = (headway_point(p.law, x.head<2>(), x(2), kReference) - kReference).norm();
      ASSERT_LE(next, z * (1.0 + 1e-9));
      z = next;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(WheelLimits, DifferentialDriveTracking,
                         ::testing::Values(SaturationCase{1e12, 0.0, 0.9},
                                           SaturationCase{20.0, 0.0, 0.9},
                                           SaturationCase{5.0, 0.0, 0.5},
                                           SaturationCase{5.0, 2.0, 0.9},
                                           SaturationCase{2.0, 15.7, 0.9}));

}  // namespace
}  // namespace otaform::core
