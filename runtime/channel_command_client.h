#pragma once
/// The client side of channel commands (otaform inject): joins a running deployment's DDS
/// domain, sends one command to its channel service and waits for the answer.
///
///   runtime::CommandRequest req;
///   req.domain = 42, req.body = R"({"coefficients": {"kind": "rayleigh"}})";
///   const runtime::CommandResult r = runtime::send_channel_command(req);
///   if (r.status == runtime::CommandStatus::kAccepted) use(r.ack.applied_round);

#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include "idl/deployment.h"
#include "idl/messages.h"
#include "idl/participant_options.h"

namespace otaform::runtime {

struct CommandRequest {
  int domain = 0;
  idl::Transport transport = idl::Transport::kSharedMemory;
  std::string body;    ///< one timeline event as JSON (config/channel_command.h)
  std::string issuer;  ///< empty: "<host>/inject-<pid>"
  std::uint32_t seq = 1;
  std::chrono::milliseconds timeout{
      10000};  ///< per step: finding the deployment (no id), then the channel and its answer
  std::string security_dir;                    ///< DDS Security directory; empty: none
  std::string identity = "inject";             ///< identity in security_dir
  std::vector<std::string> peers;              ///< transport udp: unicast discovery peers
  std::vector<std::string> discovery_servers;  ///< ADDR:PORT; empty: multicast or peers
  /// The deployment whose channel service gets the command (only its endpoints match). Unset:
  /// the one deployment with a channel service on the domain, found by discovery; none or
  /// several is an answer of its own (kNoChannel, kAmbiguous).
  std::optional<idl::DeploymentId> deployment;
};

enum class CommandStatus {
  kAccepted,   ///< ack.accepted: takes effect from ack.applied_round of run ack.run
  kRefused,    ///< ack.reason says why; nothing changed
  kNoChannel,  ///< no channel service matched within the timeout (wrong domain or transport?)
  kNoAnswer,   ///< the channel matched but did not answer within the timeout
  kAmbiguous,  ///< no deployment given and several have a channel service on the domain
};

struct CommandResult {
  CommandStatus status = CommandStatus::kNoChannel;
  idl::ChannelCommandAckMsg ack;     ///< valid for kAccepted and kRefused
  std::string issuer;                ///< the issuer the command went out under
  idl::DeploymentId deployment = 0;  ///< the deployment it went to (or looked for)
  /// The channel services of other deployments seen on the domain (kNoChannel: one of them may
  /// be the one meant; kAmbiguous: every candidate), joined order.
  std::vector<idl::PeerIdentity> other_channels;
};

/// Sends req.body and waits for its ack. Throws only what Participant throws at start-up.
CommandResult send_channel_command(const CommandRequest& req);

}  // namespace otaform::runtime
