#include "core/noise_floor.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "core/integrator.h"

namespace otaform::core {

PeriodResponse period_response(const TrackingSystem& system, double period, int directions,
                               double dt) {
  constexpr double kTwoPi = 6.283185307179586;
  const bool has_heading = system.heading(system.initial_state(Vec2(1, 0), 0.0)).has_value();
  const int headings = has_heading ? directions : 1;
  const IntegratorSpec rk4{IntegratorMethod::kRk4, dt};
  PeriodResponse response;
  int count = 0;
  for (int d = 0; d < directions; ++d) {
    const Vec2 start(std::cos(kTwoPi * d / directions), std::sin(kTwoPi * d / directions));
    for (int h = 0; h < headings; ++h) {
      State x = system.initial_state(start, kTwoPi * h / headings);
      integrate(system, Vec2::Zero(), 0.0, period, rk4, x);
      const Vec2 left = system.position(x);
      response.beta += left.dot(start);
      response.rho2 += left.squaredNorm();
      ++count;
    }
  }
  response.beta /= count;
  response.rho2 /= count;
  return response;
}

NoiseFloorPredictor::NoiseFloorPredictor(const std::vector<PeriodResponse>& agents,
                                         const std::vector<Vec2>& initial_shifted)
    : n_(static_cast<int>(agents.size())) {
  if (n_ > kMaxAgents || initial_shifted.size() != agents.size()) {
    throw std::invalid_argument("NoiseFloorPredictor: " + std::to_string(n_) + " agents and " +
                                std::to_string(initial_shifted.size()) +
                                " initial positions, expected as many, at most " +
                                std::to_string(kMaxAgents));
  }
  keep_ = Matrix::Zero(n_, n_);
  spread_ = Eigen::VectorXd::Zero(n_);
  for (int i = 0; i < n_; ++i) {
    const PeriodResponse& a = agents[static_cast<std::size_t>(i)];
    keep_(i, i) = a.beta;
    spread_(i) = std::max(0.0, a.rho2 - a.beta * a.beta);
  }
  move_ = Matrix::Identity(n_, n_) - keep_;
  for (int c = 0; c < kDim; ++c) {
    Eigen::VectorXd x0(n_);
    for (int i = 0; i < n_; ++i) x0(i) = initial_shifted[static_cast<std::size_t>(i)](c);
    sigma_[c] = x0 * x0.transpose();
  }
}

void NoiseFloorPredictor::add_round(const SparseMatrix& sparse_weights,
                                    const std::vector<Vec2>& zeta_variance) {
  const Matrix weights(sparse_weights);  // n <= kMaxAgents: the recursion is dense anyway
  const Matrix m = keep_ + move_ * weights;
  const Matrix lag = Matrix::Identity(n_, n_) - weights;
  const bool spread = (spread_.array() > 0.0).any();  // linear agents: no response spread
  double mse = 0.0;
  for (int c = 0; c < kDim; ++c) {
    // diag((I - H) Sigma (I - H)^T): the agents' offsets from their references.
    const Eigen::VectorXd offset =
        spread ? Eigen::VectorXd((lag * sigma_[c]).cwiseProduct(lag).rowwise().sum())
               : Eigen::VectorXd::Zero(n_);
    Matrix next = m * sigma_[c] * m.transpose();
    for (int i = 0; i < n_; ++i) {
      const double q = zeta_variance.empty() ? 0.0 : zeta_variance[static_cast<std::size_t>(i)](c);
      const double g = move_(i, i);
      next(i, i) += g * g * q + spread_(i) * (offset(i) + q);
    }
    sigma_[c] = std::move(next);
    // tr(Pi Sigma Pi) = tr(Sigma) - 1^T Sigma 1 / n.
    mse += (sigma_[c].trace() - sigma_[c].sum() / n_) / n_;
  }
  mse_.push_back(mse);
}

}  // namespace otaform::core
