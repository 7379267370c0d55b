#include "cli/launch_options.h"

#include "config/scenario_loader.h"
#include "runtime/process_options.h"

namespace otaform::cli {

void add_launch_options(CLI::App& cmd, deploy::LaunchOptions& launch) {
  launch.clock.add_to(cmd);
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
