#pragma once
#include <CLI/CLI.hpp>

namespace otaform::cli {

/// `otaform analyze DIR [--max-window L] [--no-plots]`: what the paper's theory certifies for
/// every run of an output directory (summary.json `theory`, figures, DIR/report.html).
void add_analyze_command(CLI::App& app, int& exit_code);

}  // namespace otaform::cli
