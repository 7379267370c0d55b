#include "core/theory.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "core/double_integrator.h"
#include "core/integrator.h"
#include "core/single_integrator.h"
#include "core/stochastic.h"
#include "core/theory_step_response.h"
#include "core/unicycle.h"
#include "test_constants.h"
#include "tracking_bound_check.h"

namespace otaform::core {
namespace {

using testing::kInf;
using testing::kPi;

// --- Theorem 1 -----------------------------------------------------------------------------

TEST(Theorem1Period, MatchesHandComputedValues) {
  // C = 1, lambda = 1, L = 1, mu = 1: ((1+1) - 1) / 2 = 1/2, T* = ln 2.
  EXPECT_NEAR(theorem1_period(1.0, 1.0, 1, 1.0), std::log(2.0), 1e-15);
  // C = 19 (kappa = 0.9), lambda = 2, L = 3, mu = 0.5: -(1/2) ln((1.5^{1/3} - 1) / 38).
  EXPECT_NEAR(theorem1_period(19.0, 2.0, 3, 0.5), 2.7852901908823156, 1e-13);
}

TEST(Theorem1Period, InfiniteWhenNothingMixesOrNothingTracks) {
  EXPECT_EQ(theorem1_period(1.0, 1.0, 2, 0.0), kInf);
  EXPECT_EQ(theorem1_period(1.0, 0.0, 2, 0.5), kInf);
}

TEST(Theorem1Period, GrowsWithCAndWindowShrinksWithLambda) {
  EXPECT_GT(theorem1_period(5.0, 1.0, 2, 0.5), theorem1_period(2.0, 1.0, 2, 0.5));
  EXPECT_GT(theorem1_period(2.0, 1.0, 3, 0.5), theorem1_period(2.0, 1.0, 2, 0.5));
  EXPECT_NEAR(theorem1_period(2.0, 4.0, 2, 0.5) * 4.0, theorem1_period(2.0, 1.0, 2, 0.5), 1e-12);
}

// --- Theorem 2 bound and delta -------------------------------------------------------------

TEST(Theorem2Bound, MatchesHandComputedValue) {
  // sigma_min = 0.5, L = 2, mu = 0.8: 1/2 (sqrt(1 + 0.25 * 0.8) - 1).
  EXPECT_NEAR(theorem2_bound(0.5, 2, 0.8), 0.5 * (std::sqrt(1.2) - 1.0), 1e-15);
  // L = 1: b = sigma_min mu / 2.
  EXPECT_NEAR(theorem2_bound(0.3, 1, 0.6), 0.09, 1e-15);
  EXPECT_EQ(theorem2_bound(0.5, 2, 0.0), 0.0);
}

TEST(SegmentDeviation, MatchesHandComputedCases) {
  const Vec2 p0(0, 0), r(2, 0), p1(1, 1);
  // s(1/2) = (1, 0): ||(1,1) - (1,0)|| / 2.
  EXPECT_NEAR(segment_deviation(p0, r, p1, 0.5), 0.5, 1e-15);
  const TightSegment free = tight_segment(p0, r, p1, 0.1);
  EXPECT_NEAR(free.sigma, 0.5, 1e-15);  // projection a.b / ||b||^2 = 2 / 4
  EXPECT_NEAR(free.delta, 0.5, 1e-15);
  const TightSegment clamped = tight_segment(p0, r, p1, 0.75);  // s = (1.5, 0)
  EXPECT_NEAR(clamped.sigma, 0.75, 1e-15);
  EXPECT_NEAR(clamped.delta, std::sqrt(1.25) / 2.0, 1e-15);
}

TEST(SegmentDeviation, AtTheReferenceItIsZeroOnlyIfTheAgentStays) {
  const Vec2 r(1, 1);
  EXPECT_EQ(segment_deviation(r, r, r, 0.5), 0.0);
  EXPECT_EQ(segment_deviation(r, r, Vec2(1, 2), 0.5), kInf);
}

TEST(SegmentDeviation, ZeroForStraightLineSingleIntegratorMotion) {
  SingleIntegrator si(SingleIntegratorParams{2.0});
  const Vec2 p0(3, -1), r(-1, 4);
  State x = si.initial_state(p0, 0.0);
  integrate(si, r, 0.0, 0.3, IntegratorSpec{IntegratorMethod::kRk4, 1e-3}, x);
  const TightSegment t = tight_segment(p0, r, si.position(x), 0.05);
  EXPECT_NEAR(t.sigma, 1.0 - std::exp(-2.0 * 0.3), 1e-9);  // p1 = r + e^{-kT}(p0 - r)
  EXPECT_LT(t.delta, 1e-10);
}

TEST(SegmentDeviation, PositiveForACurvedUnicyclePath) {
  Unicycle u(UnicycleParams{{2.0, 0.0, 0.9}});
  const Vec2 p0(0, 0), r(4, 0);
  State x = u.initial_state(p0, kPi / 2);  // heading across the segment: the path bends
  integrate(u, r, 0.0, 0.5, IntegratorSpec{IntegratorMethod::kRk4, 1e-3}, x);
  const TightSegment t = tight_segment(p0, r, u.position(x), 0.01);
  EXPECT_GT(t.delta, 0.05);
  EXPECT_GT(std::abs(u.position(x).y()), 0.1);  // it really left the line
}

// --- Assumption 2: the mixing curve ----------------------------------------------------------

/// n = 7 on a ring; H_a = (I + S)/2 listens to the left neighbour, H_b = (I + S^T)/2 to the
/// right one. Any product of L factors is (I+S)^p (I+S^T)^q / 2^L (circulants commute): row i is
/// supported on an arc of L + 1 agents. Two arcs of L + 1 on 7 agents can be disjoint for L <= 2
/// (tau_1 = 1) and never are for L = 3; every length-3 product has the profile (1,3,3,1)/8, whose
/// least row overlap is 1/8 (rows 3 apart share one agent with weight 1/8): tau_1 = 7/8.
std::vector<Matrix> ring_switching_sequence(int rounds) {
  const int n = 7;
  Matrix s = Matrix::Zero(n, n);
  for (int i = 0; i < n; ++i) s(i, (i + n - 1) % n) = 1.0;
  const Matrix id = Matrix::Identity(n, n);
  const Matrix a = 0.5 * (id + s), b = 0.5 * (id + s.transpose());
  std::vector<Matrix> h;
  for (int k = 0; k < rounds; ++k) h.push_back(k % 3 == 2 ? b : a);  // a a b a a b ...
  return h;
}

TEST(MixingCurve, SwitchingRingMixesOnlyFromWindowThree) {
  const auto h = ring_switching_sequence(12);
  for (const Matrix& m : h) ASSERT_TRUE(is_row_stochastic(m));
  const auto curve = mixing_curve(h, 3);
  ASSERT_EQ(curve.size(), 3u);
  EXPECT_DOUBLE_EQ(curve[0].tau1_worst, 1.0);
  EXPECT_DOUBLE_EQ(curve[1].tau1_worst, 1.0);
  EXPECT_EQ(curve[0].mu, 0.0);
  EXPECT_EQ(curve[1].mu, 0.0);
  EXPECT_NEAR(curve[2].tau1_worst, 7.0 / 8.0, 1e-15);
  EXPECT_NEAR(curve[2].mu, 1.0 / 8.0, 1e-15);

  // Theorem 1 picks the only pair that mixes: L = 3, mu = 1/8.
  const auto t1 = theorem1({{3.0, 0.5}, {2.0, 1.0}}, curve, 0.2);
  EXPECT_EQ(t1.window, 3);
  EXPECT_NEAR(t1.mu, 0.125, 1e-15);
  EXPECT_EQ(t1.c_max, 3.0);
  EXPECT_EQ(t1.lambda_min, 0.5);
  EXPECT_NEAR(t1.t_star, 10.019176108988633, 1e-12);  // -(1/0.5) ln(((9/8)^{1/3} - 1) / 6)
  EXPECT_FALSE(t1.certified);
  EXPECT_TRUE(theorem1({{3.0, 0.5}}, curve, 10.1).certified);
}

TEST(MixingCurve, IncrementalProductsMatchWindowProduct) {
  const auto h = ring_switching_sequence(10);
  const auto curve = mixing_curve(h, 6);
  for (const MixingWindow& w : curve) {
    const auto per_start = window_tau1(h, w.window);
    ASSERT_EQ(per_start.size(), h.size() - static_cast<std::size_t>(w.window) + 1);
    double worst = 0.0;
    for (double t : per_start) worst = std::max(worst, t);
    EXPECT_NEAR(w.tau1_worst, worst, 1e-14) << "L = " << w.window;
    EXPECT_NEAR(w.tau1_worst, tau1(window_product(h, w.worst_start, w.window)), 1e-14);
  }
  // Longer products never mix worse: tau_1(PQ) <= tau_1(P) tau_1(Q) <= tau_1(Q).
  for (std::size_t l = 1; l < curve.size(); ++l) {
    EXPECT_LE(curve[l].tau1_worst, curve[l - 1].tau1_worst + 1e-15);
  }
}

TEST(MixingCurve, WindowsLongerThanTheRunAreLeftOut) {
  EXPECT_EQ(mixing_curve(ring_switching_sequence(2), 5).size(), 2u);
}

// --- Theorem 2 a posteriori -------------------------------------------------------------------

/// Two single integrators (gain k) toward fixed references over K intervals of T, exactly.
RealisedRun straight_line_run(double k, double period, int rounds) {
  RealisedRun run;
  std::vector<Vec2> p = {Vec2(2, 0), Vec2(-1, 3)};
  const std::vector<Vec2> r = {Vec2(0, 0), Vec2(1, 1)};
  for (int step = 0; step < rounds; ++step) {
    run.positions.push_back(p);
    run.references.push_back(r);
    for (std::size_t i = 0; i < p.size(); ++i) p[i] = r[i] + std::exp(-k * period) * (p[i] - r[i]);
  }
  run.positions.push_back(p);
  return run;
}

TEST(Theorem2, StraightLinesAreCertifiedWithSigmaMinAtTheTravelledFraction) {
  const double travelled = 1.0 - std::exp(-1.0 * 0.5);             // 0.393...
  const std::vector<MixingWindow> curve = {{1, 0.0, 1.0, 0, {}}};  // b(s) = s / 2
  const auto r = theorem2(straight_line_run(1.0, 0.5, 5), curve, 1000);
  EXPECT_TRUE(r.certified);
  EXPECT_EQ(r.window, 1);
  // slack(s) = s/2 for s <= travelled, s/2 - (s - travelled) beyond: the best s is travelled.
  EXPECT_NEAR(r.sigma_min, travelled, 1e-3);
  EXPECT_NEAR(r.bound, r.sigma_min / 2.0, 1e-15);
  ASSERT_EQ(r.margin.size(), 5u);
  for (double m : r.margin) EXPECT_GT(m, 0.19);
  EXPECT_EQ(r.rounds_holding, 5);
}

TEST(Theorem2, NotCertifiedWithoutMixing) {
  const std::vector<MixingWindow> curve = {{1, 1.0, 0.0, 0, {}}};
  const auto r = theorem2(straight_line_run(1.0, 0.5, 3), curve);
  EXPECT_FALSE(r.certified);
  EXPECT_EQ(r.bound, 0.0);
}

TEST(Theorem2, CurvedPathsHaveSmallerMarginsThanStraightOnes) {
  const std::vector<MixingWindow> curve = {{1, 0.5, 0.5, 0, {}}};
  const auto straight = theorem2(straight_line_run(1.0, 0.5, 3), curve);
  RealisedRun bent = straight_line_run(1.0, 0.5, 3);
  for (std::size_t k = 1; k < bent.positions.size(); ++k) bent.positions[k][0].y() += 0.3;
  const auto curved = theorem2(bent, curve);
  EXPECT_LT(curved.min_margin, straight.min_margin);
  EXPECT_EQ(curved.worst_agent[0], 0);
}

TEST(Theorem2, DivergedPositionsAreNotCertified) {
  RealisedRun run = straight_line_run(1.0, 0.5, 3);
  run.positions[2][1] = Vec2(std::nan(""), 0.0);
  const auto r = theorem2(run, {{1, 0.0, 1.0, 0, {}}});
  EXPECT_FALSE(r.certified);
  EXPECT_EQ(r.min_margin, -kInf);
}

// --- Assumption 1 estimated from step responses ---------------------------------------------

TEST(StepResponseFit, RecoversTheSingleIntegratorsClosedForm) {
  SingleIntegrator si(SingleIntegratorParams{1.5});
  const TrackingFit fit = estimate_tracking_bound(si);
  EXPECT_NEAR(fit.bound.lambda, 1.5, 1e-6);
  EXPECT_NEAR(fit.bound.C, 1.0, 1e-6);
  EXPECT_GT(fit.r_squared, 0.999999);
  EXPECT_EQ(fit.responses, 8);  // no heading: directions only
}

TEST(StepResponseFit, BoundsACriticallyDampedDoubleIntegrator) {
  DoubleIntegrator di(DoubleIntegratorParams{1.0, 2.0});  // kd^2 = 4 kp: no closed form
  ASSERT_FALSE(di.bound().has_value());
  const TrackingFit fit = estimate_tracking_bound(di);
  // e(t) = (1 + t) e^{-t}: the fitted rate is below 1 and C above 1.
  EXPECT_GT(fit.bound.lambda, 0.5);
  EXPECT_LT(fit.bound.lambda, 1.0);
  EXPECT_GT(fit.bound.C, 1.0);
  EXPECT_GT(fit.r_squared, 0.99);
  const auto check = testing::check_tracking_bound(di, di.initial_state(Vec2(0.3, -2), 0.0),
                                                   Vec2(1, 1), fit.bound, 20.0, 1e-2);
  EXPECT_LE(check.worst_excess, 1e-9);
}

TEST(StepResponseFit, UnicycleEstimateIsWithinItsClosedForm) {
  Unicycle u(UnicycleParams{{1.0, 0.0, 0.5}});
  const TrackingFit fit = estimate_tracking_bound(u, {4, 4, 0.01, 1e-3, 30.0, 1e-9});
  EXPECT_EQ(fit.responses, 16);
  EXPECT_LE(fit.bound.C, u.bound()->C + 1e-9);  // (1 + kappa) / (1 - kappa) = 3 holds everywhere
  EXPECT_NEAR(fit.bound.lambda, 1.0, 0.05);
}

}  // namespace
}  // namespace otaform::core
