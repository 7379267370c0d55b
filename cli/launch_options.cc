#include "cli/launch_options.h"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <spdlog/spdlog.h>

#include <cstdlib>
#include <optional>
#include <stdexcept>

#include "config/scenario_loader.h"
#include "deploy/role_set.h"
#include "idl/participant_options.h"
#include "output/live_server.h"
#include "runtime/dds_options.h"
#include "runtime/process_options.h"
#include "runtime/ros2_options.h"

namespace otaform::cli {

void add_launch_options(CLI::App& cmd, deploy::LaunchOptions& launch, std::string& odometry_ids) {
  launch.clock.add_to(cmd);
  CLI::Option* ros2 = launch.ros2.add_to(cmd);
  cmd.add_option("--ros2-odometry", odometry_ids,
                 "These agents drive ROS 2 robots (ids and ranges, e.g. 0-2,5): each takes its "
                 "position from the robot's nav_msgs/Odometry on rt/NAMESPACE/agent_<i>/odom and "
                 "sends it its law's velocity commands on .../cmd_vel (geometry_msgs/Twist) "
                 "instead of integrating its model (docs/ros2.md)")
      ->type_name("IDS")
      ->needs(ros2);
  launch.ros2.add_odometry_to(cmd, ros2);
  cmd.add_option("--security", launch.security_dir,
                 "DDS Security: the directory of `otaform security init` (every process "
                 "authenticates with its own identity and may use only its role's topics)")
      ->check(CLI::ExistingDirectory);
  runtime::add_discovery_server_option(
      cmd, launch.discovery_servers,
      "Discover through discovery servers instead of multicast: ADDR:PORT, "
      "comma-separated (entry i is server id i, e.g. `fastdds discovery -i 0 -l ADDR "
      "-p PORT`); a first entry 0.0.0.0:PORT makes this host's orchestrator the "
      "server on PORT (default: $ROS_DISCOVERY_SERVER when set, else multicast)");
  cmd.add_option("--agents-per-process", launch.agents_per_process,
                 "Agents per agent process, K >= 1 (default 1: one process per agent): the agents "
                 "in groups of K, each group one otaform-agent --ids process with one DDS "
                 "participant (results are the same whatever K is); not with --security")
      ->check(CLI::Range(1, 65535));
  cmd.add_option("--start-gap", launch.start_gap_ms,
                 "Milliseconds between two process starts on this host, 0 to 10000 (default: 40 "
                 "from 64 agent processes on, else 0; at least 100 with --security): starting "
                 "many processes at once on a few cores slows their discovery")
      ->check(CLI::Range(0, 10000));
  runtime::add_deployment_id_option(
      cmd, launch.deployment_id,
      "Give the deployment this id (1 to 16 hex digits) instead of the default (otaform run: a "
      "random one per launch; otaform host: one derived from the scenario hash and the domain, "
      "the same on every host): to run it beside another deployment on the same DDS domain on "
      "purpose (neither sees the other's samples), or to join hand-started processes");
}

void prepare_discovery(deploy::LaunchOptions& launch) {
  std::optional<std::vector<std::string>> ros;
  try {
    ros = idl::ros_discovery_server_from_env();
  } catch (const std::invalid_argument& e) {
    throw CLI::ValidationError(e.what());
  }
  if (ros) {
    if (!launch.peers.empty() ||
        (!launch.discovery_servers.empty() && launch.discovery_servers != *ros)) {
      throw CLI::ValidationError(
          "ROS_DISCOVERY_SERVER = '" + std::string(std::getenv("ROS_DISCOVERY_SERVER")) +
          "' with " + (launch.peers.empty() ? "--discovery-server" : "--peers") +
          ", expected one discovery setting: unset ROS_DISCOVERY_SERVER or drop the option");
    }
    spdlog::info("discovery: ROS_DISCOVERY_SERVER={} -> discovery server client of {}",
                 std::getenv("ROS_DISCOVERY_SERVER"), fmt::format("{}", fmt::join(*ros, ",")));
    launch.discovery_servers = *ros;
    // The processes get it as --discovery-server: Fast DDS must not apply it a second time.
    ::unsetenv("ROS_DISCOVERY_SERVER");
  }
  if (launch.discovery_servers.empty()) return;
  if (!launch.peers.empty()) {
    throw CLI::ValidationError("--peers",
                               "given with --discovery-server, expected one of them "
                               "(clients find every participant through the servers)");
  }
  if (launch.transport == "shm") {
    throw CLI::ValidationError("--discovery-server",
                               "given with --transport shm, expected --transport udp_loopback, "
                               "udp or default (a discovery server is reached over UDP)");
  }
  for (std::size_t i = 0; i < launch.discovery_servers.size(); ++i) {
    const auto at = idl::parse_discovery_server(launch.discovery_servers[i],
                                                "--discovery-server[" + std::to_string(i) + "]");
    if (at.host != "0.0.0.0") continue;
    if (i != 0 || !launch.roles.orchestrator()) {
      throw CLI::ValidationError(
          "--discovery-server[" + std::to_string(i) + "] = '" + launch.discovery_servers[i] +
          "': 0.0.0.0 means this host's orchestrator serves, expected it as the first entry "
          "(server id 0) on the host that runs the orchestrator, and the server's address on "
          "the other hosts");
    }
  }
}

void check_live_port(const deploy::LaunchOptions& launch) {
  if (!launch.roles.orchestrator()) {
    throw CLI::ValidationError("--live",
                               "given on a host without the orchestrator, expected it "
                               "on the host whose --roles include the orchestrator "
                               "(the live view is the orchestrator's)");
  }
  if (*launch.live == 0) return;  // any free port: nothing to collide with
  try {
    output::LiveServer::check_port(*launch.live);
  } catch (const output::LiveServerError& e) {
    throw CLI::ValidationError("--live", e.what());
  }
}

core::Scenario prepare_launch(const CommonOptions& common, const std::string& log_level,
                              deploy::LaunchOptions& launch, const std::string& odometry_ids) {
  if (const std::string why = launch.clock.conflict(); !why.empty()) {
    throw CLI::ValidationError(why);
  }
  prepare_discovery(launch);
  try {
    idl::dds_log_from_env();  // every process reads it: refused here, before any starts
  } catch (const std::invalid_argument& e) {
    throw CLI::ValidationError(e.what());
  }
  if (launch.agents_per_process > 1) {
    const std::string security =
        launch.security_dir.empty() ? idl::security_dir_from_env() : launch.security_dir.string();
    if (!security.empty()) {
      throw CLI::ValidationError(
          "--agents-per-process = " + std::to_string(launch.agents_per_process) +
          " with DDS Security (" + security +
          "): each agent authenticates as its own identity agent-<i>, and the channel and the "
          "orchestrator take an agent's broadcasts and reports only from that identity; expected "
          "--agents-per-process 1 under --security");
    }
  }
  if (launch.ros2.on()) {
    const bool given = launch.domain.has_value();
    launch.domain = launch.ros2.resolve(launch.domain, launch.security_dir.string());
    const char* source = given                        ? "--domain or $OTAFORM_DOMAIN"
                         : idl::ros_domain_from_env() ? "$ROS_DOMAIN_ID"
                                                      : "ROS 2's default";
    spdlog::info("ros2: topics under rt/{}/ on DDS domain {} ({}), the ROS 2 domain",
                 launch.ros2.ns, *launch.domain, source);
  }
  core::Scenario s = config::load_scenario(common.scenario, common.seed);
  if (!odometry_ids.empty()) {
    try {
      launch.ros2_odometry = deploy::RoleSet::parse("agents=" + odometry_ids)
                                 .agent_ids(static_cast<std::size_t>(core::max_agents(s)));
    } catch (const std::invalid_argument& e) {
      throw CLI::ValidationError("--ros2-odometry = '" + odometry_ids + "': " + e.what());
    }
    const std::string why = runtime::odometry_error(
        s, launch.ros2_odometry, launch.ros2, launch.clock.mode() == runtime::ClockMode::kDeadline);
    if (!why.empty()) throw CLI::ValidationError(why);
    if (launch.agents_per_process > 1) {
      throw CLI::ValidationError(
          "--agents-per-process = " + std::to_string(launch.agents_per_process) +
          " with --ros2-odometry " + odometry_ids +
          ": a process's agents are all on robots or none is; expected --agents-per-process 1 "
          "with robots");
    }
  }
  launch.scenario = common.scenario;
  launch.seed = common.seed;
  launch.out_dir = common.out_dir(s);
  if (launch.roles.orchestrator()) common.check_output_space(s, launch.out_dir, "run");
  launch.plots = common.plots;
  launch.mcap = common.mcap;
  launch.live = common.live;
  if (launch.live) check_live_port(launch);
  launch.log_level = log_level;
  if (const std::string why = deploy::process_count_error(launch, s); !why.empty()) {
    throw CLI::ValidationError(why);
  }
  // An id the user gave says the domain may be shared on purpose (docs/runtime.md).
  launch.share_domain = launch.deployment_id.has_value();
  return s;
}

}  // namespace otaform::cli
