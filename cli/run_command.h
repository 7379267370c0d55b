#pragma once
#include <CLI/CLI.hpp>
#include <string>

namespace otaform::cli {

/// `otaform run SCENARIO --out DIR`: the distributed runtime on this machine, one process per
/// agent.
void add_run_command(CLI::App& app, const std::string& log_level, int& exit_code);

}  // namespace otaform::cli
