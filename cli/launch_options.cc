#include "cli/launch_options.h"

#include "config/scenario_loader.h"
#include "runtime/process_options.h"

namespace otaform::cli {

void add_launch_options(CLI::App& cmd, deploy::LaunchOptions& launch) {
  cmd.add_option("--discovery-timeout", launch.discovery_timeout_s,
                 "Seconds to wait for every process")
      ->check(CLI::PositiveNumber);
  cmd.add_option("--round-timeout", launch.round_timeout_s,
                 "Seconds without progress before a run fails")
      ->check(CLI::PositiveNumber);
  cmd.add_option("--real-time-factor", launch.real_time_factor,
                 "Pace the sampling clock against the wall clock: t_k at start + t_k / factor "
                 "(1 = real time; default 0 = lockstep, as fast as rounds complete). Results "
                 "are the same; pacing leaves time to watch or inject")
      ->check(CLI::Validator(
          [](std::string& v) { return otaform::runtime::real_time_factor_error(v); }, "FACTOR"));
  cmd.add_option("--security", launch.security_dir,
                 "DDS Security: the directory of `otaform security init` (every process "
                 "authenticates with its own identity and may use only its role's topics)")
      ->check(CLI::ExistingDirectory);
}

core::Scenario prepare_launch(const CommonOptions& common, const std::string& log_level,
                              deploy::LaunchOptions& launch) {
  core::Scenario s = config::load_scenario(common.scenario, common.seed);
  launch.scenario = common.scenario;
  launch.seed = common.seed;
  launch.out_dir = common.out_dir(s);
  launch.plots = common.plots;
  launch.log_level = log_level;
  return s;
}

}  // namespace otaform::cli
