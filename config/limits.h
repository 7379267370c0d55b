#pragma once
/// What a scenario may ask for (docs/limits.md): checked when it is loaded, before anything runs
/// or is written, so a typo cannot run for hours, exhaust memory or wrap an integer around.

#include <cstddef>
#include <cstdint>

namespace otaform::config {

/// Agents in one run: a round holds its links' entries (sparse, O(n + m)), not n x n matrices.
inline constexpr int kMaxAgents = 100'000;
/// Agents above which only a sparse channel is accepted: topologies drawn in O(n + m)
/// (erdos_renyi_sparse, ring), no Gilbert-Elliott outages (a chain per pair), no trace (dense
/// matrices in a file). Up to it every channel is.
inline constexpr int kMaxDenseAgents = 2048;
/// Links a large swarm's round may expect (p n (n - 1)): each is kept in the round's coefficient
/// slots, H_k and its record, about 60 bytes in all.
inline constexpr double kMaxRoundLinks = 5e7;
/// Runs in one scenario.
inline constexpr int kMaxRuns = 1000;
/// Communication rounds in one run: floor(horizon / T_min).
inline constexpr std::int64_t kMaxRounds = 10'000'000;
/// Integrator steps in one interval: ceil(T_max / dt).
inline constexpr std::int64_t kMaxStepsPerInterval = 10'000'000;
/// Integrator steps of one agent over a run: rounds x steps per interval.
inline constexpr std::int64_t kMaxStepsPerRun = 10'000'000'000;
/// Events in one run's channel timeline (each builds a channel segment).
inline constexpr int kMaxTimelineEvents = 4096;
/// Points of one sweep (analysis/sweep.h): grid cells (the product of the axes' value counts)
/// times seeds. Every point is resolved and held before the first one runs: a 10^8 grid would
/// resolve for minutes and take gigabytes before failing or starting.
inline constexpr std::int64_t kMaxSweepPoints = 100'000;
/// Characters of a sweep axis's or mark's label (figures quote it), as of a run label.
inline constexpr std::size_t kMaxLabelLength = 200;

}  // namespace otaform::config
