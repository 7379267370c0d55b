#include "cli/inject_command.h"

#include <fmt/format.h>
#include <signal.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <vector>

#include "config/channel_command.h"
#include "config/json_file.h"
#include "config/scenario_error.h"
#include "runtime/channel_command_client.h"
#include "runtime/dds_options.h"
#include "runtime/exit_codes.h"
#include "runtime/process_options.h"

namespace otaform::cli {
namespace {

struct InjectOptions {
  std::string event;
  std::string file;
  std::string deployment;
  std::optional<int> domain;
  std::string transport;
  double timeout_s = 10;
  bool json = false;
  std::string security;
  std::string identity = "inject";
  std::vector<std::string> peers;
  std::vector<std::string> discovery_servers;
  std::optional<idl::DeploymentId> deployment_id;
};

/// --file FILE: a regular file of at most a channel command's size (docs/limits.md). Checked as
/// an option (exit 64) before anything joins the domain: a FIFO would block the read, /dev/zero
/// would never end it.
std::string command_file_error(const std::string& path) {
  const std::string why = config::regular_file_error(path, config::kMaxCommandBytes);
  return why.empty() ? why : "--file = " + config::error_value_text(path) + ", " + why;
}

std::string read_command_file(const std::string& path) {
  try {
    return config::read_regular_file(path, config::kMaxCommandBytes);
  } catch (const config::ScenarioError& e) {  // replaced since the option's check
    throw CLI::ValidationError("--file", e.what());
  }
}

/// Largest DIR/deployment.json read (the launcher writes a few hundred bytes).
constexpr std::size_t kMaxDeploymentRecordBytes = std::size_t{1} << 20;

/// DIR/deployment.json through the checked reader: a FIFO or /dev/zero in its place, a record
/// nested 100000 deep or with a field twice is refused naming the file, like a missing one.
nlohmann::json read_deployment_record(const std::string& dir, const std::string& file) {
  if (const std::string why = config::regular_file_error(file, kMaxDeploymentRecordBytes);
      !why.empty()) {
    throw std::runtime_error("--deployment " + dir + ": " + file + ": " + why +
                             " (expected the --out directory of a running `otaform run`)");
  }
  try {
    return config::read_json_file(file, kMaxDeploymentRecordBytes);
  } catch (const config::ScenarioError& e) {
    throw std::runtime_error("--deployment " + dir + ": " + e.what());
  }
}

/// `record[key]` when it is a string (absent: ""), else refused naming the field.
std::string record_string(const nlohmann::json& record, const char* key, const std::string& file) {
  if (!record.contains(key)) return "";
  if (!record[key].is_string()) {
    throw std::runtime_error(file + ": " + key + " = " + config::error_value_text(record[key]) +
                             ", expected a string");
  }
  return record[key].get<std::string>();
}

/// Domain, transport and deployment id: --domain / --transport / --deployment-id win over
/// DIR/deployment.json, then $OTAFORM_DOMAIN; the transport defaults to shm, what `otaform run`
/// uses; without an id the one deployment with a channel service on the domain is found.
void resolve_target(const InjectOptions& opt, runtime::CommandRequest& req) {
  std::optional<int> domain = opt.domain;
  req.deployment = opt.deployment_id;
  req.security_dir = opt.security;
  req.identity = opt.identity;
  req.peers = opt.peers;
  req.discovery_servers = opt.discovery_servers;
  std::string transport = opt.transport;
  if (!opt.deployment.empty()) {
    const std::string file = opt.deployment + "/deployment.json";
    const nlohmann::json record = read_deployment_record(opt.deployment, file);
    if (!record.is_object() || !record.contains("domain") ||
        !record["domain"].is_number_integer()) {
      throw std::runtime_error(file + ": expected {\"domain\": D, \"transport\": ...}");
    }
    // Read at full width: a domain of 2^32 is no domain 0.
    try {
      config::checked_integer(record["domain"], config::JsonPath("domain"), 0, idl::kMaxDomain,
                              "expected a DDS domain id 0.." + std::to_string(idl::kMaxDomain));
    } catch (const config::ScenarioError& e) {
      throw std::runtime_error(file + ": " + e.what());
    }
    // A record of a deployment on this host whose launcher is gone: say so now, not after
    // waiting out the timeout for a channel service that cannot answer.
    const bool has_pid = record.contains("launcher_pid") &&
                         record["launcher_pid"].is_number_integer() &&
                         record["launcher_pid"].get<long long>() > 0 &&
                         record["launcher_pid"].get<long long>() <= INT32_MAX;
    const long launcher = has_pid ? static_cast<long>(record["launcher_pid"].get<long long>()) : 0;
    if (launcher > 0 && record_string(record, "host", file) == runtime::host_name() &&
        ::kill(static_cast<pid_t>(launcher), 0) != 0 && errno == ESRCH) {
      throw std::runtime_error("--deployment " + opt.deployment +
                               ": that deployment has ended (its launcher, pid " +
                               std::to_string(launcher) + ", is gone)");
    }
    if (!domain) domain = record["domain"].get<int>();
    if (!req.deployment && record.contains("deployment_id")) {
      const auto& id = record["deployment_id"];
      if (!id.is_string()) throw std::runtime_error(file + ": deployment_id is not a string");
      try {
        req.deployment = idl::parse_deployment_id(id.get<std::string>(), file + ": deployment_id");
      } catch (const std::invalid_argument& e) {
        throw std::runtime_error(e.what());
      }
    }
    if (transport.empty()) transport = record_string(record, "transport", file);
    if (req.security_dir.empty()) req.security_dir = record_string(record, "security", file);
    if (req.peers.empty() && record.contains("peers") && record["peers"].is_array()) {
      for (const auto& peer : record["peers"]) {
        if (peer.is_string()) req.peers.push_back(peer.get<std::string>());
      }
    }
    // The discovery servers the launcher's host reaches (a record without them: multicast).
    const nlohmann::json discovery =
        record.contains("discovery") ? record["discovery"] : nlohmann::json::object();
    if (req.discovery_servers.empty() && req.peers.empty() && discovery.is_object() &&
        discovery.contains("servers") && discovery["servers"].is_array()) {
      for (const auto& server : discovery["servers"]) {
        if (server.is_string()) req.discovery_servers.push_back(server.get<std::string>());
      }
    }
  }
  if (!domain) domain = runtime::resolve_domain(std::nullopt);
  runtime::check_profiles_file();
  if (!domain) {
    throw CLI::RequiredError(
        "which deployment? give --deployment DIR (the --out of `otaform run`) or --domain D (or "
        "$OTAFORM_DOMAIN)",
        CLI::ExitCodes::RequiredError);
  }
  req.domain = *domain;
  req.transport = idl::parse_transport(transport.empty() ? "shm" : transport);
}

/// "; on the domain: the channel of deployment 00c0ffee00c0ffee (pid 42 on host h), ...".
std::string channels_seen(const runtime::CommandResult& r, const char* lead) {
  std::string text;
  for (const idl::PeerIdentity& c : r.other_channels) {
    text += (text.empty() ? lead : ", ") + std::string("the channel of deployment ") +
            idl::deployment_id_hex(c.deployment) + " (pid " + std::to_string(c.pid) + " on host " +
            c.host + ")";
  }
  return text;
}

int report(const InjectOptions& opt, const runtime::CommandRequest& req,
           const runtime::CommandResult& r) {
  using runtime::CommandStatus;
  const std::string which =
      req.deployment ? " of deployment " + idl::deployment_id_hex(*req.deployment) : "";
  if (opt.json) {
    nlohmann::json j = {{"issuer", r.issuer},
                        {"domain", req.domain},
                        {"deployment", idl::deployment_id_hex(r.deployment)}};
    switch (r.status) {
      case CommandStatus::kAccepted:
      case CommandStatus::kRefused:
        j["accepted"] = r.ack.accepted;
        j["run"] = r.ack.run;
        if (r.ack.accepted) {
          j["applied_round"] = r.ack.applied_round;
          j["applied_t"] = r.ack.applied_t;
          j["event"] = nlohmann::json::parse(r.ack.event, nullptr, false);
        } else {
          j["reason"] = r.ack.reason;
        }
        break;
      case CommandStatus::kNoChannel:
        j["error"] = "no channel service";
        break;
      case CommandStatus::kNoAnswer:
        j["error"] = "no answer";
        break;
      case CommandStatus::kAmbiguous:
        j["error"] = "several deployments";
        j.erase("deployment");
        break;
    }
    std::printf("%s\n", j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace).c_str());
  }
  switch (r.status) {
    case CommandStatus::kAccepted:
      if (!opt.json) {
        std::printf("accepted: takes effect in run %u from round %u (t = %g s): %s\n", r.ack.run,
                    r.ack.applied_round, r.ack.applied_t, r.ack.event.c_str());
      }
      return runtime::kExitOk;
    case CommandStatus::kRefused:
      std::fprintf(stderr, "otaform inject: refused by the channel service: %s\n",
                   r.ack.reason.c_str());
      return runtime::kExitFailed;
    case CommandStatus::kNoChannel:
      std::fprintf(stderr,
                   "otaform inject: no channel service%s on DDS domain %d (transport %s) within "
                   "%g s: is the deployment running, on this domain and transport?%s\n",
                   which.c_str(), req.domain, idl::transport_name(req.transport), opt.timeout_s,
                   channels_seen(r, " On the domain: ").c_str());
      return runtime::kExitRefused;
    case CommandStatus::kNoAnswer:
      std::fprintf(stderr,
                   "otaform inject: the channel service%s on domain %d did not answer within "
                   "%g s\n",
                   which.c_str(), req.domain, opt.timeout_s);
      return runtime::kExitRefused;
    case CommandStatus::kAmbiguous:
      std::fprintf(stderr,
                   "otaform inject: several deployments have a channel service on DDS domain %d: "
                   "%s; give --deployment DIR (the --out of the one meant) or --deployment-id\n",
                   req.domain, channels_seen(r, "").c_str());
      return runtime::kExitRefused;
  }
  return runtime::kExitFailed;
}

}  // namespace

