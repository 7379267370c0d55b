#pragma once
#include <CLI/CLI.hpp>

namespace otaform::cli {

/// `otaform security init DIR --scenario F`: the CA, identities and signed policies of DDS
/// Security for a deployment (deploy/security.h).
void add_security_command(CLI::App& app, int& exit_code);

}  // namespace otaform::cli
