#include "cli/host_command.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli/common_options.h"
#include "cli/launch_options.h"
#include "deploy/local_launcher.h"
#include "deploy/role_set.h"
#include "idl/participant_options.h"
#include "runtime/dds_options.h"
#include "runtime/process_options.h"

namespace otaform::cli {
namespace {

struct HostOptions {
  std::string roles;
  std::vector<std::string> peers;
};

/// --domain, else $OTAFORM_DOMAIN: every host must name the same domain, so there is no default.
int required_domain(const std::optional<int>& domain) {
  if (const auto resolved = runtime::resolve_domain(domain)) return *resolved;
  throw CLI::RequiredError(
      "--domain (or $OTAFORM_DOMAIN) is required: every host of a deployment must join the same "
      "DDS domain, 0..232",
      CLI::ExitCodes::RequiredError);  // the two-argument form: the message as it is
}

}  // namespace

void add_host_command(CLI::App& app, const std::string& log_level, int& exit_code) {
  auto common = std::make_shared<CommonOptions>();
  auto host = std::make_shared<HostOptions>();
  auto launch = std::make_shared<deploy::LaunchOptions>();
  auto odometry_ids = std::make_shared<std::string>();
  launch->transport = "udp";
  launch->command = "host";
  CLI::App* cmd = app.add_subcommand(
      "host",
      "Run this host's part of a deployment over several hosts or containers: the roles given "
      "(orchestrator, channel service, agents), over a network transport. The host with the "
      "orchestrator writes the metrics; the others write their process logs");
  common->add_to(*cmd);
  cmd->add_option("--roles", host->roles,
                  "What this host runs, comma-separated: orchestrator, channel, agents (all) or "
                  "agents=IDS with ids and ranges (e.g. orchestrator,channel or agents=0-2,5)")
      ->required();
  runtime::add_domain_option(*cmd, launch->domain,
                             "the same on every host; default: $OTAFORM_DOMAIN");
  runtime::add_transport_option(
      *cmd, launch->transport,
      {idl::Transport::kUdp, idl::Transport::kDefault, idl::Transport::kSharedMemory,
       idl::Transport::kUdpLoopback},
      "udp (default: UDPv4 on every non-loopback interface, no shared memory), "
      "default (Fast DDS's built-ins), or shm / udp_loopback (one machine only)");
  runtime::add_peers_option(*cmd, host->peers,
                            "Transport udp: discover these hosts by unicast, comma-separated IPv4 "
                            "addresses or host names (default: $OTAFORM_PEERS, else multicast "
                            "discovery)");
  add_launch_options(*cmd, *launch, *odometry_ids);
  cmd->add_flag("--rejoin", launch->rejoin,
                "The agents (or channel service) of --roles come back into the run in progress in "
                "place of their lost processes: agents from the state each last reported, the "
                "channel at the first round it did not report (the deployment runs with "
                "--on-fault continue; docs/runtime.md, \"Lost agents\")");
  cmd->callback([common, host, launch, odometry_ids, &log_level, &exit_code]() {
    // Every option is checked before the launcher starts anything; the errors name the option.
    try {
      launch->roles = deploy::RoleSet::parse(host->roles);
    } catch (const std::invalid_argument& e) {
      throw CLI::ValidationError(e.what());
    }
    // Under --ros2 the ROS 2 domain ($ROS_DOMAIN_ID, else 0) is every host's default.
    launch->domain = launch->ros2.on() ? runtime::resolve_domain(launch->domain)
                                       : required_domain(launch->domain);
    runtime::check_profiles_file();
    if (launch->rejoin && launch->roles.orchestrator()) {
      throw CLI::ValidationError("--rejoin", "given with --roles " + host->roles +
                                                 ", expected agents=IDS or channel: the "
                                                 "orchestrator does not rejoin");
    }
    if (!host->peers.empty() && launch->transport != "udp") {
      throw CLI::ValidationError(
          "--peers", "given with --transport " + launch->transport + ", expected --transport udp");
    }
    try {
      std::string list;
      for (const auto& peer : host->peers) list += (list.empty() ? "" : ",") + peer;
      launch->peers = idl::parse_peers(list);
      // A typo fails here, before any process starts; a host that is not up yet (its name not
      // known yet) is waited for, up to the discovery timeout: hosts start in any order.
      idl::resolve_hosts_waiting(
          launch->peers,
          std::chrono::milliseconds(static_cast<long>(launch->clock.discovery_timeout_s * 1000)),
          "--peers", [](const std::string& what) { spdlog::info("host: {}", what); });
    } catch (const std::invalid_argument& e) {
      throw CLI::ValidationError("--peers", e.what());
    }
    const core::Scenario s = prepare_launch(*common, log_level, *launch, *odometry_ids);
    const auto n = static_cast<std::size_t>(core::max_agents(s));
    try {
      launch->roles.agent_ids(n);
    } catch (const std::invalid_argument& e) {
      throw CLI::ValidationError(e.what());
    }
    exit_code = deploy::launch_local(*launch, s);
  });
}

}  // namespace otaform::cli