void add_inject_command(CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<InjectOptions>();
  CLI::App* cmd = app.add_subcommand(
      "inject",
      "Change the channel of a running deployment: send one channel event (a timeline entry, "
      "e.g. '{\"coefficients\": {\"kind\": \"rayleigh\"}}') to its channel service, which "
      "applies it at the next round boundary (or the \"round\"/\"time\" it names) and answers");
  auto* event = cmd->add_option("event", opt->event,
                                "The event as JSON: topology, coefficients, impairments, leave, "
                                "join; optional round or time (docs/channels.md)");
  auto* file = cmd->add_option("--file", opt->file,
                               "Read the event from a JSON file instead (a regular file of at "
                               "most 64 KiB)")
                   ->check(CLI::ExistingFile)
                   ->check(CLI::Validator(command_file_error, "FILE"));
  event->excludes(file);
  cmd->add_option("--deployment", opt->deployment,
                  "Output directory of the running `otaform run` (its deployment.json names the "
                  "deployment id, domain and transport)")
      ->check(CLI::ExistingDirectory);
  runtime::add_domain_option(*cmd, opt->domain, "default: from --deployment, else $OTAFORM_DOMAIN");
  runtime::add_transport_option(
      *cmd, opt->transport, {idl::kTransports.begin(), idl::kTransports.end()},
      "shm, udp_loopback, udp or default (default: from --deployment, else shm)");
  cmd->add_option(
         "--timeout", opt->timeout_s,
         "Seconds for each step: to find the deployment (without an id), to find its channel "
         "service, and again for its answer")
      ->check(CLI::Validator([](std::string& v) { return runtime::seconds_error("--timeout", v); },
                             "SECONDS"));
  cmd->add_flag("--json", opt->json, "Print the answer as one JSON object");
  cmd->add_option("--security", opt->security,
                  "DDS Security directory (default: from --deployment, else "
                  "$OTAFORM_SECURITY_DIR, else none)")
      ->check(CLI::ExistingDirectory);
  runtime::add_peers_option(*cmd, opt->peers,
                            "Transport udp: unicast discovery peers, comma-separated (default: "
                            "from --deployment, else $OTAFORM_PEERS, else multicast)");
  runtime::add_discovery_server_option(
      *cmd, opt->discovery_servers,
      "Discovery-server client of these ADDR:PORT, comma-separated (default: from "
      "--deployment, else $ROS_DISCOVERY_SERVER, else multicast or --peers)");
  cmd->add_option("--identity", opt->identity, "Identity in the security directory")
      ->capture_default_str();
  runtime::add_deployment_id_option(
      *cmd, opt->deployment_id,
      "The deployment whose channel service gets the event (default: from --deployment, else "
      "the one deployment with a channel service on the domain)");
  cmd->callback([opt, &exit_code]() {
    if (opt->event.empty() && opt->file.empty()) {
      throw CLI::RequiredError("an event (JSON argument) or --file");
    }
    runtime::CommandRequest req;
    resolve_target(*opt, req);
    req.body = opt->file.empty() ? opt->event : read_command_file(opt->file);
    req.timeout = std::chrono::milliseconds(static_cast<long>(opt->timeout_s * 1000));
    spdlog::debug("inject: domain {}, transport {}, deployment {}: {}", req.domain,
                  idl::transport_name(req.transport),
                  req.deployment ? idl::deployment_id_hex(*req.deployment) : "to be found",
                  req.body);
    exit_code = report(*opt, req, runtime::send_channel_command(req));
  });
}

}  // namespace otaform::cli
