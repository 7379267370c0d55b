#pragma once
/// The DDS options of every command and process that joins a domain (and the benchmarks), one
/// definition each: `--domain D` (one range, 0..idl::kMaxDomain), `--transport T` (names from
/// idl::kTransports), `--peers` and `--discovery-server` (checked as ADDR:PORT), all checked by
/// CLI11 before anything runs (a usage error, exit 64). Header-only: CLI11 and idl's constants.

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "idl/participant_options.h"

namespace otaform::runtime {

/// Checks a --discovery-server list (or --serve-discovery): empty when every entry is ADDR:PORT,
/// else "--discovery-server = 'x', expected ADDR:PORT (...)" (runtime/process_options.cc; the
/// benchmarks, which do not link otaform::runtime, do not take the option).
std::string discovery_server_error(const std::string& text, const std::string& option);

/// Adds --domain to `app` into `domain` (an int, or an optional one when the default is
/// resolved later); the help reads "DDS domain id 0..232 (<default_from>)".
template <typename T>
CLI::Option* add_domain_option(CLI::App& app, T& domain, const std::string& default_from) {
  return app
      .add_option("--domain", domain,
                  "DDS domain id 0.." + std::to_string(idl::kMaxDomain) + " (" + default_from + ")")
      ->check(CLI::Range(0, idl::kMaxDomain));
}

/// Adds --transport into `transport`, one of the names of `allowed` (idl::transport_name).
inline CLI::Option* add_transport_option(CLI::App& app, std::string& transport,
                                         const std::vector<idl::Transport>& allowed,
                                         const std::string& help) {
  std::vector<std::string> names;
  for (const idl::Transport t : allowed) names.emplace_back(idl::transport_name(t));
  return app.add_option("--transport", transport, help)->check(CLI::IsMember(names));
}

/// Adds --peers (comma-separated hosts of transport udp's unicast discovery).
inline CLI::Option* add_peers_option(CLI::App& app, std::vector<std::string>& peers,
                                     const std::string& help) {
  return app.add_option("--peers", peers, help)->delimiter(',');
}

/// Adds --discovery-server (comma-separated ADDR:PORT, entry i being server id i).
inline CLI::Option* add_discovery_server_option(CLI::App& app, std::vector<std::string>& servers,
                                                const std::string& help) {
  return app.add_option("--discovery-server", servers, help)
      ->delimiter(',')
      ->check(CLI::Validator(
          [](std::string& v) { return discovery_server_error(v, "--discovery-server"); },
          "ADDR:PORT"));
}

}  // namespace otaform::runtime
