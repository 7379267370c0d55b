// otaform: the command-line front door.
//   otaform sim SCENARIO   the reference simulator (one process)
//   otaform run SCENARIO   the distributed runtime on this machine (one process per agent)
//   otaform host SCENARIO  this host's part of a deployment over several hosts
//   otaform inject EVENT   change the channel of a running deployment
//   otaform compose SCENARIO  a compose file: the deployment as one container per host
//   otaform analyze DIR    what the paper's theory certifies for an output directory
//   otaform sweep FILE     a parameter grid in process, in parallel
//   otaform security init  DDS Security identities and policies for deployments
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>

#include "cli/analyze_command.h"
#include "cli/compose_command.h"
#include "cli/host_command.h"
#include "cli/inject_command.h"
#include "cli/run_command.h"
#include "cli/security_command.h"
#include "cli/sim_command.h"
#include "cli/sweep_command.h"
#include "config/scenario_error.h"
#include "output/directory_lock.h"
#include "runtime/exit_codes.h"
#include "runtime/process_options.h"

namespace {

void set_log_level(const std::string& level) {
  spdlog::set_level(spdlog::level::from_str(level));
  spdlog::set_pattern("[%H:%M:%S.%e] [%^%l%$] %v");
}

}  // namespace

int main(int argc, char** argv) {
  // Diagnostics on standard error, results on standard output: `otaform inject --json` prints
  // one JSON object there, whatever Fast DDS or the command log meanwhile.
  spdlog::set_default_logger(spdlog::stderr_color_mt("otaform"));
  CLI::App app{"otaform: over-the-air consensus formation control, simulated and distributed"};
  app.require_subcommand(1);
  app.fallthrough();  // --log-level works before or after the subcommand
  std::string log_level = "info";
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error, critical, off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "critical", "off"}));
  app.parse_complete_callback([&] { set_log_level(log_level); });

  int exit_code = otaform::runtime::kExitOk;
  otaform::cli::add_sim_command(app, exit_code);
  otaform::cli::add_run_command(app, log_level, exit_code);
  otaform::cli::add_host_command(app, log_level, exit_code);
  otaform::cli::add_inject_command(app, exit_code);
  otaform::cli::add_compose_command(app, exit_code);
  otaform::cli::add_analyze_command(app, exit_code);
  otaform::cli::add_sweep_command(app, exit_code);
  otaform::cli::add_security_command(app, exit_code);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {  // also what a subcommand's checks throw
    return otaform::runtime::usage_exit_code(app, e);
  } catch (const otaform::config::ScenarioError& e) {
    std::fprintf(stderr, "otaform: invalid scenario: %s\n", e.what());
    return otaform::runtime::kExitInvalidScenario;
  } catch (const otaform::output::DirectoryBusy& e) {
    std::fprintf(stderr, "otaform: refusing to start: %s\n", e.what());
    return otaform::runtime::kExitRefused;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "otaform: error: %s\n", e.what());
    return otaform::runtime::kExitFailed;
  }
  return exit_code;
}
