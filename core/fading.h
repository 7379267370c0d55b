#pragma once
/// Coefficient models: what xi_ij in (0, 1] an active link j -> i gets in round k
/// (docs/channels.md). Every draw is a pure function of (seed, round, i, j).
///
///   uniform    xi ~ U(xi_min, 1], i.i.d. per link and round (the paper's)
///   static     xi ~ U(xi_min, 1], drawn once per link (keyed by round 0), held every round
///   rayleigh   g = |h|^2, h ~ CN(0, 1): power gain of unit mean, block fading per round
///   rician     h = sqrt(K/(K+1)) + CN(0, 1/(K+1)): unit mean power, K = LOS / scattered power
///              (rayleigh and rician: xi = min(1, max(floor, g / saturation)))
///   path_loss  g = (d0 / max(d, d0))^eta 10^(X/10), X ~ N(0, sigma^2) dB per link and round,
///              d = ||p_i - p_j|| of the actual positions; xi = min(1, max(floor, g))
///   trace      replayed (the trace is the graph too)

#include <cstdint>
#include <vector>

#include "core/random_stream.h"
#include "core/scenario.h"
#include "core/types.h"

namespace otaform::core {

/// Rician power gain |h|^2 of unit mean from two standard normals (K = 0: Rayleigh, exponential).
double rician_power_gain(double k_factor, RandomStream& rng);
/// xi = min(1, max(floor, g / saturation)).
double fading_coefficient(double power_gain, double saturation, double floor);
/// Log-distance path gain (d0 / max(d, d0))^eta 10^(shadowing_db / 10), not clipped.
double path_gain(double distance, double exponent, double reference_distance,
                 double shadowing_db);

/// Replaces every nonzero entry of `xi` (the round's 0/1 graph) by its coefficient; entries that
/// are 0 stay 0. Not for kind == kTrace (the trace replaces the graph itself).
void draw_coefficients(const CoefficientSpec& spec, std::uint64_t seed, int round,
                       const std::vector<Vec2>& positions, Matrix& xi);

}  // namespace otaform::core
