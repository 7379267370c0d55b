#include "core/theory.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <thread>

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

namespace {

/// Row i of the window product H_{k+L-1} ... H_k, as its support (ascending) in `support`:
/// e_i^T times each factor in turn over a dense scratch `value` (all zero on entry and on
/// return). Adds the entries touched to `work`.
void window_row(const std::vector<SparseMatrix>& h, std::size_t k, std::size_t length, int i,
                std::vector<double>& value, std::vector<int>& support, std::vector<int>& next,
                long long& work) {
  support.assign(1, i);
  value[static_cast<std::size_t>(i)] = 1.0;
  for (std::size_t f = length; f-- > 0;) {  // H_{k+L-1} first
    const SparseMatrix& factor = h[k + f];
    next.clear();
    std::vector<double> row(support.size());
    for (std::size_t e = 0; e < support.size(); ++e) {
      row[e] = value[static_cast<std::size_t>(support[e])];
      value[static_cast<std::size_t>(support[e])] = 0.0;
    }
    for (std::size_t e = 0; e < support.size(); ++e) {
      for (SparseMatrix::InnerIterator it(factor, support[e]); it; ++it) {
        ++work;
        if (it.value() == 0.0) continue;
        double& v = value[static_cast<std::size_t>(it.col())];
        if (v == 0.0) next.push_back(static_cast<int>(it.col()));
        v += row[e] * it.value();
      }
    }
    support.swap(next);
  }
  std::sort(support.begin(), support.end());
  for (int c : support) value[static_cast<std::size_t>(c)] = 0.0;
}

}  // namespace

