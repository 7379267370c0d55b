#pragma once
#include <CLI/CLI.hpp>

namespace otaform::cli {

/// `otaform compose SCENARIO --hosts "orchestrator,channel;agents=0-1;agents=2-3"`: writes a
/// compose file running the deployment as one container per host (deploy/compose_file.h).
void add_compose_command(CLI::App& app, int& exit_code);

}  // namespace otaform::cli
