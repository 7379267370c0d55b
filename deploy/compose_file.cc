#include "deploy/compose_file.h"

#include <algorithm>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <stdexcept>

namespace otaform::deploy {
namespace {

std::invalid_argument bad_hosts(const std::string& spec, const std::string& what) {
  return std::invalid_argument("--hosts = '" + spec + "': " + what);
}

/// "orchestrator,channel" -> "orchestrator-channel", "agents=0-2,5" -> "agents-0-2-5".
std::string service_name(const std::string& roles) {
  std::string name = roles;
  std::replace(name.begin(), name.end(), '=', '-');
  std::replace(name.begin(), name.end(), ',', '-');
  return name;
}

/// A YAML double-quoted scalar (JSON's string syntax is YAML's).
std::string quoted(const std::string& text) { return nlohmann::json(text).dump(); }

std::string bind_mount(const std::filesystem::path& source, const std::string& target,
                       const char* what, const char* mode) {
  const std::string s = source.string();
  if (!source.is_absolute() || s.find(':') != std::string::npos) {
    throw std::invalid_argument(std::string(what) + " = '" + s +
                                "': expected an absolute path without ':' (a bind mount source)");
  }
  return quoted(s + ":" + target + mode);
}

}  // namespace

std::vector<ComposeHost> parse_compose_hosts(const std::string& spec, std::size_t n) {
  if (spec.empty()) {
    throw bad_hosts(spec,
                    "no host, expected role sets separated by ';', e.g. "
                    "orchestrator,channel;agents=0-1;agents=2-3");
  }
  std::vector<ComposeHost> hosts;
  std::vector<int> agent_host(n, -1);
  int orchestrator_host = -1;
  int channel_host = -1;
  std::set<std::string> services;
  std::stringstream entries(spec);
  std::string roles;
  for (int i = 0; std::getline(entries, roles, ';'); ++i) {
    const std::string where = "hosts[" + std::to_string(i) + "] = '" + roles + "'";
    ComposeHost host{service_name(roles), RoleSet::everything()};
    std::vector<int> ids;
    try {
      host.roles = RoleSet::parse(roles);
      ids = host.roles.agent_ids(n);
    } catch (const std::invalid_argument& e) {
      std::string reason = e.what();
      const std::string prefix = "--roles = '" + roles + "': ";
      if (reason.rfind(prefix, 0) == 0) reason = reason.substr(prefix.size());
      throw bad_hosts(spec, where + ": " + reason);
    }
    const auto once = [&](bool runs, int& first, const std::string& what) {
      if (!runs) return;
      if (first >= 0) {
        throw bad_hosts(spec, where + ": " + what + " is also on hosts[" + std::to_string(first) +
                                  "], expected it on one host");
      }
      first = i;
    };
    once(host.roles.orchestrator(), orchestrator_host, "the orchestrator");
    once(host.roles.channel(), channel_host, "the channel service");
    for (int id : ids)
      once(true, agent_host[static_cast<std::size_t>(id)], "agent " + std::to_string(id));
    if (!services.insert(host.service).second) {
      throw bad_hosts(spec, where + ": service name '" + host.service +
                                "' is taken, expected distinct "
                                "role sets");
    }
    hosts.push_back(std::move(host));
  }
  if (spec.back() == ';')
    throw bad_hosts(spec, "ends with ';', expected a role set after each ';'");
  if (orchestrator_host < 0) throw bad_hosts(spec, "no host runs the orchestrator, expected one");
  if (channel_host < 0) throw bad_hosts(spec, "no host runs the channel service, expected one");
  for (std::size_t id = 0; id < n; ++id) {
    if (agent_host[id] < 0) {
      throw bad_hosts(spec, "no host runs agent " + std::to_string(id) +
                                ", expected every agent 0.." + std::to_string(n - 1) +
                                " of the scenario on one host");
    }
  }
  return hosts;
}

std::string compose_yaml(const std::vector<ComposeHost>& hosts, const ComposeOptions& options) {
  const std::string scenario_mount =
      bind_mount(options.scenario.parent_path(), "/scenario", "scenario folder", ":ro");
  const std::string out_mount = bind_mount(options.out, "/out", "--out", "");
  const std::string scenario = "/scenario/" + options.scenario.filename().string();
  std::string server;  // the orchestrator's service: the discovery server, if there is one
  for (const ComposeHost& host : hosts) {
    if (host.roles.orchestrator()) server = host.service;
  }
  std::ostringstream y;
  y << "# Written by otaform compose: one service per host of the deployment, each running\n"
       "# `otaform host` with its roles over transport udp on a private bridge network\n"
       "# (docs/deployment.md, \"Containers\"). Start: podman-compose -f FILE up (or docker\n"
       "# compose -f FILE up); the orchestrator's service writes the metrics into its folder of\n"
       "# the output directory, every service its processes' logs.\n"
       "services:\n";
  for (const ComposeHost& host : hosts) {
    std::vector<std::string> command = {"host",        scenario,
                                        "--roles",     host.roles.spec(),
                                        "--domain",    std::to_string(options.domain),
                                        "--transport", "udp",
                                        "--out",       "/out/" + host.service};
    if (options.discovery_server_port > 0) {
      const std::string port = std::to_string(options.discovery_server_port);
      command.push_back("--discovery-server");
      command.push_back((host.roles.orchestrator() ? std::string("0.0.0.0") : server) + ":" + port);
    }
    command.insert(command.end(), options.host_args.begin(), options.host_args.end());
    y << "  " << quoted(host.service) << ":\n"
      << "    image: " << quoted(options.image) << "\n"
      << "    command: [";
    for (std::size_t a = 0; a < command.size(); ++a) y << (a ? ", " : "") << quoted(command[a]);
    y << "]\n"
      << "    volumes:\n"
      << "      - " << scenario_mount << "\n"
      << "      - " << out_mount << "\n"
      << "    networks: [\"otaform\"]\n";
  }
  y << "networks:\n"
       "  otaform:\n"
       "    driver: bridge\n";
  return y.str();
}

}  // namespace otaform::deploy
