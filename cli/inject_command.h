#pragma once
#include <CLI/CLI.hpp>

namespace otaform::cli {

/// `otaform inject EVENT --deployment DIR`: changes the channel of a running deployment.
void add_inject_command(CLI::App& app, int& exit_code);

}  // namespace otaform::cli
