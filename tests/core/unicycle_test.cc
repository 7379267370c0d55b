#include "core/unicycle.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/integrator.h"
#include "core/random_stream.h"
#include "test_constants.h"
#include "tracking_bound_check.h"

namespace otaform::core {
namespace {

using testing::kPi;

Vec2 heading_vector(const State& x) { return Vec2(std::cos(x(2)), std::sin(x(2))); }
Vec2 quarter_turn(const Vec2& a) { return Vec2(-a.y(), a.x()); }  // J a, J = [[0,-1],[1,0]]

/// q' for a unicycle state moving with x' = dx, from q = p + kappa ||p - r|| e(th) by the chain
/// rule: q' = p' + kappa (d.p'/||d||) e + kappa ||d|| th' J e, with d = p - r.
Vec2 headway_velocity(const State& x, const State& dx, const Vec2& r, double kappa) {
  const Vec2 d = x.head<2>() - r;
  const Vec2 e = heading_vector(x);
  const Vec2 p_dot = dx.head<2>();
  return p_dot + kappa * (d.dot(p_dot) / d.norm()) * e + kappa * d.norm() * dx(2) * quarter_turn(e);
}

/// Random states around a reference: positions in [-5, 5]^2, headings in [0, 2 pi).
std::vector<State> random_states(const Unicycle& system, std::uint64_t seed, int count) {
  RandomStream rng(seed, StreamPurpose::kTest);
  std::vector<State> states;
  for (int s = 0; s < count; ++s) {
    const Vec2 p(rng.uniform(-5.0, 5.0), rng.uniform(-5.0, 5.0));
    states.push_back(system.initial_state(p, rng.uniform(0.0, 2.0 * kPi)));
  }
  return states;
}

using testing::kReference;

TEST(Unicycle, BoundIsPaperConstants) {
  const Unicycle system(UnicycleParams{{3.0, 1.0, 0.6}});

  const auto bound = system.bound();

  ASSERT_TRUE(bound.has_value());
  EXPECT_DOUBLE_EQ(bound->C, 1.6 / 0.4);
  EXPECT_DOUBLE_EQ(bound->lambda, 3.0);
}

TEST(Unicycle, HeadwayPointLiesKappaDistanceAheadAlongHeading) {
  const Unicycle system(UnicycleParams{{1.0, 0.0, 0.5}});
  // p - r = (3, 4), ||p - r|| = 5, heading pi/2: q = p + 2.5 (0, 1).
  const State x = system.initial_state(Vec2(3.5, 3.0), kPi / 2.0);

  const Vec2 q = system.headway_point(x, kReference);

  EXPECT_NEAR(q.x(), 3.5, 1e-15);
  EXPECT_NEAR(q.y(), 5.5, 1e-15);
}

TEST(Unicycle, HeadwayFieldIsContractionPlusRotation) {
  const Unicycle system(UnicycleParams{{2.0, 3.0, 0.9}});

  const Vec2 f = system.headway_field(Vec2(1.0, 2.0));

  // -2 (1, 2) + 3 J (1, 2) = (-2, -4) + 3 (-2, 1).
  EXPECT_DOUBLE_EQ(f.x(), -8.0);
  EXPECT_DOUBLE_EQ(f.y(), -1.0);
}

TEST(Unicycle, HeadwayPointMovesWithFieldOfItsError) {
  for (double kappa : {0.2, 0.5, 0.9}) {
    for (double mu : {0.0, 1.3, kPi / (2.0 * 0.1)}) {
      const Unicycle system(UnicycleParams{{2.2, mu, kappa}});
      for (const State& x : random_states(system, 11, 50)) {
        State dx;
        system.derivative(x, kReference, dx);

        const Vec2 q_dot = headway_velocity(x, dx, kReference, kappa);
        const Vec2 f = system.headway_field(system.headway_point(x, kReference) - kReference);

        EXPECT_LT((q_dot - f).norm(), 1e-12 * f.norm()) << "kappa " << kappa << ", mu " << mu;
      }
    }
  }
}

TEST(Unicycle, HeadwayPointVelocityAlongFlowMatchesField) {
  const double kappa = 0.9;
  const Unicycle system(UnicycleParams{{1.5, kPi / (2.0 * 0.1), kappa}});
  const double h = 1e-4;
  const IntegratorSpec fine{IntegratorMethod::kRk4, 1e-6};
  for (const State& start : random_states(system, 12, 10)) {
    State before = start;
    integrate(system, kReference, 0.0, 0.2, IntegratorSpec{}, before);  // somewhere on the flow
    State at = before;
    integrate(system, kReference, 0.0, h, fine, at);
    State after = at;
    integrate(system, kReference, 0.0, h, fine, after);

    // Central difference of q(t) along the integrated trajectory.
    const Vec2 q_dot =
        (system.headway_point(after, kReference) - system.headway_point(before, kReference)) /
        (2.0 * h);
    const Vec2 f = system.headway_field(system.headway_point(at, kReference) - kReference);

    EXPECT_LT((q_dot - f).norm(), 1e-5 * f.norm());
  }
}

TEST(Unicycle, PaperPrintedOmegaWouldNotGiveHeadwayDynamics) {
  const double kappa = 0.7;
  const Unicycle system(UnicycleParams{{2.0, 1.0, kappa}});
  int clearly_wrong = 0;
  const auto states = random_states(system, 13, 50);
  for (const State& x : states) {
    const Vec2 e = heading_vector(x);
    const double eps = kappa * (x.head<2>() - kReference).norm();
    const Vec2 f = system.headway_field(system.headway_point(x, kReference) - kReference);
    State dx;
    system.derivative(x, kReference, dx);
    State printed = dx;
    printed(2) = e.dot(f) / eps;  // the paper's typo: omega = e.F / eps

    const Vec2 q_dot = headway_velocity(x, printed, kReference, kappa);

    // The printed omega gives q' = (e.F) e + (e.F) J e, which differs from F unless e.F = (Je).F.
    const Vec2 predicted = e.dot(f) * e + e.dot(f) * quarter_turn(e);
    EXPECT_LT((q_dot - predicted).norm(), 1e-12 * f.norm());
    if ((q_dot - f).norm() > 0.1 * f.norm()) ++clearly_wrong;
    EXPECT_NE(system.control(x, kReference)(1), printed(2));
  }
  EXPECT_GE(clearly_wrong, 45);
}

TEST(Unicycle, InputsVanishAtReference) {
  const Unicycle system(UnicycleParams{{2.0, 5.0, 0.9}});
  const State x = system.initial_state(kReference, 1.0);
  State dx;

  const Vec2 u = system.control(x, kReference);
  system.derivative(x, kReference, dx);

  EXPECT_EQ(u, Vec2::Zero());
  EXPECT_EQ(dx(0), 0.0);
  EXPECT_EQ(dx(1), 0.0);
  EXPECT_EQ(dx(2), 0.0);
}

TEST(Unicycle, HeadingIsThirdStateComponent) {
  const Unicycle system(UnicycleParams{});

  const State x = system.initial_state(Vec2(1.0, 2.0), 0.25);

  EXPECT_EQ(system.state_dim(), 3);
  EXPECT_EQ(system.position(x), Vec2(1.0, 2.0));
  ASSERT_TRUE(system.heading(x).has_value());
  EXPECT_EQ(*system.heading(x), 0.25);
}

struct TrackingCase {
  double kappa;
  double mu;
};

class UnicycleTracking : public ::testing::TestWithParam<TrackingCase> {};

TEST_P(UnicycleTracking, StaysWithinExponentialBound) {
  const double gamma = -10.0 * std::log(0.8);  // the paper's gamma_i = -10 ln a_i
  const Unicycle system(UnicycleParams{{gamma, GetParam().mu, GetParam().kappa}});
  const auto bound = system.bound();
  ASSERT_TRUE(bound.has_value());
  for (const State& x0 : random_states(system, 21, 6)) {
    const auto check = testing::check_tracking_bound(system, x0, kReference, *bound, 2.0);

    EXPECT_LE(check.worst_excess, 1e-9);
    EXPECT_LT(check.final_distance, (x0.head<2>() - kReference).norm());
  }
}

TEST_P(UnicycleTracking, HeadwayErrorDecaysExactlyAtGamma) {
  const double gamma = 2.5;
  const Unicycle system(UnicycleParams{{gamma, GetParam().mu, GetParam().kappa}});
  for (const State& x0 : random_states(system, 22, 6)) {
    State x = x0;
    const double z0 = (system.headway_point(x0, kReference) - kReference).norm();

    integrate(system, kReference, 0.0, 1.0, IntegratorSpec{IntegratorMethod::kRk4, 1e-4}, x);

    // ||z(t)|| = e^{-gamma t} ||z(0)||: the rotation mu J z does not change the norm.
    const double z1 = (system.headway_point(x, kReference) - kReference).norm();
    EXPECT_NEAR(z1, std::exp(-gamma) * z0, 1e-7 * z0);
  }
}

INSTANTIATE_TEST_SUITE_P(KappaAndMu, UnicycleTracking,
                         ::testing::Values(TrackingCase{0.3, 0.0}, TrackingCase{0.6, 0.0},
                                           TrackingCase{0.9, 0.0}, TrackingCase{0.5, 2.0},
                                           TrackingCase{0.3, kPi / (2.0 * 0.1)},
                                           TrackingCase{0.9, kPi / (2.0 * 0.1)},
                                           TrackingCase{0.9, kPi / (2.0 * 1.0)}));

}  // namespace
}  // namespace otaform::core
