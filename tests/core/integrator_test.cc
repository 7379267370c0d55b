#include "core/integrator.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <unsupported/Eigen/MatrixFunctions>

namespace otaform::core {
namespace {

using Matrix4 = Eigen::Matrix4d;
using Vector4 = Eigen::Vector4d;

/// x' = A (x - x_r), x_r = [r, 0, 0]: a damped oscillator in each axis with a weak coupling,
/// written here independently of core's models so RK4 is checked against exp(A t) alone.
/// Counts its derivative evaluations.
class DampedOscillator final : public TrackingSystem {
 public:
  DampedOscillator() {
    // State [px, py, vx, vy]; natural frequencies 2 and 3 rad/s, damping ratio 0.1, coupling 0.5.
    a_ << 0, 0, 1, 0,      //
        0, 0, 0, 1,        //
        -4, 0.5, -0.4, 0,  //
        -0.5, -9, 0, -0.6;
  }
  const Matrix4& a() const { return a_; }
  int evaluations() const { return evaluations_; }
  static Vector4 rest_at(const Vec2& r) { return Vector4(r.x(), r.y(), 0.0, 0.0); }

  std::string_view name() const override { return "damped_oscillator"; }
  int state_dim() const override { return 4; }
  State initial_state(const Vec2& p, double /*heading*/) const override {
    State x(4);
    x << p, 0.0, 0.0;
    return x;
  }
  void derivative(const State& x, const Vec2& r, State& dx) const override {
    ++evaluations_;
    const Vector4 e = x - rest_at(r);
    dx = a_ * e;
  }
  Vec2 position(const State& x) const override { return x.head<2>(); }
  std::optional<double> heading(const State& /*x*/) const override { return std::nullopt; }
  std::optional<TrackingBound> bound() const override { return std::nullopt; }

