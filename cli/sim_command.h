#pragma once
#include <CLI/CLI.hpp>

namespace otaform::cli {

/// `otaform sim SCENARIO --out DIR [--seed N] [--no-plots]`: every run in one process.
void add_sim_command(CLI::App& app, int& exit_code);

}  // namespace otaform::cli
