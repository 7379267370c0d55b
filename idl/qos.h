#pragma once
/// The QoS of every otaform topic and of the participant, chosen in one place (the reasons are in
/// qos.cc, next to each value). Writers and readers of a topic get matching settings from the
/// same TopicPlan, so they always match.

#include <chrono>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <optional>
#include <string>

#include "idl/participant_options.h"
#include "idl/topics.h"

namespace otaform::idl {

/// History and resource sizes of one topic for a swarm of n agents.
struct TopicPlan {
  bool keyed = false;
  int depth = 1;          ///< KEEP_LAST depth per instance (KEEP_ALL: samples per instance)
  int max_instances = 1;  ///< instances a reader or writer may hold
  /// KEEP_ALL: no sample is dropped; a writer whose history is full of samples not yet
  /// acknowledged waits (up to kKeepAllBlocking) for the readers to catch up.
  bool keep_all = false;
};

/// How long a KEEP_ALL writer waits for room in its history before write() fails.
inline constexpr int kKeepAllBlockingSeconds = 10;

/// n = swarm size, 1 <= n <= 65535.
TopicPlan topic_plan(Topic topic, int n);

/// Whether a reader of `topic` that matches late may see samples "lost" as a matter of course:
/// a command's answer is written while every `otaform inject` catches up on the ack writer's
/// history, which then drops its oldest sample under the reader (a gap it reports as lost). Each
/// inject needs only its own answer, and the channel answers a command sent again.
constexpr bool late_joiners_lose_history(Topic topic) {
  return topic == Topic::kChannelCommand || topic == Topic::kChannelCommandAck;
}

/// A topic's writer QoS: `base` (the default of the user's XML profile, if any) with what otaform
/// requires set over it (reliability, durability, history, resource limits, heartbeat period,
/// content-filter slots, data-sharing off on UDP transports; docs/runtime.md, "Fast DDS profiles").
eprosima::fastdds::dds::DataWriterQos writer_qos(
    Topic topic, int n, Transport transport,
    const eprosima::fastdds::dds::DataWriterQos& base =
        eprosima::fastdds::dds::DATAWRITER_QOS_DEFAULT);
eprosima::fastdds::dds::DataReaderQos reader_qos(
    Topic topic, int n, Transport transport,
    const eprosima::fastdds::dds::DataReaderQos& base =
        eprosima::fastdds::dds::DATAREADER_QOS_DEFAULT);
/// ROS 2's default QoS for the topics of idl/ros2_node.h (rmw's "default" profile): reliable,
/// volatile, keep-last 10, over `base`; data-sharing off on the UDP transports, as for every
/// topic. ROS 2 tools and another vendor's ROS 2 nodes match these.
inline constexpr int kRos2HistoryDepth = 10;
eprosima::fastdds::dds::DataWriterQos ros2_writer_qos(
    Transport transport, const eprosima::fastdds::dds::DataWriterQos& base =
                             eprosima::fastdds::dds::DATAWRITER_QOS_DEFAULT);
eprosima::fastdds::dds::DataReaderQos ros2_reader_qos(
    Transport transport, const eprosima::fastdds::dds::DataReaderQos& base =
                             eprosima::fastdds::dds::DATAREADER_QOS_DEFAULT);
/// The participant QoS Fast DDS would give a participant created with the defaults: that of the
/// user's default XML profile ($FASTRTPS_DEFAULT_PROFILES_FILE, or DEFAULT_FASTRTPS_PROFILES.xml
/// in the working directory), loaded here once, else Fast DDS's built-in default.
eprosima::fastdds::dds::DomainParticipantQos default_participant_qos();
/// `options` resolved (transport, peers and discovery servers set) over `base`. Throws
/// std::invalid_argument when transport udp finds no non-loopback IPv4 address, when peers are
/// given with another transport, peers with discovery servers, discovery servers with transport
/// shm, or when a peer or server is neither an IPv4 address nor a host name with one (after
/// waiting options.resolve_timeout for it).
eprosima::fastdds::dds::DomainParticipantQos participant_qos(
    const ParticipantOptions& options, const eprosima::fastdds::dds::DomainParticipantQos& base =
                                           eprosima::fastdds::dds::PARTICIPANT_QOS_DEFAULT);
/// Agent processes of a deployment from which on agents announce kAgentLeaseAtScale instead of
/// Fast DDS's 20 s lease. Each participant checks each remote one's lease on a timer of that
/// period; Fast DDS 2.9 asserts when such a check runs while the remote participant is being
/// removed (PDP.cpp:1140, `GUID_t::unknown() != remote_participant->m_guid`), which the
/// hundred-fold removals of a large deployment's teardown hit: 2 and 3 of 100 agent processes
/// aborted so in two consecutive runs at n = 100, none in 13 with agents announcing an hour
/// (tests/system/runtime_scale_test.cc; docs/limits.md). The orchestrator and the channel keep
/// 20 s: agents still notice within 20 s that either vanished (runtime/lifecycle.h). Below the
/// threshold (the fault and rejoin tests run at most a dozen agents) everything stays Fast DDS's:
/// there a killed agent's participant leaves the others' tables after 20 s, not an hour.
inline constexpr int kLongAgentLeaseProcesses = 32;
inline constexpr std::chrono::seconds kAgentLeaseAtScale{3600};
/// The number of agent processes of `options`' deployment: n over the agents a process hosts.
int agent_processes(const ParticipantOptions& options);
/// The GUID prefix of discovery server `id` (0..255): 44.53.<id>.5f.45.50.52.4f.53.49.4d.41.
std::string discovery_server_prefix(int id);

/// The last participant id that keeps a participant's ports within its domain's range.
inline constexpr int kMaxParticipantId = 119;
/// The first participant id >= `from` (<= kMaxParticipantId) of which neither unicast port of
/// domain `domain` (7410 + 250 domain + 2 id, and + 1) has a shared-memory port file in
/// `shm_dir`: no live process holds it and no killed one left it behind. nullopt: none left.
/// A process started in place of a killed one takes such an id (ParticipantOptions::
/// fresh_participant_id): Fast DDS 2.9 would give it the killed one's, whose port the others
/// still hold mapped, and then they never reach it (seen: a channel service started in place of a
/// killed one was not matched in 1 of 8 tries on one machine).
std::optional<int> unused_shm_participant_id(int domain, int from,
                                             const std::string& shm_dir = "/dev/shm");

}  // namespace otaform::idl