 private:
  Matrix4 a_;
  mutable int evaluations_ = 0;
};

/// x' = [1, 0]: the first component is a clock, so x(t1) - x(t0) is the time actually integrated.
class Clock final : public TrackingSystem {
 public:
  std::string_view name() const override { return "clock"; }
  int state_dim() const override { return 2; }
  State initial_state(const Vec2& p, double /*heading*/) const override { return State(p); }
  void derivative(const State& /*x*/, const Vec2& /*r*/, State& dx) const override {
    dx.resize(2);
    dx << 1.0, 0.0;
  }
  Vec2 position(const State& x) const override { return x.head<2>(); }
  std::optional<double> heading(const State& /*x*/) const override { return std::nullopt; }
  std::optional<TrackingBound> bound() const override { return std::nullopt; }
};

State initial(const Vector4& v) { return State(v); }

const Vec2 kOscillatorReference(0.7, -1.2);
const Vector4 kStart(2.0, 1.0, -0.5, 0.3);

/// exp(A (t1 - t0)) applied to the error from rest at r: the exact flow of DampedOscillator.
Vector4 exact_flow(const DampedOscillator& sys, const Vector4& x0, double span) {
  const Matrix4 at = sys.a() * span;
  const Matrix4 phi = at.exp();
  return DampedOscillator::rest_at(kOscillatorReference) +
         phi * (x0 - DampedOscillator::rest_at(kOscillatorReference));
}

double global_error(IntegratorMethod method, double dt) {
  DampedOscillator sys;
  State x = initial(kStart);
  integrate(sys, kOscillatorReference, 0.0, 1.0, IntegratorSpec{method, dt}, x);
  return (Vector4(x) - exact_flow(sys, kStart, 1.0)).norm();
}

TEST(Integrator, Rk4MatchesMatrixExponentialOnLinearSystem) {
  DampedOscillator sys;
  State x = initial(kStart);

  integrate(sys, kOscillatorReference, 0.0, 2.0, IntegratorSpec{IntegratorMethod::kRk4, 1e-3}, x);

  const Vector4 expected = exact_flow(sys, kStart, 2.0);
  EXPECT_LT((Vector4(x) - expected).norm(), 1e-10 * kStart.norm());
}

TEST(Integrator, Rk4StepIsFourthOrderTaylorPolynomialOfExpAh) {
  DampedOscillator sys;
  const double h = 0.1;
  State x = initial(kStart);

  integrate(sys, kOscillatorReference, 0.0, h, IntegratorSpec{IntegratorMethod::kRk4, h}, x);

  // Classical RK4 on a linear system is exactly sum_{m<=4} (hA)^m / m! applied to the error.
  const Matrix4 ha = h * sys.a();
  const Matrix4 taylor =
      Matrix4::Identity() + ha + ha * ha / 2.0 + ha * ha * ha / 6.0 + ha * ha * ha * ha / 24.0;
  const Vector4 rest = DampedOscillator::rest_at(kOscillatorReference);
  const Vector4 expected = rest + taylor * (kStart - rest);
  EXPECT_LT((Vector4(x) - expected).norm(), 1e-14 * kStart.norm());
  EXPECT_EQ(sys.evaluations(), 4);
}

TEST(Integrator, EulerStepIsFirstOrderTaylorPolynomialOfExpAh) {
  DampedOscillator sys;
  const double h = 0.1;
  State x = initial(kStart);

  integrate(sys, kOscillatorReference, 0.0, h, IntegratorSpec{IntegratorMethod::kEuler, h}, x);

  const Vector4 rest = DampedOscillator::rest_at(kOscillatorReference);
  const Vector4 expected = kStart + h * sys.a() * (kStart - rest);
  EXPECT_LT((Vector4(x) - expected).norm(), 1e-15 * kStart.norm());
  EXPECT_EQ(sys.evaluations(), 1);
}

TEST(Integrator, Rk4ErrorDropsSixteenfoldWhenDtHalves) {
  const double coarse = global_error(IntegratorMethod::kRk4, 0.1);
  const double medium = global_error(IntegratorMethod::kRk4, 0.05);
  const double fine = global_error(IntegratorMethod::kRk4, 0.025);

  // Order 4: error ~ c h^4, so each halving divides it by 2^4 = 16 up to higher-order terms.
  EXPECT_NEAR(coarse / medium, 16.0, 2.5);
  EXPECT_NEAR(medium / fine, 16.0, 1.5);
}

TEST(Integrator, EulerErrorHalvesWhenDtHalves) {
  const double coarse = global_error(IntegratorMethod::kEuler, 0.004);
  const double medium = global_error(IntegratorMethod::kEuler, 0.002);
  const double fine = global_error(IntegratorMethod::kEuler, 0.001);

  EXPECT_NEAR(coarse / medium, 2.0, 0.1);
  EXPECT_NEAR(medium / fine, 2.0, 0.05);
}

TEST(Integrator, StepCountGivesPaperRoundHundredSteps) {
  EXPECT_EQ(step_count(0.0, 0.1, 1e-3), 100);
  // Every interval of the paper's schedule t_k = k T, whatever rounding T / dt suffers.
  for (int k = 0; k < 300; ++k) {
    EXPECT_EQ(step_count(k * 0.1, (k + 1) * 0.1, 1e-3), 100) << "interval " << k;
  }
  EXPECT_EQ(step_count(0.0, 1.0, 1e-3), 1000);
}

TEST(Integrator, StepCountRoundsOddSpansUpToStepsOfAtMostDt) {
  struct Case {
    double t0, t1, dt;
    int steps;
  };
  const Case cases[] = {
      {0.0, 0.1005, 1e-3, 101}, {0.0, 0.0999, 1e-3, 100}, {0.0, 1e-4, 1e-3, 1},
      {0.3, 1.0, 0.25, 3},      {2.0, 2.5, 0.5, 1},       {0.0, 0.7, 0.3, 3},
  };
  for (const Case& c : cases) {
    const int steps = step_count(c.t0, c.t1, c.dt);

    EXPECT_EQ(steps, c.steps) << "(" << c.t0 << ", " << c.t1 << "], dt " << c.dt;
    const double span = c.t1 - c.t0;
    EXPECT_LE(span / steps, c.dt * (1.0 + 1e-9));
    if (steps > 1) {
      EXPECT_GT(span / (steps - 1), c.dt);  // and no fewer steps would do
    }
  }
}

TEST(Integrator, IntegrationLandsExactlyOnT1ForOddSpans) {
  const double spans[][2] = {{0.0, 0.1005}, {0.3, 1.0}, {12.34, 12.4}, {0.0, 1e-4}};
  for (IntegratorMethod method : {IntegratorMethod::kRk4, IntegratorMethod::kEuler}) {
    for (const auto& span : spans) {
      Clock clock;
      State x = clock.initial_state(Vec2(span[0], 0.0), 0.0);

      integrate(clock, Vec2::Zero(), span[0], span[1], IntegratorSpec{method, 1e-3}, x);

      // A whole number of dt-steps would overshoot (e.g. 101 ms for a 100.5 ms span).
      EXPECT_NEAR(x(0), span[1], 1e-13) << "(" << span[0] << ", " << span[1] << "]";
    }
  }
}

TEST(Integrator, EvaluatesFourDerivativesPerRk4StepAndOnePerEulerStep) {
  DampedOscillator rk4;
  DampedOscillator euler;
  State x = initial(kStart);
  State y = initial(kStart);

  integrate(rk4, kOscillatorReference, 0.0, 0.1, IntegratorSpec{IntegratorMethod::kRk4, 1e-3}, x);
  integrate(euler, kOscillatorReference, 0.0, 0.1, IntegratorSpec{IntegratorMethod::kEuler, 1e-3},
            y);

  EXPECT_EQ(rk4.evaluations(), 400);
  EXPECT_EQ(euler.evaluations(), 100);
}

TEST(Integrator, ZeroLengthIntervalIsANoOp) {
  DampedOscillator sys;
  State x = initial(kStart);

  integrate(sys, kOscillatorReference, 1.5, 1.5, IntegratorSpec{}, x);

  EXPECT_EQ(step_count(1.5, 1.5, 1e-3), 0);
  EXPECT_EQ(sys.evaluations(), 0);
  for (int s = 0; s < 4; ++s) EXPECT_EQ(x(s), kStart(s));
}

TEST(Integrator, ReversedIntervalIsANoOp) {
  DampedOscillator sys;
  State x = initial(kStart);

  integrate(sys, kOscillatorReference, 2.0, 1.0, IntegratorSpec{}, x);

  EXPECT_EQ(step_count(2.0, 1.0, 1e-3), 0);
  EXPECT_EQ(sys.evaluations(), 0);
  for (int s = 0; s < 4; ++s) EXPECT_EQ(x(s), kStart(s));
}

}  // namespace
}  // namespace otaform::core
