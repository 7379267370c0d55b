#pragma once
/// A sweep run in parts on several machines and merged (`otaform sweep SWEEP --shard I/N`,
/// `otaform sweep merge DIR...`; docs/theory.md, "Sweeps on a cluster"). Shard I of N runs the
/// points whose index is I mod N and writes their rows to DIR/sweep.csv with DIR/shard.json: the
/// shard, the sweep's digest and what the figures need. The merge checks that its directories
/// are the N shards of one sweep, each once, every point present, and writes the sweep.csv and
/// heatmap.png the whole sweep writes, byte for byte.

#include <filesystem>
#include <string>
#include <vector>

#include "analysis/sweep.h"

namespace otaform::analysis {

/// Reads "I/N" into `shard`: N an integer 1..config::kMaxSweepPoints, I an integer 0..N-1 or the
/// name of an environment variable that holds one (JOB_COMPLETION_INDEX of a Kubernetes Indexed
/// Job, SLURM_ARRAY_TASK_ID of a Slurm job array). "" when it did, else what was expected:
/// "--shard = '3/3', expected I/N with 0 <= I < N ...".
std::string parse_shard(const std::string& text, SweepShard& shard);

/// 16 hex digits over every point's resolved run, seed and values, and the axes, marks, seeds,
/// name and metric: shards of one sweep agree, a change of the sweep or its scenario changes it.
std::string sweep_digest(const SweepSpec& spec);

/// DIR/shard.json for `shard` of `spec`.
void write_shard_record(const std::filesystem::path& out, const SweepSpec& spec,
                        const SweepShard& shard);

struct MergedSweep {
  SweepSpec spec;  ///< axes, marks, seeds, name, metric (no points: they are not run again)
  SweepResult result;
};

/// The shards in `dirs` merged. Throws std::runtime_error naming the directory and what is wrong:
/// no shard.json, another sweep (digest), a shard twice or missing, a row of another shard or a
/// point twice or missing, a malformed row.
MergedSweep merge_sweep_shards(const std::vector<std::filesystem::path>& dirs);

}  // namespace otaform::analysis
