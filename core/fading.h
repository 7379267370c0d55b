#pragma once
/// The laws of the coefficient models of core/coefficient_models.h (each entry's draw is defined
/// in fading.cc), and the draw of a round's coefficients (docs/channels.md). Every draw is a pure
/// function of (seed, round, i, j) and, for path loss, the positions.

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
double path_gain(double distance, double exponent, double reference_distance, double shadowing_db);

/// Replaces every nonzero entry of `xi` (the round's 0/1 graph) by its coefficient; entries that
/// are 0 stay 0. Throws std::invalid_argument for a trace (it replaces the graph itself) and for
/// a model that needs positions when `positions` does not hold one per agent.
void draw_coefficients(const CoefficientSpec& spec, std::uint64_t seed, int round,
                       const std::vector<Vec2>& positions, SparseMatrix& xi);

}  // namespace otaform::core
