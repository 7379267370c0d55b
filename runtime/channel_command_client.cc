#include "runtime/channel_command_client.h"

#include <unistd.h>

#include "idl/participant.h"
#include "runtime/inbox.h"
#include "runtime/process_options.h"

namespace otaform::runtime {
namespace {

std::string default_issuer() { return host_name() + "/inject-" + std::to_string(getpid()); }

}  // namespace

CommandResult send_channel_command(const CommandRequest& req) {
  CommandResult result;
  result.issuer = req.issuer.empty() ? default_issuer() : req.issuer;
  idl::ParticipantOptions options;
  options.name = result.issuer;
  options.role = "inject";
  options.domain = req.domain;
  options.transport = req.transport;
  if (!req.security_dir.empty()) options.security_dir = req.security_dir;
  if (!req.peers.empty()) options.peers = req.peers;
  options.security_identity = req.identity;
  idl::Participant node(options);
  Inbox<idl::ChannelCommandAckMsg> answers;
  node.create_reader<idl::ChannelCommandAckMsg>(
      [&answers](const idl::ChannelCommandAckMsg& ack) { answers.push(ack); });
  auto& writer = node.create_writer<idl::ChannelCommandMsg>();
  const auto deadline = std::chrono::steady_clock::now() + req.timeout;
  if (!writer.wait_for_readers(1, req.timeout)) return result;  // kNoChannel

  idl::ChannelCommandMsg command;
  command.issuer = result.issuer;
  command.seq = req.seq;
  command.body = req.body;
  writer.write(command);
  result.status = CommandStatus::kNoAnswer;
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) return result;
    auto ack = answers.pop_for(left);
    // Acks are transient-local: other issuers' (and earlier) answers arrive too.
    if (!ack || ack->issuer != command.issuer || ack->seq != command.seq) continue;
    result.ack = *ack;
    result.status = ack->accepted ? CommandStatus::kAccepted : CommandStatus::kRefused;
    return result;
  }
}

}  // namespace otaform::runtime
