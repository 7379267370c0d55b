#pragma once
/// The message types of otaform, listed once. Every other list of them is derived from this one:
/// the Topic enum and topic names (idl/topics.h), the AllMessages tuple (idl/messages.h), the
/// generated wire type of each (idl/convert.h), and the explicit instantiations of Reader, Writer
/// and Participant's create_reader / create_writer (idl/*.h, idl/*.cc).
///
///   X(Msg, Wire, Topic, name): the plain struct idl::Msg (idl/messages.h), the generated type
///   wire::Wire (idl/otaform.idl), the enumerator Topic::Topic, the DDS topic name.
///
/// Append a new type at the end: Topic's values index the traffic counters, and the order here
/// is theirs. A type added here must also get its struct, its IDL type and its conversions; the
/// build fails until it has them.
#define OTAFORM_MESSAGE_TYPES(X)                                                                \
  X(TickMsg, Tick, kTick, "otaform/tick")                                                       \
  X(BroadcastMsg, Broadcast, kBroadcast, "otaform/broadcast")                                   \
  X(AggregateMsg, Aggregate, kAggregate, "otaform/aggregate")                                   \
  X(LinkMsg, LinkMessage, kLink, "otaform/link")                                                \
  X(ChannelReportMsg, ChannelReport, kChannelReport, "otaform/channel_report")                  \
  X(StatusMsg, Status, kStatus, "otaform/status")                                               \
  X(ControlMsg, Control, kControl, "otaform/control")                                           \
  X(AgentReportMsg, AgentReport, kAgentReport, "otaform/agent_report")                          \
  X(ChannelCommandMsg, ChannelCommand, kChannelCommand, "otaform/channel_command")              \
  X(ChannelCommandAckMsg, ChannelCommandAck, kChannelCommandAck, "otaform/channel_command_ack") \
  X(AgentRestoreMsg, AgentRestore, kAgentRestore, "otaform/agent_restore")                      \
  X(ChannelRestoreMsg, ChannelRestore, kChannelRestore, "otaform/channel_restore")
