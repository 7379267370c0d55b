#pragma once
/// The paper's sufficient conditions for the formation to be reached (docs/design.md §1 Theory),
/// evaluated on given constants or on a realised run. Pure: Eigen and the standard library.
///
///   Assumption 2:  tau_1(H_{k+L-1} ... H_k) <= 1 - mu            for every window start k
///   Theorem 1:     T_min > T* = -(1/lambda_min) ln( ((1+mu)^{1/L} - 1) / (2 C_max) )
///   Theorem 2:     sigma_i,k beta_i < b(sigma_min) = 1/2 ((1 + sigma_min^L mu)^{1/L} - 1)
///                  with s_i,k = (1 - sigma) p_i,k + sigma r_i,k+ and
///                  delta_i,k(sigma) = ||p_i,k+1 - s_i,k(sigma)|| / ||p_i,k - r_i,k+||
///                  the tight value of sigma*beta on a realised interval.
/// Every result is a sufficient condition: "certified" means it holds; failing it certifies
/// nothing either way.

#include <cstddef>
#include <optional>
#include <vector>

#include "core/tracking_system.h"
#include "core/types.h"

namespace otaform::core {

/// Theorem 1's T* for the worst agent constants (C_max >= 1, lambda_min > 0) and an Assumption 2
/// pair (L >= 1, 0 < mu <= 1). +inf when mu <= 0 or lambda_min <= 0 (nothing is certified).
double theorem1_period(double c_max, double lambda_min, int window, double mu);

/// Theorem 2's right-hand side b = 1/2 ((1 + sigma_min^L mu)^{1/L} - 1); 0 when mu <= 0.
double theorem2_bound(double sigma_min, int window, double mu);

/// delta(sigma) = ||p1 - ((1 - sigma) p0 + sigma r)|| / ||p0 - r||: how far the agent ended from
/// the point a fraction sigma along the segment p0 -> r, relative to the segment's length.
/// 0 when p0 == r == p1; +inf when p0 == r != p1.
double segment_deviation(const Vec2& p0, const Vec2& r, const Vec2& p1, double sigma);

/// argmin / min of segment_deviation over sigma in [sigma_min, 1]. ||a - sigma b|| (a = p1 - p0,
/// b = r - p0) is convex in sigma, so the minimiser is the projection a.b/||b||^2 clamped.
struct TightSegment {
  double sigma = 1.0;
  double delta = 0.0;
};
TightSegment tight_segment(const Vec2& p0, const Vec2& r, const Vec2& p1, double sigma_min);

/// Worst window over a realised sequence for one window length L.
struct MixingWindow {
  int window = 1;         ///< L
  double tau1_worst = 1;  ///< max_k tau_1(H_{k+L-1} ... H_k), k = 0..K-L
  double mu = 0;          ///< 1 - tau1_worst: the best mu Assumption 2 holds with for this L
  std::size_t worst_start = 0;
  /// tau_1 of the window from each start k = 0..K-L: window_tau1's values, kept as computed.
  std::vector<double> tau1;
};

/// Swarms up to which a window product is formed as a dense n x n matrix (32 MiB at 2048) and its
/// tau_1 computed pair by pair. Beyond, no n x n object is formed: see window_tau1.
constexpr int kDenseWindowAgents = 2048;
/// Swarms from which the dense window products of different starts are formed on every core.
constexpr int kParallelWindowAgents = 256;

/// tau_1 of the backward window product of length L starting at every k = 0..K-L (empty when
/// K < L). Sizes: h[k] is n x n row-stochastic. For n > kDenseWindowAgents and L >= 2 the product
/// is not formed: rows of it are, one at a time (O(d^L) each), until two rows with no column in
/// common certify tau_1 = 1; when none is found within a work budget the value is NaN (not
/// computed). docs/theory.md, "Large swarms".
std::vector<double> window_tau1(const std::vector<SparseMatrix>& h, int window);
std::vector<double> window_tau1(const std::vector<Matrix>& h, int window);

/// What window_tau1 does for a large swarm's window (k, L), at any n: 1 when two nonzero rows of
/// H_{k+L-1} ... H_k share no column (tau_1 = 1 exactly for row-stochastic factors), found from
/// the rows one at a time; NaN when no such pair is found within `work` entries touched (every
/// pair is tried when the budget allows: then NaN means tau_1 < 1).
double unformed_window_tau1(const std::vector<SparseMatrix>& h, std::size_t k, std::size_t length,
                            long long work = 20'000'000);

/// The mixing curve for L = 1..max_window (lengths longer than the run are left out, and for
/// n > kDenseWindowAgents the lengths from the first one with a start not computed on).
std::vector<MixingWindow> mixing_curve(const std::vector<SparseMatrix>& h, int max_window);
std::vector<MixingWindow> mixing_curve(const std::vector<Matrix>& h, int max_window);

/// Theorem 1 on a run: the Assumption 2 pair of the curve with the smallest T* (the weakest
/// requirement on the period).
struct Theorem1Result {
  int window = 0;
  double mu = 0.0;
  double c_max = 1.0;
  double lambda_min = 0.0;
  double t_star = 0.0;  ///< +inf when no window mixes
  double t_min = 0.0;
  bool certified = false;  ///< t_min > t_star
};
/// `agents` holds each agent's (C_i, lambda_i); throws std::invalid_argument when empty.
Theorem1Result theorem1(const std::vector<TrackingBound>& agents,
                        const std::vector<MixingWindow>& curve, double t_min);

/// A realised run as Theorem 2 sees it: positions p_i,k for k = 0..K and the references
/// r_i,k+ set at t_k for k = 0..K-1 (positions[k][i], references[k][i]).
struct RealisedRun {
  std::vector<std::vector<Vec2>> positions;
  std::vector<std::vector<Vec2>> references;
};

/// Theorem 2 a posteriori, with (L, mu) from the curve and sigma_min in (0, 1] both chosen for the
/// most slack: the largest worst-round margin b(sigma_min) - max_i,k delta*_i,k(sigma_min), where
/// delta*_i,k(sigma_min) = min over sigma in [sigma_min, 1] of delta_i,k(sigma). sigma_min is
/// searched on a grid of `sigma_grid` points (1/sigma_grid .. 1).
struct Theorem2Result {
  int window = 0;
  double mu = 0.0;
  double sigma_min = 1.0;
  double bound = 0.0;               ///< b(sigma_min)
  std::vector<double> worst_delta;  ///< per round k: max_i delta*_i,k
  std::vector<int> worst_agent;     ///< per round k: the agent attaining it
  std::vector<double> margin;       ///< per round k: bound - worst_delta[k]
  std::vector<double> agent_worst;  ///< per agent: max_k delta*_i,k
  double min_margin = 0.0;          ///< min_k margin[k] (-inf if some delta is not finite)
  int rounds_holding = 0;           ///< rounds with margin > 0
  bool certified = false;           ///< every round's margin > 0
};
Theorem2Result theorem2(const RealisedRun& run, const std::vector<MixingWindow>& curve,
                        int sigma_grid = 1000);

}  // namespace otaform::core
