#pragma once
#include <CLI/CLI.hpp>

namespace otaform::cli {

/// `otaform sweep SWEEP.json --out DIR [--threads N] [--keep-runs]`: a grid over scenario fields
/// times seeds, in process on a thread pool; writes DIR/sweep.csv and DIR/heatmap.png.
void add_sweep_command(CLI::App& app, int& exit_code);

}  // namespace otaform::cli
