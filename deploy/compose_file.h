#pragma once
/// A compose file (compose.yaml, for podman-compose and docker compose) that runs a deployment
/// as one container per host: `otaform compose SCENARIO --hosts "orchestrator,channel;agents=0-1;
/// agents=2-3"`. Each service runs `otaform host` with its role set over transport udp on one
/// private bridge network (multicast discovery, or a discovery server), with the scenario's folder
/// mounted read-only and the output folder bound from the machine that runs compose
/// (docs/deployment.md, "Containers").

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "deploy/role_set.h"

namespace otaform::deploy {

/// One host of the deployment: a compose service and the roles it runs.
struct ComposeHost {
  std::string service;  ///< "orchestrator-channel", "agents-0-1": the role set's spec, with '='
                        ///< and ',' as '-'
  RoleSet roles;
};

/// Parses --hosts: role sets (RoleSet::parse) separated by ';', for a scenario of n agents.
/// Together they must run the orchestrator once, the channel service once and each agent
/// 0..n-1 once. Throws std::invalid_argument naming the spec, the offending host
/// (hosts[i] = 'ROLES') and what was expected.
std::vector<ComposeHost> parse_compose_hosts(const std::string& spec, std::size_t n);

struct ComposeOptions {
  std::string image = "otaform:latest";
  std::filesystem::path scenario;  ///< absolute; its folder is mounted at /scenario, read-only
  std::filesystem::path out;       ///< absolute; mounted at /out, service S writes /out/S
  int domain = 0;
  std::vector<std::string> host_args;  ///< appended to every `otaform host` command
  /// > 0: discovery through a discovery server on this port instead of multicast: the
  /// orchestrator's service serves (--discovery-server 0.0.0.0:PORT), every other service is its
  /// client by service name (--discovery-server SERVICE:PORT, resolved once it exists).
  int discovery_server_port = 0;
};

/// The compose file's text. Throws std::invalid_argument when a path cannot be a bind mount
/// (relative, or with ':' in it).
std::string compose_yaml(const std::vector<ComposeHost>& hosts, const ComposeOptions& options);

}  // namespace otaform::deploy
