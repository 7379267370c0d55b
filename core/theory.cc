#include "core/theory.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/stochastic.h"

namespace otaform::core {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// One agent's interval, in the form tight_segment needs: a = p1 - p0, b = r - p0.
struct Interval {
  Vec2 a;
  Vec2 b;
  double b_norm;
  double projection;  ///< a.b / ||b||^2, the unconstrained minimiser
};

Interval make_interval(const Vec2& p0, const Vec2& r, const Vec2& p1) {
  Interval in{p1 - p0, r - p0, 0.0, 0.0};
  in.b_norm = in.b.norm();
  in.projection = in.b_norm > 0.0 ? in.a.dot(in.b) / (in.b_norm * in.b_norm) : 1.0;
  return in;
}

double interval_delta(const Interval& in, double sigma) {
  if (!(in.b_norm > 0.0)) {
    if (!in.a.allFinite() || !std::isfinite(in.b_norm)) return kInf;
    return in.a.isZero(0.0) ? 0.0 : kInf;
  }
  const double d = (in.a - sigma * in.b).norm() / in.b_norm;
  return std::isfinite(d) ? d : kInf;
}

double tight_delta(const Interval& in, double sigma_min) {
  return interval_delta(in, std::clamp(in.projection, sigma_min, 1.0));
}

}  // namespace

double theorem1_period(double c_max, double lambda_min, int window, double mu) {
  if (!(mu > 0.0) || !(lambda_min > 0.0) || window < 1) return kInf;
  const double rate = (std::pow(1.0 + mu, 1.0 / window) - 1.0) / (2.0 * c_max);
  return -std::log(rate) / lambda_min;
}

double theorem2_bound(double sigma_min, int window, double mu) {
  if (!(mu > 0.0) || window < 1) return 0.0;
  return 0.5 * (std::pow(1.0 + std::pow(sigma_min, window) * mu, 1.0 / window) - 1.0);
}

double segment_deviation(const Vec2& p0, const Vec2& r, const Vec2& p1, double sigma) {
  return interval_delta(make_interval(p0, r, p1), sigma);
}

TightSegment tight_segment(const Vec2& p0, const Vec2& r, const Vec2& p1, double sigma_min) {
  const Interval in = make_interval(p0, r, p1);
  const double sigma = std::clamp(in.projection, sigma_min, 1.0);
  return {sigma, interval_delta(in, sigma)};
}

std::vector<double> window_tau1(const std::vector<Matrix>& h, int window) {
  std::vector<double> out;
  if (window < 1 || h.size() < static_cast<std::size_t>(window)) return out;
  out.reserve(h.size() - static_cast<std::size_t>(window) + 1);
  for (std::size_t k = 0; k + static_cast<std::size_t>(window) <= h.size(); ++k) {
    out.push_back(tau1(window_product(h, k, static_cast<std::size_t>(window))));
  }
  return out;
}

std::vector<MixingWindow> mixing_curve(const std::vector<Matrix>& h, int max_window) {
  const int longest = std::min<int>(max_window, static_cast<int>(h.size()));
  std::vector<MixingWindow> curve(static_cast<std::size_t>(std::max(longest, 0)));
  for (int l = 1; l <= longest; ++l) curve[static_cast<std::size_t>(l - 1)].window = l;
  // products[k] = H_{k+L-1} ... H_k, extended by one factor per length: K * L_max products,
  // each a sparse H times a dense product (left_multiply, as window_product).
  std::vector<Matrix> products(h.begin(), h.end());
  std::vector<SparseRows> factors;
  if (longest > 1) {
    for (const Matrix& hk : h) factors.push_back(sparse_rows(hk));
  }
  for (int l = 1; l <= longest; ++l) {
    MixingWindow& w = curve[static_cast<std::size_t>(l - 1)];
    w.tau1_worst = 0.0;
    const std::size_t starts = h.size() - static_cast<std::size_t>(l) + 1;
    for (std::size_t k = 0; k < starts; ++k) {
      if (l > 1) {
        products[k] = left_multiply(factors[k + static_cast<std::size_t>(l) - 1], products[k]);
      }
      const double t = tau1(products[k]);
      if (!(t <= w.tau1_worst)) {  // NaN counts as the worst
        w.tau1_worst = std::isfinite(t) ? t : 1.0;
        w.worst_start = k;
      }
    }
    w.mu = std::max(0.0, 1.0 - w.tau1_worst);
  }
  return curve;
}

