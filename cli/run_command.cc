#include "cli/run_command.h"

#include <memory>

#include "cli/common_options.h"
#include "config/scenario_loader.h"
#include "deploy/local_launcher.h"

namespace otaform::cli {

void add_run_command(CLI::App& app, const std::string& log_level, int& exit_code) {
  auto common = std::make_shared<CommonOptions>();
  auto launch = std::make_shared<deploy::LaunchOptions>();
  CLI::App* cmd = app.add_subcommand(
      "run",
      "Run a scenario as a distributed deployment on this machine: orchestrator, channel "
      "service and one process per agent over Fast DDS");
  common->add_to(*cmd);
  cmd->add_option("--domain", launch->domain,
                  "DDS domain id 0..232 (default: $OTAFORM_DOMAIN, else from the pid)")
      ->check(CLI::Range(0, 232));
  cmd->add_option("--transport", launch->transport,
                  "shm (default) or udp_loopback: both stay on this host")
      ->check(CLI::IsMember({"shm", "udp_loopback"}));
  cmd->add_option("--discovery-timeout", launch->discovery_timeout_s,
                  "Seconds to wait for every process")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--round-timeout", launch->round_timeout_s,
                  "Seconds without progress before a run fails")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--real-time-factor", launch->real_time_factor,
                  "Pace the sampling clock against the wall clock: t_k at start + t_k / factor "
                  "(1 = real time; default 0 = lockstep, as fast as rounds complete). Results "
                  "are the same; pacing leaves time to watch or inject")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--security", launch->security_dir,
                  "DDS Security: the directory of `otaform security init` (every process "
                  "authenticates with its own identity and may use only its role's topics)")
      ->check(CLI::ExistingDirectory);
  cmd->callback([common, launch, &log_level, &exit_code]() {
    const core::Scenario s = config::load_scenario(common->scenario, common->seed);
    launch->scenario = common->scenario;
    launch->seed = common->seed;
    launch->out_dir = common->out_dir(s);
    launch->plots = common->plots;
    launch->log_level = log_level;
    exit_code = deploy::launch_local(*launch, s);
  });
}

}  // namespace otaform::cli
