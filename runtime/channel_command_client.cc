#include "runtime/channel_command_client.h"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <memory>
#include <thread>

#include "idl/participant.h"
#include "runtime/channel_scout.h"
#include "runtime/inbox.h"
#include "runtime/process_options.h"
#include "runtime/secured_join.h"

namespace otaform::runtime {
namespace {

using Clock = std::chrono::steady_clock;

std::string default_issuer() { return host_name() + "/inject-" + std::to_string(getpid()); }

idl::ParticipantOptions client_options(const CommandRequest& req, const std::string& issuer,
                                       idl::DeploymentId deployment) {
  idl::ParticipantOptions options;
  options.name = issuer;
  options.role = idl::kRoleInject;
  options.domain = req.domain;
  // Over shm the channel's late joiners' door (UDP loopback): no shared-memory participant id.
  options.transport = idl::late_joiner_transport(req.transport);
  options.deployment = deployment;
  // Not the participant id of a process that was killed (the others still hold its ports).
  options.fresh_participant_id = true;
  if (!req.security_dir.empty()) options.security_dir = req.security_dir;
  if (!req.peers.empty()) options.peers = req.peers;
  if (!req.discovery_servers.empty()) options.discovery_servers = req.discovery_servers;
  options.security_identity = req.identity;
  return options;
}

/// The channel services on the domain that node sees, of every deployment but `except`.
std::vector<idl::PeerIdentity> channels(const idl::Participant& node,
                                        std::optional<idl::DeploymentId> except) {
  std::vector<idl::PeerIdentity> found;
  for (const idl::PeerIdentity& p : node.peers()) {
    if (p.role == idl::kRoleChannel && p.deployment != except) found.push_back(p);
  }
  std::sort(found.begin(), found.end(), idl::joined_before);
  return found;
}

/// No deployment given: who has a channel service on the domain? A participant of no deployment
/// (an id of its own: none of its endpoints would match anyone's) watches discovery until it is
/// quiet (runtime/channel_scout.h) or the deadline passes.
std::vector<idl::PeerIdentity> scout_channels(const CommandRequest& req, const std::string& issuer,
                                              Clock::time_point deadline) {
  idl::Participant scout(client_options(req, issuer, idl::random_deployment_id()));
  ChannelScout watch;
  while (!watch.settled(scout.peers(), Clock::now()) && Clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  for (idl::DeploymentId d : watch.without_channel()) {
    spdlog::debug("deployment {} is on the domain without a channel service seen",
                  idl::deployment_id_hex(d));
  }
  return watch.channels();
}

}  // namespace

CommandResult send_channel_command(const CommandRequest& req) {
  CommandResult result;
  result.issuer = req.issuer.empty() ? default_issuer() : req.issuer;
  // The timeout is per step: finding the deployment (without an id), then its channel's answer.
  // One budget for both made a client without an id wait for two discoveries in the time one
  // used to take.
  auto deadline = Clock::now() + req.timeout;
  if (req.deployment) {
    result.deployment = *req.deployment;
  } else {
    const auto found = scout_channels(req, result.issuer, deadline);
    std::vector<idl::DeploymentId> ids;
    for (const auto& c : found) {
      if (std::find(ids.begin(), ids.end(), c.deployment) == ids.end()) ids.push_back(c.deployment);
    }
    if (ids.size() != 1) {
      result.status = ids.empty() ? CommandStatus::kNoChannel : CommandStatus::kAmbiguous;
      result.other_channels = found;
      return result;
    }
    result.deployment = ids.front();
    deadline = Clock::now() + req.timeout;
  }
  const auto left = [&] {
    return std::max(std::chrono::milliseconds(0),
                    std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()));
  };
  // Fast DDS 2.9's PKI-DH handshake can stall for good between two participants (seen on a
  // loaded machine: a secured inject found no channel in 25 s), and a newcomer's first answer
  // can be lost (runtime/secured_join.h, kLateJoinAttempt; over shm, before the channel's door,
  // its shared-memory transport left newcomers unreached at times). A participant that has not
  // matched the channel within its attempt's window (late_join_window: 8 s, then 16, 32
  // secured; 3 s, then 6, 12 plain) leaves and a new one (a new GUID) joins, until the timeout.
  const bool secured = !req.security_dir.empty();
  Inbox<idl::ChannelCommandAckMsg> answers;
  std::unique_ptr<idl::Participant> node;
  idl::Writer<idl::ChannelCommandMsg>* writer = nullptr;
  for (int attempt = 1;; ++attempt) {
    node =
        std::make_unique<idl::Participant>(client_options(req, result.issuer, result.deployment));
    node->create_reader<idl::ChannelCommandAckMsg>(
        [&answers](const idl::ChannelCommandAckMsg& ack) { answers.push(ack); });
    writer = &node->create_writer<idl::ChannelCommandMsg>();
    const auto window = std::min(left(), late_join_window(secured, attempt));
    if (writer->wait_for_readers(1, window)) break;
    if (left().count() <= 0) {  // kNoChannel: name the channels that are there
      result.other_channels = channels(*node, result.deployment);
      return result;
    }
    spdlog::info("no channel service matched within {} s (attempt {}): joining again",
                 window.count() / 1000.0, attempt);
  }

  idl::ChannelCommandMsg command;
  command.issuer = result.issuer;
  command.seq = req.seq;
  command.body = req.body;
  writer->write(command);
  result.status = CommandStatus::kNoAnswer;
  for (;;) {
    if (left().count() <= 0) return result;
    auto ack = answers.pop_for(left());
    // Acks are transient-local: other issuers' (and earlier) answers arrive too.
    if (!ack || ack->issuer != command.issuer || ack->seq != command.seq) continue;
    result.ack = *ack;
    result.status = ack->accepted ? CommandStatus::kAccepted : CommandStatus::kRefused;
    return result;
  }
}

}  // namespace otaform::runtime
