#pragma once
/// How much a scenario will write, said before it runs (a 500-agent run of 10^6 rounds writes
/// about 1.6 TB: the user should hear that up front, not from a full disk 12 h later).
///
///   const OutputEstimate e = estimate_output(scenario, mcap);
///   if (const auto room = available_space(dir); room && e.bytes > *room) refuse(space_error(...));
///
/// The per-instant files dominate: agents.csv (a row per agent), weights.csv (a row per nonzero of
/// H_k: the links and the self-weights) and rounds.csv, and with --mcap the recording. The
/// estimate formats a sample instant with the recorder's own formatter (format_instant) and the
/// recording's own encoder (RunTopics) at full 17-digit precision, scales it to the run's agents
/// and links, and counts theory.csv as large as rounds.csv (measured on scenarios/paper.json:
/// 32 kB against 33 kB). Links are those of round 0's graph (drawn for n <= kDrawnAgents, else
/// the kind's expected count); a timeline that changes the topology is not foreseen.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include "core/scenario.h"

namespace otaform::output {

struct OutputEstimate {
  std::uintmax_t bytes = 0;       ///< every run's files
  std::uint64_t instants = 0;     ///< over the runs
  double scenario_seconds = 0.0;  ///< the runs' horizons added up
  /// Bytes a second of scenario time: what a paced run at real time writes each second.
  double bytes_per_second() const {
    return scenario_seconds > 0.0 ? static_cast<double>(bytes) / scenario_seconds : 0.0;
  }
};

/// Above this many agents the links are not drawn (a dense n x n draw) but expected by kind.
inline constexpr std::size_t kDrawnAgents = 4096;
/// The estimate is logged (info) from this size on.
inline constexpr std::uintmax_t kLargeOutputBytes = std::uintmax_t{1} << 30;

/// Expected directed links j -> i (i != j) of `run`'s round-0 graph.
double expected_links(const core::RunSpec& run);
/// The files of one run (its folder and, with `mcap`, its recording).
std::uintmax_t estimate_run_bytes(const core::RunSpec& run, bool mcap);
OutputEstimate estimate_output(const core::Scenario& scenario, bool mcap);

/// Bytes an unprivileged writer may still put on the file system `dir` would be on (its nearest
/// existing ancestor's); nullopt when that cannot be asked.
std::optional<std::uintmax_t> available_space(const std::filesystem::path& dir);

/// "1.6 TB", "38 MB", "512 B": decimal units, three significant digits.
std::string human_bytes(double bytes);
/// Empty when `estimate` fits in `available`; else what the refusal says (naming DIR, both sizes,
/// and what to do).
std::string space_error(const OutputEstimate& estimate, std::uintmax_t available,
                        const std::filesystem::path& dir);
/// The sentence the launchers log up front: "writes about 1.6 TB (3 runs, 3000003 instants; 38
/// MB a second of scenario time)".
std::string describe(const OutputEstimate& estimate, std::size_t runs);

}  // namespace otaform::output
