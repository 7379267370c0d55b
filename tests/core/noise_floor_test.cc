#include "core/noise_floor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "core/random_stream.h"
#include "core/single_integrator.h"
#include "core/unicycle.h"

namespace otaform::core {
namespace {

TEST(PeriodResponse, ASingleIntegratorIsAFirstOrderLag) {
  SingleIntegratorParams params;
  params.k = 3.0;
  const SingleIntegrator system(params);
  const PeriodResponse r = period_response(system, 0.2);
  EXPECT_NEAR(r.beta, std::exp(-0.6), 1e-9);
  EXPECT_NEAR(r.rho2, std::exp(-1.2), 1e-9);
}

TEST(PeriodResponse, AUnicyclesResponseSpreadsBeyondALag) {
  const Unicycle system(UnicycleParams{{5.0, 0.0, 0.9}});
  const PeriodResponse r = period_response(system, 0.1);
  EXPECT_GT(r.beta, 0.0);
  EXPECT_LT(r.beta, 1.0);
  EXPECT_GT(r.rho2, r.beta * r.beta + 1e-3) << "its response depends on its heading";
}

TEST(NoiseFloorPredictor, WithPerfectTrackingAndFullMixingTheErrorIsTheNoisesSpread) {
  // beta = 0, H = 11^T / n: every round ends at the mean plus that round's noise, so the
  // predicted MSE is sum_c tr(Pi Q Pi) / n = 2 q (n - 1) / n, from the first round on.
  const int n = 4;
  const double q = 0.3;
  NoiseFloorPredictor predictor(std::vector<PeriodResponse>(n, {0.0, 0.0}),
                                std::vector<Vec2>(n, Vec2(1.0, -2.0)));
  const Matrix h = Matrix::Constant(n, n, 1.0 / n);
  for (int k = 0; k < 5; ++k) predictor.add_round(sparse_of(h), std::vector<Vec2>(n, Vec2(q, q)));
  for (const double mse : predictor.mse()) EXPECT_NEAR(mse, 2.0 * q * (n - 1) / n, 1e-12);
}

TEST(NoiseFloorPredictor, TheInitialDisagreementDecaysAsTheNoiseFreeRunWithoutNoise) {
  // Two agents that only hear themselves with beta = 0.5: nothing mixes, the disagreement of the
  // initial positions stays; with H mixing them it is gone after one round.
  const std::vector<PeriodResponse> half(2, {0.5, 0.25});
  const std::vector<Vec2> start = {Vec2(0, 0), Vec2(2, 0)};
  NoiseFloorPredictor alone(half, start), mixed(half, start);
  alone.add_round(sparse_of(Matrix::Identity(2, 2)), {});
  mixed.add_round(sparse_of(Matrix::Constant(2, 2, 0.5)), {});
  EXPECT_NEAR(alone.mse().back(), 1.0, 1e-12);   // (1/2)(1 + 1)
  EXPECT_NEAR(mixed.mse().back(), 0.25, 1e-12);  // positions halfway: +-0.5
}

TEST(NoiseFloorPredictor, AgreesWithAMonteCarloOfItsLinearModel) {
  // x_k+1 = M_k x_k + (I - B) e_k with random row-stochastic H_k and noise of the given variance.
  const int n = 5, rounds = 400, trials = 400;
  std::vector<PeriodResponse> agents;
  for (int i = 0; i < n; ++i) {
    const double b = 0.2 + 0.15 * i;
    agents.push_back({b, b * b});
  }
  RandomStream rng(1, StreamPurpose::kTest);
  std::vector<Matrix> h;
  std::vector<std::vector<Vec2>> q;
  for (int k = 0; k < rounds; ++k) {
    Matrix w = Matrix::Zero(n, n);
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) w(i, j) = (i == j || rng.uniform() < 0.4) ? rng.uniform() : 0.0;
      w.row(i) /= w.row(i).sum();
    }
    h.push_back(w);
    std::vector<Vec2> v;
    for (int i = 0; i < n; ++i) v.emplace_back(0.01 * (1 + i), 0.02);
    q.push_back(v);
  }
  NoiseFloorPredictor predictor(agents, std::vector<Vec2>(n, Vec2::Zero()));
  for (int k = 0; k < rounds; ++k) predictor.add_round(sparse_of(h[k]), q[k]);
  double empirical = 0.0;
  RandomStream noise(2, StreamPurpose::kTest);
  for (int t = 0; t < trials; ++t) {
    Eigen::MatrixXd x = Eigen::MatrixXd::Zero(n, 2);
    for (int k = 0; k < rounds; ++k) {
      Eigen::MatrixXd e(n, 2);
      for (int i = 0; i < n; ++i) {
        const auto [a, b] = noise.normal_pair();
        e(i, 0) = a * std::sqrt(q[k][i].x());
        e(i, 1) = b * std::sqrt(q[k][i].y());
      }
      Eigen::MatrixXd next = h[k] * x + e;
      for (int i = 0; i < n; ++i)
        next.row(i) = agents[i].beta * x.row(i) + (1 - agents[i].beta) * next.row(i);
      x = next;
    }
    const Eigen::RowVector2d mean = x.colwise().mean();
    empirical += (x.rowwise() - mean).squaredNorm() / n;
  }
  empirical /= trials;
  // The s.e. of a mean of 400 chi-square-like samples: ~5 %.
  EXPECT_NEAR(empirical / predictor.mse().back(), 1.0, 0.2);
}

TEST(NoiseFloorPredictor, RefusesMismatchedSizesAndTooManyAgents) {
  EXPECT_THROW(NoiseFloorPredictor(std::vector<PeriodResponse>(3), std::vector<Vec2>(2)),
               std::invalid_argument);
  const int big = NoiseFloorPredictor::kMaxAgents + 1;
  EXPECT_THROW(NoiseFloorPredictor(std::vector<PeriodResponse>(big), std::vector<Vec2>(big)),
               std::invalid_argument);
}

}  // namespace
}  // namespace otaform::core
