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
  runtime::add_deployment_id_option(
      cmd, launch.deployment_id,
      "Give the deployment this id (1 to 16 hex digits) instead of the default (otaform run: a "
      "random one per launch; otaform host: one derived from the scenario hash and the domain, "
      "the same on every host): to run it beside another deployment on the same DDS domain on "
      "purpose (neither sees the other's samples), or to join hand-started processes");
}

core::Scenario prepare_launch(const CommonOptions& common, const std::string& log_level,
                              deploy::LaunchOptions& launch) {
  if (const std::string why = launch.clock.conflict(); !why.empty()) {
    throw CLI::ValidationError(why);
  }
  core::Scenario s = config::load_scenario(common.scenario, common.seed);
  launch.scenario = common.scenario;
  launch.seed = common.seed;
  launch.out_dir = common.out_dir(s);
  launch.plots = common.plots;
  launch.mcap = common.mcap;
  launch.log_level = log_level;
  // An id the user gave says the domain may be shared on purpose (docs/runtime.md).
  launch.share_domain = launch.deployment_id.has_value();
  return s;
}

}  // namespace otaform::cli
