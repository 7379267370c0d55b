#pragma once
/// `otaform sweep SWEEP.json --out DIR`: a grid over scenario fields times seeds, run in process
/// on a pool of threads. Sweep file:
///   { "name": "sweep-mu-T", "scenario": "paper.json", "run": "run1-mu0-T0.1",
///     "axes": [ {"path": "timing/T", "label": "T [s]", "values": [0.1, 1], "scale": "log"},
///               {"path": "agents/dynamics/mu/over_T", "label": "mu T", "values": [0, 1.57]} ],
///     "seeds": [1, 2, 3],
///     "marks": [ {"label": "run 1", "at": [0.1, 0]} ],
///     "metric": "decay_rate" }
/// "metric" is what the heatmap colours: "decay_rate" (default, with Theorem 1's T*) or "floor",
/// the steady-state formation error (analysis/noise_floor.h) with each cell labelled by the
/// measured floor over the predicted one.
/// "scenario" is relative to the sweep file; "run" picks the run (base merged with its override)
/// the grid starts from (default: base). A path names members of that run document, '/'-separated;
/// members missing or not objects on the way are created (so ".../mu/over_T" turns mu = 0 into
/// mu = {"over_T": v}). Axis 1 is the heatmap's x, axis 2 its y.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/scenario.h"

namespace otaform::analysis {

struct SweepAxis {
  std::string path;
  std::vector<std::string> members;  ///< path split at '/' (empty parts dropped), at most 63
  std::string label;
  std::vector<double> values;
  bool log_scale = false;
};

struct SweepMark {
  std::string label;
  std::vector<double> at;  ///< one coordinate per axis
};

struct SweepPoint {
  std::size_t index = 0;
  std::vector<double> values;  ///< one per axis
  std::uint64_t seed = 1;
  core::RunSpec run;  ///< resolved and validated before anything runs
};

struct SweepSpec {
  std::string name;
  std::vector<SweepAxis> axes;
  std::vector<std::uint64_t> seeds;
  std::vector<SweepMark> marks;
  std::string metric = "decay_rate";  ///< or "floor"
  std::vector<SweepPoint> points;     ///< grid (axis 1 slowest) x seeds
};

/// Reads and validates the sweep file and every grid point's scenario. Throws
/// config::ScenarioError naming the field ("axes[1].path ...", or the point's scenario field).
/// Limits (docs/limits.md): a path of at most 63 members (a scenario nests at most 64 levels),
/// labels of at most 200 characters, at most config::kMaxSweepPoints points (checked before any
/// is resolved).
SweepSpec load_sweep(const std::filesystem::path& file);

struct SweepRow {
  std::size_t point = 0;  ///< SweepPoint::index
  std::vector<double> values;
  std::uint64_t seed = 1;
  std::string outcome;
  double decay_rate = 0.0;
  double mse_final = 0.0;
  /// Steady-state formation error (analysis/noise_floor.h): the mean MSE over t_k >= horizon / 2,
  /// and what the noise is predicted to sustain there (NaN without drawn receiver noise).
  double mse_floor = 0.0;
  double mse_floor_predicted = 0.0;
  double t_star = 0.0;  ///< Theorem 1 T* of the realised run (inf: no mixing window)
  double t_min = 0.0;
  bool theorem1 = false;
  double theorem2_margin = 0.0;
  bool theorem2 = false;
  double wall_ms = 0.0;
  std::string error;  ///< set when the point failed (the sweep carries on)
};

/// Runs one point in `scratch` (its run's files; removed afterwards unless `keep`): what
/// run_sweep does on each thread, and the Python module's sweep point by point. A point that
/// fails gives a row with `error` set.
SweepRow run_sweep_point(const SweepPoint& point, const std::filesystem::path& scratch, bool keep);

/// One of `count` parts of a sweep for machines that run them apart (analysis/sweep_shard.h):
/// the points whose index is `index` mod `count` (interleaved, so that the parts cost alike).
struct SweepShard {
  int index = 0;
  int count = 1;
  bool has(std::size_t point) const {
    return point % static_cast<std::size_t>(count) == static_cast<std::size_t>(index);
  }
  bool whole() const { return count == 1; }
};

struct SweepResult {
  std::vector<SweepRow> rows;  ///< in point order (a shard's: its points only)
  int threads = 1;
  double wall_s = 0.0;
  double job_s = 0.0;  ///< sum of the points' own wall times
};

/// Runs every point of `shard` (all of them by default) on `threads` threads (each point in its
/// own scratch folder under out/points/, removed afterwards unless keep_runs). `progress(done,
/// total)` is called under a lock after each point.
SweepResult run_sweep(const SweepSpec& spec, const std::filesystem::path& out, int threads,
                      bool keep_runs, const std::function<void(int, int)>& progress = {},
                      const SweepShard& shard = {});

/// DIR/sweep.csv: one row per grid point and seed (point, the axes' values, seed, outcome and
/// the figures), a function of the sweep alone: a sweep run in shards and merged writes it byte
/// for byte (analysis/sweep_shard.h).
void write_sweep_csv(const std::filesystem::path& out, const SweepSpec& spec,
                     const SweepResult& result);
/// DIR/timing.csv: each point's wall time (point, seed, wall_ms).
void write_sweep_timing(const std::filesystem::path& out, const SweepResult& result);

/// DIR/heatmap.png (+ heatmap.gp, heatmap.dat): mean decay rate per cell, the majority outcome,
/// the Theorem 1 T* curve and the marks; with metric "floor" the mean steady-state formation
/// error per cell (log scale), labelled measured / predicted. Needs two axes. Returns "" or the
/// reason.
std::string plot_heatmap(const std::filesystem::path& out, const SweepSpec& spec,
                         const SweepResult& result);

/// DIR/floor.png (+ floor.gp): the steady-state formation error against axis 1, one colour per
/// value of axis 2: measured (points, mean over seeds) and predicted (lines). Returns "" when
/// it was drawn or no point has a prediction (nothing to draw), else the reason.
std::string plot_floor(const std::filesystem::path& out, const SweepSpec& spec,
                       const SweepResult& result);

}  // namespace otaform::analysis