// Rows are tried from the shortest rows of the last factor on.
double unformed_window_tau1(const std::vector<SparseMatrix>& h, std::size_t k, std::size_t length,
                            long long budget) {
  const int n = static_cast<int>(h[k].rows());
  std::vector<int> order(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) order[static_cast<std::size_t>(i)] = i;
  const SparseMatrix& last = h[k + length - 1];
  std::stable_sort(order.begin(), order.end(), [&last](int x, int y) {
    return last.outerIndexPtr()[x + 1] - last.outerIndexPtr()[x] <
           last.outerIndexPtr()[y + 1] - last.outerIndexPtr()[y];
  });
  std::vector<double> value(static_cast<std::size_t>(n), 0.0);
  std::vector<char> taken(static_cast<std::size_t>(n), 0);
  std::vector<int> first;
  std::vector<int> other;
  std::vector<int> next;
  long long work = 0;
  for (int a : order) {  // candidates for the first row, shortest first
    window_row(h, k, length, a, value, first, next, work);
    if (first.empty()) continue;  // a row where nothing arrived
    for (int c : first) taken[static_cast<std::size_t>(c)] = 1;
    for (int b : order) {
      if (b == a) continue;
      if (work > budget) return std::numeric_limits<double>::quiet_NaN();
      window_row(h, k, length, b, value, other, next, work);
      const bool disjoint =
          !other.empty() && std::none_of(other.begin(), other.end(), [&taken](int c) {
            return taken[static_cast<std::size_t>(c)] != 0;
          });
      if (disjoint) return 1.0;
    }
    for (int c : first) taken[static_cast<std::size_t>(c)] = 0;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

namespace {

/// tau_1 of the window (k, L): dense as before up to kDenseWindowAgents, else
/// unformed_window_tau1 (L = 1: tau1 of the sparse H_k itself).
double window_tau1_at(const std::vector<SparseMatrix>& h, std::size_t k, std::size_t length) {
  if (length == 1) return tau1(h[k]);
  if (h[k].rows() > kDenseWindowAgents) return unformed_window_tau1(h, k, length);
  return tau1(window_product(h, k, length));
}

}  // namespace

std::vector<double> window_tau1(const std::vector<SparseMatrix>& h, int window) {
  std::vector<double> out;
  if (window < 1 || h.size() < static_cast<std::size_t>(window)) return out;
  out.reserve(h.size() - static_cast<std::size_t>(window) + 1);
  for (std::size_t k = 0; k + static_cast<std::size_t>(window) <= h.size(); ++k) {
    out.push_back(window_tau1_at(h, k, static_cast<std::size_t>(window)));
  }
  return out;
}

std::vector<double> window_tau1(const std::vector<Matrix>& h, int window) {
  return window_tau1(sparse_rows(h), window);
}

std::vector<MixingWindow> mixing_curve(const std::vector<SparseMatrix>& h, int max_window) {
  const int longest = std::min<int>(max_window, static_cast<int>(h.size()));
  std::vector<MixingWindow> curve(static_cast<std::size_t>(std::max(longest, 0)));
  for (int l = 1; l <= longest; ++l) {
    MixingWindow& w = curve[static_cast<std::size_t>(l - 1)];
    w.window = l;
    w.tau1_worst = 0.0;
  }
  // The worst start of each length, starts in increasing order (the first worst is kept).
  const auto take = [&curve](int l, std::size_t k, double t) {
    MixingWindow& w = curve[static_cast<std::size_t>(l - 1)];
    w.tau1.push_back(t);
    if (!(t <= w.tau1_worst)) {  // NaN counts as the worst
      w.tau1_worst = std::isfinite(t) ? t : 1.0;
      w.worst_start = k;
    }
  };
  const bool dense = h.empty() || h.front().rows() <= kDenseWindowAgents;
  if (dense) {
    // One product at a time per worker: H_{k+L-1} ... H_k for L = 1..L_max from each start k,
    // each factor applied to the dense product over its nonzero entries (left_multiply, as
    // window_product); starts shared out among the cores from kParallelWindowAgents agents on,
    // the values then taken in start order (the same curve on any number of cores).
    const std::size_t starts = h.size();
    std::vector<double> tau(starts * static_cast<std::size_t>(std::max(longest, 0)), 0.0);
    const auto from = [&](std::size_t first, std::size_t stride) {
      // Two n x n buffers for the worker's products, reused from one to the next (a fresh
      // matrix a product is faulted in page by page: a fifth of the time at n = 2048): the
      // product, and the next one, which holds tau_1's rows in between.
      Matrix product, next;
      for (std::size_t k = first; k < starts; k += stride) {
        const int lengths = std::min<int>(longest, static_cast<int>(starts - k));
        if (lengths < 1) continue;
        double* row = tau.data() + k * static_cast<std::size_t>(longest);
        row[0] = tau1(h[k]);
        for (int l = 2; l <= lengths; ++l) {
          if (l == 2) product = h[k];
          left_multiply(h[k + static_cast<std::size_t>(l) - 1], product, next);
          product.swap(next);
          row[l - 1] = tau1(product, next);
        }
      }
    };
    const std::size_t workers =
        !h.empty() && h.front().rows() >= kParallelWindowAgents
            ? std::max<std::size_t>(
                  1, std::min<std::size_t>(std::thread::hardware_concurrency(), starts))
            : 1;
    std::vector<std::thread> threads;
    for (std::size_t w = 1; w < workers; ++w) threads.emplace_back(from, w, workers);
    from(0, workers);
    for (std::thread& t : threads) t.join();
    for (int l = 1; l <= longest; ++l) {
      for (std::size_t k = 0; k + static_cast<std::size_t>(l) <= starts; ++k) {
        take(l, k, tau[k * static_cast<std::size_t>(longest) + static_cast<std::size_t>(l) - 1]);
      }
    }
  } else {
    for (int l = 1; l <= longest; ++l) {
      const std::size_t starts = h.size() - static_cast<std::size_t>(l) + 1;
      for (std::size_t k = 0; k < starts; ++k) {
        const double t = window_tau1_at(h, k, static_cast<std::size_t>(l));
        if (std::isnan(t)) {  // not computed: this length and the longer ones are left out
          curve.resize(static_cast<std::size_t>(l - 1));
          for (MixingWindow& w : curve) w.mu = std::max(0.0, 1.0 - w.tau1_worst);
          return curve;
        }
        take(l, k, t);
      }
    }
  }
  for (MixingWindow& w : curve) w.mu = std::max(0.0, 1.0 - w.tau1_worst);
  return curve;
}

std::vector<MixingWindow> mixing_curve(const std::vector<Matrix>& h, int max_window) {
  return mixing_curve(sparse_rows(h), max_window);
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
