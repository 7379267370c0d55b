#include "idl/qos.h"

#include <fastdds/rtps/attributes/ServerAttributes.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPFinder.h>
#include <fastrtps/utils/IPLocator.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstdint>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <filesystem>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "idl/messages.h"

namespace otaform::idl {
namespace dds = eprosima::fastdds::dds;

namespace {

// Lockstep keeps at most two rounds in flight per instance: an agent publishes Broadcast(k+1)
// only after its Aggregate(k), which the channel sends only once it holds every Broadcast(k).
// KEEP_LAST never drops the newest samples, so a depth of 8 rounds per instance leaves a
// 4x margin for repairs of lost samples (and the run-boundary pair: final Tick, Tick(run+1, 0)).
constexpr int kRoundDepth = 8;
// The orchestrator must get every report of every round, and under the deadline clock reports come
// in bursts: an agent or the channel that was stopped or starved catches up by sending one report
// per round it missed, and a fast clock outruns a loaded orchestrator. KEEP_LAST drops the oldest
// unacknowledged samples beyond any depth (a 256-deep history lost ChannelReport(0) at 1000x real
// time), so the report topics are KEEP_ALL: a writer 256 rounds ahead of the orchestrator waits
// for it. The ChannelReport's H_k (n * n doubles) caps its history at about 32 MB.
constexpr int kReportDepth = 256;
constexpr double kChannelReportHistoryBytes = 32.0 * 1024 * 1024;
// Statuses: only the latest state of a process matters; a few are kept so that a quick
// "ready" -> "failed" sequence reaches a late joiner in order.
constexpr int kStatusDepth = 4;
// Processes other than agents on the Status topic (channel, orchestrator, launcher, tools).
constexpr int kExtraProcesses = 16;
// Fast DDS default for writer-side content filtering: 32 filtered readers per writer.
constexpr int kDefaultReaderFilters = 32;
// How long a process opening another's shared-memory port waits for that port's listener to
// answer its health check before it takes the port for dead (Fast DDS's default: 1 s). A late
// joiner (otaform inject, a rejoining process) whose check came while the channel was stopped or
// starved for more than a second never matched the channel, not even after it went on, and
// neither did any joiner after it (tests/system/runtime_inject_test.cc,
// InjectIntoAStalledChannel: the channel stopped for 3 s). Beside a CPU hog, an inject failed
// that way in 2 of 5 suite runs. A port that is really dead (its process killed) costs a
// process that opens it this long, once.
constexpr std::uint32_t kShmHealthyCheckMs = 10'000;
// Reliable writers' heartbeat period (writer_qos says why).
const eprosima::fastrtps::Duration_t kHeartbeatPeriod(0, 50'000'000);

}  // namespace

TopicPlan topic_plan(Topic topic, int n) {
  switch (topic) {
    // Instance slots are first come, first served: a faulty or hostile participant that
    // publishes under unknown keys first would otherwise take the slot of a real agent, whose
    // samples the reader then rejects (found by the rogue-publisher system test). Headroom
    // keeps the real agents' slots; validate.h drops the unknown ids themselves.
    case Topic::kBroadcast:  // one instance per agent, one sample per instance per round
    case Topic::kAggregate:  // one instance per receiver, one sample per instance per round
      return {true, kRoundDepth, n + kExtraProcesses};
    case Topic::kAgentReport:
      return {true, kReportDepth, n + kExtraProcesses, true};
    case Topic::kChannelReport: {
      const double bytes = 8.0 * static_cast<double>(n) * static_cast<double>(n);
      const int fits = static_cast<int>(std::min(1e6, kChannelReportHistoryBytes / bytes));
      return {false, std::clamp(fits, 2 * kRoundDepth, kReportDepth), 1, true};
    }
    case Topic::kLink:  // keyed by receiver: up to n link messages per instance per round
      return {true, std::max(kRoundDepth, 4 * n), n + kExtraProcesses};
    case Topic::kStatus:
      return {true, kStatusDepth, n + kExtraProcesses};
    case Topic::kAgentRestore:  // one instance per agent, an answer per rejoin
      return {true, kStatusDepth, n + kExtraProcesses};
    case Topic::kChannelRestore:  // unkeyed: an answer per rejoin of the channel service
    case Topic::kTick:            // one writer, one sample per round (two at a run boundary)
    case Topic::kControl:
    // Commands and their answers: unkeyed, a handful per run; every reader takes each sample
    // as it arrives, the history only covers a reader that matches late.
    case Topic::kChannelCommand:
    case Topic::kChannelCommandAck:
      return {false, 2 * kRoundDepth, 1};
  }
  return {};
}

namespace {

// Resource limits consistent with the plan. The Fast DDS default, max_instances = 10, silently
// never delivers the 11th and later instance of a keyed topic: size it from n.
dds::ResourceLimitsQosPolicy resource_limits(const TopicPlan& plan) {
  dds::ResourceLimitsQosPolicy limits;
  limits.max_instances = plan.max_instances;
  limits.max_samples_per_instance = plan.depth;
  limits.max_samples = plan.max_instances * plan.depth;
  limits.allocated_samples = std::min(limits.max_samples, 100);
  return limits;
}

// Data-sharing (zero-copy between local processes) stays on Fast DDS's automatic choice,
// except when the caller asked for the UDP path, which must then really be taken.
template <class Qos>
void share_data_for(Transport transport, Qos& qos) {
  if (transport == Transport::kUdpLoopback || transport == Transport::kUdp) {
    qos.data_sharing().off();
  }
}

template <class Qos>
void apply_plan(const TopicPlan& plan, Transport transport, Qos& qos) {
  // Reliable: a lockstep round waits for every sample, a lost one must be repaired, not skipped.
  qos.reliability().kind = dds::RELIABLE_RELIABILITY_QOS;
  // Transient-local on every topic: a process that matches late (endpoint discovery finishes
  // after the Status handshake) still gets Tick(0), Broadcast(0), its Aggregate, a Control, and
  // the orchestrator sees every hello. Costs nothing in steady state: a reliable KEEP_LAST writer
  // keeps these samples in its history anyway. validate.h drops the stale rounds this replays.
  qos.durability().kind = dds::TRANSIENT_LOCAL_DURABILITY_QOS;
  qos.history().kind = plan.keep_all ? dds::KEEP_ALL_HISTORY_QOS : dds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = plan.depth;
  qos.resource_limits() = resource_limits(plan);
  share_data_for(transport, qos);
}

}  // namespace

dds::DataWriterQos writer_qos(Topic topic, int n, Transport transport,
                              const dds::DataWriterQos& base) {
  dds::DataWriterQos qos = base;
  apply_plan(topic_plan(topic, n), transport, qos);
  // Heartbeat period: the default 3 s means a sample lost together with its piggybacked
  // heartbeat (the last of a round: nothing follows it) stalls the round for 3 s. 50 ms bounds
  // that stall; heartbeats are a few dozen bytes per writer, so the idle cost stays negligible.
  qos.reliable_writer_qos().times.heartbeatPeriod = kHeartbeatPeriod;
  // Writer-side content filtering serves 32 filtered readers by default; the channel's Aggregate
  // and Link writers have one filtered reader per agent.
  qos.writer_resource_limits().reader_filters_allocation.maximum =
      static_cast<std::size_t>(std::max(kDefaultReaderFilters, n + kExtraProcesses));
  if (topic_plan(topic, n).keep_all) {
    qos.reliability().max_blocking_time =
        eprosima::fastrtps::Duration_t(kKeepAllBlockingSeconds, 0);
  }
  return qos;
}

dds::DataReaderQos reader_qos(Topic topic, int n, Transport transport,
                              const dds::DataReaderQos& base) {
  dds::DataReaderQos qos = base;
  TopicPlan plan = topic_plan(topic, n);
  if (late_joiners_lose_history(topic)) {
    // A reader that matches late (every `otaform inject`) gets the writer's whole history and
    // then the live samples, in either order: with the writer's depth, a full KEEP_LAST history
    // rejects each sample older than all it holds ("rejected by the samples limit" from the 17th
    // command of a deployment on). Room for both keeps the inject's own answer and the log quiet.
    plan.depth *= 2;
  }
  apply_plan(plan, transport, qos);
  return qos;
}

namespace {

// ROS 2's default profile over the plan's reliability, history and limits: volatile, so a
// subscriber that matches late gets no history (what ROS 2 tools and nodes expect).
template <class Qos>
void apply_ros2_defaults(Transport transport, Qos& qos) {
  apply_plan({false, kRos2HistoryDepth, 1}, transport, qos);
  qos.durability().kind = dds::VOLATILE_DURABILITY_QOS;
}

}  // namespace

dds::DataWriterQos ros2_writer_qos(Transport transport, const dds::DataWriterQos& base) {
  dds::DataWriterQos qos = base;
  apply_ros2_defaults(transport, qos);
  // As for otaform's own topics: a lost command or pose is repaired within 50 ms, not 3 s.
  qos.reliable_writer_qos().times.heartbeatPeriod = kHeartbeatPeriod;
  return qos;
}

dds::DataReaderQos ros2_reader_qos(Transport transport, const dds::DataReaderQos& base) {
  dds::DataReaderQos qos = base;
  apply_ros2_defaults(transport, qos);
  return qos;
}

namespace {

// Transport descriptors live in fastdds::rtps, locators and address helpers in fastrtps::rtps.
namespace rtps = eprosima::fastdds::rtps;
namespace net = eprosima::fastrtps::rtps;

/// Every non-loopback IPv4 address of this host (network namespace) on a running interface
/// (IFF_RUNNING, as Fast DDS's IPFinder reports them): transport udp's interfaces, fixed when the
/// participant is made.
std::vector<std::string> network_addresses() {
  std::vector<net::IPFinder::info_IP> found;
  net::IPFinder::getIPs(&found, false);
  std::vector<std::string> addresses;
  for (const auto& ip : found) {
    if (ip.type == net::IPFinder::IP4) addresses.push_back(ip.name);
  }
  if (addresses.empty()) {
    throw std::invalid_argument(
        "transport = 'udp': this host has no non-loopback IPv4 address on a running interface, "
        "expected at least one interface up, with carrier and an IPv4 address (on a single "
        "host use udp_loopback or shm)");
  }
  return addresses;
}

/// Announcements go to the peers' and this host's own well-known unicast ports (so that local
/// processes still find each other), one per participant id that a host may run: Fast DDS's
/// default range, 4, would miss every process after the fourth on a host.
void log_wait(const std::string& what) { spdlog::info("discovery: {}", what); }

void add_peers(const std::vector<std::string>& peers, int swarm_size,
               std::chrono::milliseconds resolve_timeout, rtps::UDPv4TransportDescriptor& udp,
               dds::DomainParticipantQos& qos) {
  udp.maxInitialPeersRange = static_cast<std::uint32_t>(swarm_size + kExtraProcesses);
  std::vector<std::string> addresses = udp.interfaceWhiteList;
  for (const std::string& address :
       resolve_hosts_waiting(peers, resolve_timeout, "peers", log_wait)) {
    if (std::find(addresses.begin(), addresses.end(), address) == addresses.end()) {
      addresses.push_back(address);
    }
  }
  for (const std::string& address : addresses) {
    net::Locator_t locator;
    net::IPLocator::setIPv4(locator, address);
    qos.wire_protocol().builtin.initialPeersList.push_back(locator);
  }
}

/// The addresses a server listening on `host` takes: 0.0.0.0 is every address of the transport.
std::vector<std::string> listening_addresses(const std::string& host, Transport transport) {
  if (host != "0.0.0.0") return {host};
  switch (transport) {
    case Transport::kUdpLoopback:
      return {"127.0.0.1"};
    case Transport::kUdp:
      return network_addresses();
    case Transport::kDefault:
    case Transport::kSharedMemory:
      break;
  }
  std::vector<std::string> all = {"127.0.0.1"};  // loopback and every interface's address
  std::vector<net::IPFinder::info_IP> found;
  net::IPFinder::getIPs(&found, false);
  for (const auto& ip : found) {
    if (ip.type == net::IPFinder::IP4) all.push_back(ip.name);
  }
  return all;
}

net::Locator_t udp_locator(const std::string& address, int port) {
  net::Locator_t locator;
  net::IPLocator::setIPv4(locator, address);
  locator.port = static_cast<std::uint32_t>(port);
  return locator;
}

net::GuidPrefix_t server_prefix(int id) {
  net::GuidPrefix_t prefix;
  rtps::get_server_client_default_guidPrefix(id, prefix);
  return prefix;
}

/// Discovery through servers instead of multicast or peers: SERVER (options.serve_discovery) or
/// CLIENT of options.discovery_servers.
void set_discovery(const ParticipantOptions& options, Transport transport,
                   dds::DomainParticipantQos& qos) {
  const std::vector<std::string> servers =
      options.discovery_servers.value_or(std::vector<std::string>{});
  if (servers.empty() && options.serve_discovery.empty()) return;
  if (transport == Transport::kSharedMemory) {
    throw std::invalid_argument(
        "discovery server given with transport = 'shm', expected transport udp_loopback, udp or "
        "default (a discovery server is reached over UDP)");
  }
  if (!options.peers.value_or(std::vector<std::string>{}).empty()) {
    throw std::invalid_argument(
        "peers given with discovery servers, expected one of them (a discovery-server client "
        "finds every participant through its servers)");
  }
  auto& builtin = qos.wire_protocol().builtin;
  builtin.initialPeersList.clear();
  builtin.discovery_config.m_DiscoveryServers.clear();
  if (!options.serve_discovery.empty()) {
    const DiscoveryServerAddress at =
        parse_discovery_server(options.serve_discovery, "serve_discovery");
    builtin.discovery_config.discoveryProtocol = net::DiscoveryProtocol_t::SERVER;
    qos.wire_protocol().prefix = server_prefix(0);
    builtin.metatrafficUnicastLocatorList.clear();
    for (const std::string& address : listening_addresses(at.host, transport)) {
      builtin.metatrafficUnicastLocatorList.push_back(udp_locator(address, at.port));
    }
    return;
  }
  std::vector<std::string> hosts;
  std::vector<int> ports;
  for (std::size_t i = 0; i < servers.size(); ++i) {
    const DiscoveryServerAddress at =
        parse_discovery_server(servers[i], "discovery_servers[" + std::to_string(i) + "]");
    if (at.host == "0.0.0.0") {
      throw std::invalid_argument("discovery_servers[" + std::to_string(i) + "] = '" + servers[i] +
                                  "': 0.0.0.0 is no address to reach a server at, expected the "
                                  "server's IPv4 address or host name");
    }
    hosts.push_back(at.host);
    ports.push_back(at.port);
  }
  const std::vector<std::string> addresses =
      resolve_hosts_waiting(hosts, options.resolve_timeout, "discovery servers", log_wait);
  builtin.discovery_config.discoveryProtocol = net::DiscoveryProtocol_t::CLIENT;
  for (std::size_t i = 0; i < addresses.size(); ++i) {
    rtps::RemoteServerAttributes server;
    server.guidPrefix = server_prefix(static_cast<int>(i));
    server.metatrafficUnicastLocatorList.push_back(udp_locator(addresses[i], ports[i]));
    builtin.discovery_config.m_DiscoveryServers.push_back(server);
  }
}

}  // namespace

int agent_processes(const ParticipantOptions& options) {
  const int hosted = std::max<int>(1, static_cast<int>(options.agents.size()));
  return (std::max(options.swarm_size, 1) + hosted - 1) / hosted;
}

std::string discovery_server_prefix(int id) {
  std::ostringstream text;
  text << server_prefix(id);
  return text.str();
}

std::string local_server_address(Transport transport) {
  if (transport == Transport::kUdp) return network_addresses().front();
  return "127.0.0.1";
}

dds::DomainParticipantQos default_participant_qos() {
  auto* factory = dds::DomainParticipantFactory::get_instance();
  // Fast DDS reads the profiles once per process; otaform's QoS then starts from the user's.
  factory->load_profiles();
  dds::DomainParticipantQos qos;
  factory->get_default_participant_qos(qos);
  return qos;
}

dds::DomainParticipantQos participant_qos(const ParticipantOptions& options,
                                          const dds::DomainParticipantQos& base) {
  const Transport transport = options.transport.value_or(Transport::kDefault);
  const std::vector<std::string> peers = options.peers.value_or(std::vector<std::string>{});
  if (!peers.empty() && transport != Transport::kUdp) {
    throw std::invalid_argument("peers given with transport = '" +
                                std::string(transport_name(transport)) +
                                "', expected transport udp (the only one that discovers "
                                "unicast peers)");
  }
  dds::DomainParticipantQos qos = base;
  qos.name(options.name);
  if (options.announcement_period) {
    const auto ns =
        std::chrono::duration_cast<std::chrono::nanoseconds>(*options.announcement_period).count();
    qos.wire_protocol().builtin.discovery_config.leaseDuration_announcementperiod =
        eprosima::fastrtps::Duration_t(static_cast<std::int32_t>(ns / 1000000000),
                                       static_cast<std::uint32_t>(ns % 1000000000));
  }
  // Agents of a large deployment announce a long lease (kLongAgentLeaseProcesses says why),
  // unless the user's profile chose one.
  auto& lease = qos.wire_protocol().builtin.discovery_config.leaseDuration;
  if (options.role == kRoleAgent && agent_processes(options) >= kLongAgentLeaseProcesses &&
      lease == dds::DomainParticipantQos().wire_protocol().builtin.discovery_config.leaseDuration) {
    lease =
        eprosima::fastrtps::Duration_t(static_cast<std::int32_t>(kAgentLeaseAtScale.count()), 0);
  }
  // One profile serves every process: a participant id or GUID prefix fixed there would be the
  // same for all of them. Fast DDS picks both per process (a server's prefix is set below).
  qos.wire_protocol().participant_id = -1;
  qos.wire_protocol().prefix = eprosima::fastrtps::rtps::GuidPrefix_t();
  // Each participant on a host takes the next free participant id (and its ports); Fast DDS gives
  // up after 100 tries, i.e. at ~100 participants per host and domain. One per agent: raise it.
  qos.wire_protocol().builtin.mutation_tries = 1000;
  switch (transport) {
    case Transport::kDefault:
      break;
    case Transport::kUdpLoopback: {
      auto udp = std::make_shared<rtps::UDPv4TransportDescriptor>();
      udp->interfaceWhiteList.emplace_back("127.0.0.1");
      qos.transport().use_builtin_transports = false;
      qos.transport().user_transports.push_back(udp);
      break;
    }
    case Transport::kSharedMemory: {
      auto shm = std::make_shared<rtps::SharedMemTransportDescriptor>();
      shm->healthy_check_timeout_ms(kShmHealthyCheckMs);
      qos.transport().use_builtin_transports = false;
      qos.transport().user_transports.push_back(shm);
      break;
    }
    case Transport::kUdp: {
      // No shared-memory descriptor at all: processes in two network namespaces (or containers)
      // that share /dev/shm would otherwise find each other's segments and skip the network.
      auto udp = std::make_shared<rtps::UDPv4TransportDescriptor>();
      udp->interfaceWhiteList = network_addresses();
      if (!peers.empty()) add_peers(peers, options.swarm_size, options.resolve_timeout, *udp, qos);
      qos.transport().use_builtin_transports = false;
      qos.transport().user_transports.push_back(udp);
      break;
    }
  }
  set_discovery(options, transport, qos);
  return qos;
}

std::optional<int> unused_shm_participant_id(int domain, int from, const std::string& shm_dir) {
  // Fast DDS's well-known ports (RTPS 2.x 9.6.1.1): PB 7400, DG 250, PG 2, d1 10, d3 11.
  const auto port_file = [&](int port) {
    return std::filesystem::path(shm_dir) / ("fastrtps_port" + std::to_string(port));
  };
  for (int id = std::max(from, 0); id <= kMaxParticipantId; ++id) {
    const int metatraffic = 7400 + 250 * domain + 10 + 2 * id;
    std::error_code ignored;
    if (!std::filesystem::exists(port_file(metatraffic), ignored) &&
        !std::filesystem::exists(port_file(metatraffic + 1), ignored)) {
      return id;
    }
  }
  return std::nullopt;
}

}  // namespace otaform::idl
