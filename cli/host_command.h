#pragma once
#include <CLI/CLI.hpp>
#include <string>

namespace otaform::cli {

/// `otaform host SCENARIO --roles orchestrator,channel,agents=0-2 --domain D`: this host's part
/// of a deployment over several hosts or containers (docs/deployment.md).
void add_host_command(CLI::App& app, const std::string& log_level, int& exit_code);

}  // namespace otaform::cli
