#include "cli/run_command.h"

#include <cstdlib>
#include <memory>

#include "cli/common_options.h"
#include "cli/launch_options.h"
#include "deploy/local_launcher.h"
#include "idl/deployment.h"
#include "runtime/dds_options.h"
#include "runtime/process_options.h"

namespace otaform::cli {

void add_run_command(CLI::App& app, const std::string& log_level, int& exit_code) {
  auto common = std::make_shared<CommonOptions>();
  auto launch = std::make_shared<deploy::LaunchOptions>();
  auto odometry_ids = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand(
      "run",
      "Run a scenario as a distributed deployment on this machine: orchestrator, channel "
      "service and one process per agent (or per --agents-per-process agents) over Fast DDS");
  common->add_to(*cmd);
  runtime::add_domain_option(*cmd, launch->domain, "default: $OTAFORM_DOMAIN, else from the pid");
  CLI::Option* transport = runtime::add_transport_option(
      *cmd, launch->transport, {idl::Transport::kSharedMemory, idl::Transport::kUdpLoopback},
      "shm (default; udp_loopback with --discovery-server) or udp_loopback: both stay on "
      "this host");
  add_launch_options(*cmd, *launch, *odometry_ids);
  cmd->callback([common, launch, odometry_ids, transport, &log_level, &exit_code]() {
    // A discovery server is reached over UDP: its natural transport on one machine.
    if (transport->count() == 0 &&
        (!launch->discovery_servers.empty() || std::getenv("ROS_DISCOVERY_SERVER") != nullptr)) {
      launch->transport = "udp_loopback";
    }
    // Unset: the launcher picks one (under --ros2: $ROS_DOMAIN_ID, else ROS 2's default 0).
    launch->domain = runtime::resolve_domain(launch->domain);
    runtime::check_profiles_file();
    const core::Scenario s = prepare_launch(*common, log_level, *launch, *odometry_ids);
    // A fresh deployment per launch: two runs on one domain never take each other's samples.
    if (!launch->deployment_id) launch->deployment_id = idl::random_deployment_id();
    exit_code = deploy::launch_local(*launch, s);
  });
}

}  // namespace otaform::cli
