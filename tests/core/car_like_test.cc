#include "core/car_like.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/integrator.h"
#include "core/random_stream.h"
#include "test_constants.h"
#include "tracking_bound_check.h"

namespace otaform::core {
namespace {

using testing::kPi;
using testing::kReference;
const CarLikeParams kCar{2.0, 0.5, 0.6};  // R_min = 0.5 / tan 0.6 = 0.731 m

/// States at distance d ~ log-uniform in [lo, hi] from kReference, bearing and heading uniform.
std::vector<State> random_states(std::uint64_t seed, int count, double lo, double hi) {
  RandomStream rng(seed, StreamPurpose::kTest);
  std::vector<State> states;
  for (int s = 0; s < count; ++s) {
    const double d = lo * std::pow(hi / lo, rng.uniform());
    const double bearing = rng.uniform(0.0, 2.0 * kPi);
    State x(3);
    x << kReference + d * Vec2(std::cos(bearing), std::sin(bearing)), rng.uniform(0.0, 2.0 * kPi);
    states.push_back(x);
  }
  return states;
}

TEST(CarLike, MinTurningRadiusIsWheelbaseOverTanSteeringLimit) {
  const CarLike car(kCar);

  EXPECT_DOUBLE_EQ(car.min_turning_radius(), 0.5 / std::tan(0.6));
  EXPECT_FALSE(car.bound().has_value());
  EXPECT_DOUBLE_EQ(car.pursuit_bound().C, kPi / 2.0);
  EXPECT_DOUBLE_EQ(car.pursuit_bound().lambda, 2.0);
}

TEST(CarLike, MovesAsAKinematicBicycle) {
  const CarLike car(kCar);
  for (const State& x : random_states(1, 50, 0.1, 10.0)) {
    State dx;
    car.derivative(x, kReference, dx);
    const double v = car.control(x, kReference)(0);

    EXPECT_NEAR(dx(0), v * std::cos(x(2)), 1e-12);
    EXPECT_NEAR(dx(1), v * std::sin(x(2)), 1e-12);
    EXPECT_NEAR(dx(2), v * std::tan(car.steering(x, kReference)) / kCar.wheelbase, 1e-9);
  }
}

TEST(CarLike, SteeringNeverExceedsItsLimitAndSpeedIsNeverNegative) {
  const CarLike car(kCar);
  for (State x : random_states(2, 30, 0.05, 10.0)) {
    for (int step = 0; step < 400; ++step) {
      ASSERT_LE(std::abs(car.steering(x, kReference)), kCar.max_steering * (1.0 + 1e-12));
      ASSERT_GE(car.control(x, kReference)(0), 0.0);
      integrate(car, kReference, 0.0, 0.01, IntegratorSpec{}, x);
    }
  }
}

TEST(CarLike, StopsAtTheReference) {
  const CarLike car(kCar);
  State dx;

  car.derivative(car.initial_state(kReference, 1.0), kReference, dx);

  EXPECT_EQ(dx, State::Zero(3));
}

TEST(CarLike, PursuitRegionIsInvariantAndTracksWithinItsClosedFormBound) {
  const CarLike car(kCar);
  int tested = 0;
  for (const State& x0 : random_states(3, 200, 0.2, 10.0)) {
    if (!car.in_pursuit_region(x0, kReference)) continue;
    ++tested;

    const auto check = testing::check_tracking_bound(car, x0, kReference, car.pursuit_bound(), 2.0);

    EXPECT_LE(check.worst_excess, 1e-6);
    State x = x0;
    integrate(car, kReference, 0.0, 1.0, IntegratorSpec{}, x);
    EXPECT_TRUE(car.in_pursuit_region(x, kReference));
  }
  EXPECT_GE(tested, 40);
}

TEST(CarLike, RemainingArcLengthDecaysExactlyAtGammaInThePursuitRegion) {
  const CarLike car(kCar);
  // Heading th = 0 at the origin, target at bearing 0.8 rad and distance 3: one feasible arc.
  const double phi = 0.8;
  const Vec2 r = 3.0 * Vec2(std::cos(phi), std::sin(phi));
  State x = car.initial_state(Vec2::Zero(), 0.0);
  ASSERT_TRUE(car.in_pursuit_region(x, r));
  const double s0 = 3.0 * phi / std::sin(phi);

  integrate(car, r, 0.0, 1.0, IntegratorSpec{IntegratorMethod::kRk4, 1e-4}, x);

  // Still on the same circle, so the remaining arc is v / gamma.
  EXPECT_NEAR(car.control(x, r)(0) / kCar.gamma, std::exp(-kCar.gamma) * s0, 1e-8 * s0);
}

/// The pairs docs/platforms.md states, measured from step responses with starting distances
/// d0 in [2 R_min, 13.7 R_min]; checked here on a fresh sample.
TEST(CarLike, StepResponsesStayWithinTheMeasuredBounds) {
  const CarLike car(kCar);
  const double r_min = car.min_turning_radius();
  const TrackingBound documented[] = {{2.5, 0.5 * kCar.gamma}, {4.5, kCar.gamma}};
  for (const State& x0 : random_states(4, 60, 2.0 * r_min, 13.7 * r_min)) {
    for (const TrackingBound& bound : documented) {
      const auto check = testing::check_tracking_bound(car, x0, kReference, bound, 6.0, 1e-2);

      EXPECT_LE(check.worst_excess, 0.0) << "C " << bound.C << ", lambda " << bound.lambda;
      EXPECT_LT(check.final_distance, 1e-3 * (x0.head<2>() - kReference).norm());
    }
  }
}

TEST(CarLike, ASmallSidewaysStepNeedsAnExcursionOfTheTurningRadius) {
  const CarLike car(kCar);
  const double d0 = 0.01 * car.min_turning_radius();
  State x = car.initial_state(kReference + Vec2(0.0, d0), 0.0);  // target beside the car
  double farthest = 0.0;
  for (int step = 0; step < 600; ++step) {
    integrate(car, kReference, 0.0, 0.01, IntegratorSpec{}, x);
    farthest = std::max(farthest, (x.head<2>() - kReference).norm());
  }

  // No uniform C: the excursion is about R_min, i.e. ~100 times the starting distance here.
  EXPECT_GT(farthest / d0, 50.0);
  EXPECT_LT((x.head<2>() - kReference).norm(), d0);
}

}  // namespace
}  // namespace otaform::core
