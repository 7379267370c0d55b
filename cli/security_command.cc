#include "cli/security_command.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <memory>
#include <optional>

#include "config/scenario_loader.h"
#include "deploy/security.h"
#include "runtime/exit_codes.h"

namespace otaform::cli {

void add_security_command(CLI::App& app, int& exit_code) {
  struct Options {
    std::string dir;
    std::string scenario;
    std::optional<int> agents;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* security = app.add_subcommand("security", "DDS Security for deployments");
  security->require_subcommand(1);
  CLI::App* init = security->add_subcommand(
      "init",
      "Make a CA, one identity per process (orchestrator, channel, inject, agent-0..n-1) and the "
      "signed governance and permissions documents; then pass --security DIR to `otaform run`, "
      "the processes and `otaform inject`");
  init->add_option("dir", opt->dir, "Directory to write (created)")->required();
  auto* scenario = init->add_option("--scenario", opt->scenario,
                                    "Scenario whose swarm size n sets the agent identities")
                       ->check(CLI::ExistingFile);
  auto* agents = init->add_option("--agents", opt->agents, "Number of agent identities instead")
                     ->check(CLI::Range(1, 65535));
  scenario->excludes(agents);
  init->callback([opt, &exit_code]() {
    int n = 0;
    if (opt->agents) {
      n = *opt->agents;
    } else if (!opt->scenario.empty()) {
      n = core::max_agents(config::load_scenario(opt->scenario));
    } else {
      throw CLI::RequiredError("--scenario F or --agents N");
    }
    deploy::init_security(opt->dir, n);
    exit_code = runtime::kExitOk;
  });
}

}  // namespace otaform::cli