Theorem1Result theorem1(const std::vector<TrackingBound>& agents,
                        const std::vector<MixingWindow>& curve, double t_min) {
  if (agents.empty()) throw std::invalid_argument("theorem1: no agents");
  Theorem1Result r;
  r.t_min = t_min;
  r.c_max = agents.front().C;
  r.lambda_min = agents.front().lambda;
  for (const TrackingBound& a : agents) {
    r.c_max = std::max(r.c_max, a.C);
    r.lambda_min = std::min(r.lambda_min, a.lambda);
  }
  r.t_star = kInf;
  for (const MixingWindow& w : curve) {
    const double t = theorem1_period(r.c_max, r.lambda_min, w.window, w.mu);
    if (t < r.t_star || r.window == 0) {
      r.t_star = t;
      r.window = w.window;
      r.mu = w.mu;
    }
  }
  r.certified = t_min > r.t_star;
  return r;
}

Theorem2Result theorem2(const RealisedRun& run, const std::vector<MixingWindow>& curve,
                        int sigma_grid) {
  Theorem2Result r;
  const std::size_t rounds =
      std::min(run.references.size(), run.positions.empty() ? 0 : run.positions.size() - 1);
  const std::size_t n = rounds > 0 ? run.references[0].size() : 0;
  std::vector<Interval> intervals;
  intervals.reserve(rounds * n);
  for (std::size_t k = 0; k < rounds; ++k) {
    for (std::size_t i = 0; i < n; ++i) {
      intervals.push_back(
          make_interval(run.positions[k][i], run.references[k][i], run.positions[k + 1][i]));
    }
  }
  // Most slack: maximise b(s, L, mu_L) - max_i,k delta*_i,k(s) over the grid of s and the curve.
  double best = -kInf;
  r.sigma_min = 1.0;
  for (int g = 1; g <= std::max(sigma_grid, 1); ++g) {
    const double s = static_cast<double>(g) / std::max(sigma_grid, 1);
    double worst = 0.0;
    for (const Interval& in : intervals) worst = std::max(worst, tight_delta(in, s));
    for (const MixingWindow& w : curve) {
      const double slack = theorem2_bound(s, w.window, w.mu) - worst;
      if (slack > best || r.window == 0) {
        best = slack;
        r.sigma_min = s;
        r.window = w.window;
        r.mu = w.mu;
      }
    }
  }
  r.bound = theorem2_bound(r.sigma_min, r.window, r.mu);
  r.worst_delta.assign(rounds, 0.0);
  r.worst_agent.assign(rounds, 0);
  r.agent_worst.assign(n, 0.0);
  for (std::size_t k = 0; k < rounds; ++k) {
    for (std::size_t i = 0; i < n; ++i) {
      const double d = tight_delta(intervals[k * n + i], r.sigma_min);
      if (d > r.worst_delta[k]) {
        r.worst_delta[k] = d;
        r.worst_agent[k] = static_cast<int>(i);
      }
      r.agent_worst[i] = std::max(r.agent_worst[i], d);
    }
  }
  r.margin.resize(rounds);
  r.min_margin = rounds > 0 ? kInf : 0.0;
  for (std::size_t k = 0; k < rounds; ++k) {
    r.margin[k] = r.bound - r.worst_delta[k];
    r.min_margin = std::min(r.min_margin, r.margin[k]);
    if (r.margin[k] > 0.0) ++r.rounds_holding;
  }
  r.certified = rounds > 0 && r.window > 0 && r.min_margin > 0.0;
  return r;
}

}  // namespace otaform::core
