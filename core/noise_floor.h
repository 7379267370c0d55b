#pragma once
/// The formation error that receiver noise keeps up once the swarm has converged: the noise
/// propagated through the realised H_k and each agent's tracking (docs/channels.md "Radio").
///
/// Model. Near consensus every round adds to receiver i's zeta a small error e_i,k of variance
/// q_ic,k per component (core::RoundOutcome::zeta_noise_variance, first order in the noise), so
/// the shifted reference is r_k = H_k x_k + e_k. Agent i then tracks it for one period:
/// x_i,k+1 - r_i,k = A_i,k (x_i,k - r_i,k) with a random 2 x 2 response A (a unicycle's depends on
/// its heading) of mean beta_i I and mean square E|A v|^2 = rho_i^2 |v|^2 (period_response).
/// Per component, with B = diag(beta) and M_k = B + (I - B) H_k (row-stochastic):
///   x_k+1 = M_k x_k + (I - B) e_k + (A_k - B)(x_k - r_k),
///   Sigma_k+1 = M_k Sigma_k M_k^T + (I - B) Q_k (I - B) + D_k,
///   D_k = diag((rho_i^2 - beta_i^2) [((I - H_k) Sigma_k (I - H_k)^T)_ii + q_i,k])
/// (the responses independent of the noise, isotropic). Sigma is the second moment, started at
/// x_0 x_0^T: the noise-free transient is in it, exact for linear agents (rho2 = beta^2), so that
/// a run that has not quite converged is predicted as such; once it has, what is left is what
/// the noise sustains:
///   MSE_k = (1/n) sum_c tr(Pi Sigma_c,k Pi),  Pi = I - 1 1^T / n.
/// Dense n x n per round: meant for the swarms a sweep runs (refused above kMaxAgents).

#include <array>
#include <vector>

#include "core/tracking_system.h"
#include "core/types.h"

namespace otaform::core {

/// How a system's offset from a constant reference is left after one period T, from rest at
/// unit steps in `directions` directions (and as many initial headings, for models with one;
/// at steady state a new reference comes from the noise, in any direction of the agent's
/// heading), RK4 at dt:
///   beta = mean (p(T) - r).(p(0) - r)   (the part of the offset kept along it)
///   rho2 = mean |p(T) - r|^2            (its mean square; a first-order lag has rho2 = beta^2)
/// with |p(0) - r| = 1.
struct PeriodResponse {
  double beta = 0.0;
  double rho2 = 0.0;
};
PeriodResponse period_response(const TrackingSystem& system, double period, int directions = 8,
                               double dt = 1e-3);

class NoiseFloorPredictor {
 public:
  /// Largest swarm predicted (the recursion is O(n^3) a round).
  static constexpr int kMaxAgents = 400;

  /// One response and initial shifted position p~_i,0 per agent; throws std::invalid_argument
  /// for more than kMaxAgents or sizes that differ.
  NoiseFloorPredictor(const std::vector<PeriodResponse>& agents,
                      const std::vector<Vec2>& initial_shifted);

  /// Round k: its realised H_k (n x n) and the variance of each receiver's zeta (n entries;
  /// empty: no noise this round).
  void add_round(const SparseMatrix& weights, const std::vector<Vec2>& zeta_variance);

  /// Predicted MSE after each round added so far (the instant k + 1).
  const std::vector<double>& mse() const { return mse_; }

 private:
  int n_;
  Matrix keep_;                     ///< B = diag(beta)
  Matrix move_;                     ///< I - B
  Eigen::VectorXd spread_;          ///< rho_i^2 - beta_i^2
  std::array<Matrix, kDim> sigma_;  ///< per component, n x n
  std::vector<double> mse_;
};

}  // namespace otaform::core
