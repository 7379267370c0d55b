#pragma once
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <string>

namespace otaform::cli {

/// `otaform analyze DIR [--max-window L] [--no-plots]`: what the paper's theory certifies for
/// every run of an output directory (summary.json `theory`, figures, DIR/report.html).
void add_analyze_command(CLI::App& app, int& exit_code);

/// Logs one line per run of an analyzed summary and any figure that could not be drawn.
void log_theory(const nlohmann::json& summary, const std::string& warnings);

}  // namespace otaform::cli
