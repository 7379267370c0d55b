#pragma once
/// How a process joins the otaform DDS domain: who it is, how large the swarm is (which sizes the
/// instance limits), which domain and which transports. Validated when the Participant is made.

#include <array>
#include <chrono>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "idl/deployment.h"

namespace otaform::idl {

/// Which transports the participant uses.
enum class Transport {
  kDefault,       ///< Fast DDS built-ins: shared memory between local processes, UDPv4 otherwise
  kUdpLoopback,   ///< UDPv4 on 127.0.0.1 only, data-sharing off: the network path, this host only
  kSharedMemory,  ///< shared memory only: this host only, no sockets
  /// UDPv4 on every non-loopback IPv4 interface, no shared memory, data-sharing off: the path
  /// that crosses a network between hosts, containers or network namespaces (which may share
  /// /dev/shm, so shared memory must not be on offer to take a shortcut)
  kUdp,
};

struct ParticipantOptions {
  std::string name;  ///< unique per process, e.g. "agent-3": participant and Status key
  std::string role;  ///< "agent", "channel" or "orchestrator" (see messages.h)
  int id = -1;       ///< agent id, -1 for the other roles
  /// The agents of a process that hosts several (otaform-agent --ids, ascending; id is then -1):
  /// in its identity, so that the others know whose Statuses it publishes (publish_status_as).
  /// Empty for one agent (name and id say which) and for the other roles.
  std::vector<int> agents;
  std::string scenario_hash;  ///< carried in this process's Status and identity
  /// The deployment this process belongs to (idl/deployment.h): its endpoints match only those of
  /// the same deployment. Unset: derived_deployment_id(scenario_hash, domain), the default that
  /// hand-started processes and `otaform host` agree on.
  std::optional<DeploymentId> deployment;
  int swarm_size = 1;  ///< n, 1 <= n <= 65535: sizes every per-agent resource limit
  /// DDS domain id, 0 <= d <= 232. Unset: $OTAFORM_DOMAIN, else 0.
  std::optional<int> domain;
  /// Unset: $OTAFORM_TRANSPORT ("default", "udp_loopback", "shm", "udp"), else kDefault.
  std::optional<Transport> transport;
  /// DDS Security directory (`otaform security init`). Unset: $OTAFORM_SECURITY_DIR, else none.
  /// Empty string: explicitly none.
  std::optional<std::string> security_dir;
  /// The identity to authenticate as in security_dir; empty: `name`.
  std::string security_identity;
  /// Unicast discovery peers (kUdp only): IPv4 addresses or host names of the deployment's hosts,
  /// to which participant announcements go instead of the multicast group. Unset: $OTAFORM_PEERS
  /// (comma-separated) when the transport is kUdp, else none (multicast discovery).
  std::optional<std::vector<std::string>> peers;
  /// Discovery-server clients: the participant announces itself only to these servers (entry i
  /// is server id i: GUID prefix 44.53.<i>.5f.45.50.52.4f.53.49.4d.41, what `fastdds discovery
  /// -i i` and an orchestrator serving use) instead of the multicast group or the peers; UDP
  /// transports only. Unset: $ROS_DISCOVERY_SERVER when it is set (Participant logs it once),
  /// else none. Entries "ADDR:PORT", ADDR an IPv4 address or host name.
  std::optional<std::vector<std::string>> discovery_servers;
  /// "ADDR:PORT": this participant is discovery server 0 (SERVER), listening on ADDR:PORT
  /// (0.0.0.0: every address of the transport). Empty: not a server.
  std::string serve_discovery;
  /// How long to wait for host names of peers and discovery servers to resolve (a host that is
  /// not up yet, or whose name the network does not know yet) before giving up.
  std::chrono::milliseconds resolve_timeout{30000};
  /// Take a participant id whose shared-memory ports no process holds or left behind
  /// (idl/qos.h: unused_shm_participant_id): for a process started in place of a killed one on
  /// a transport with shared memory. Otherwise Fast DDS picks the lowest free id.
  bool fresh_participant_id = false;
  /// How often the participant announces itself (Fast DDS's default: 3 s). A newcomer that lost
  /// the answer to its own announcement hears of this participant at the next one: the channel's
  /// door for late joiners announces every kDoorAnnouncement.
  std::optional<std::chrono::milliseconds> announcement_period;
};

/// The announcement period of the channel service's door for late joiners
/// (channel/channel_node.h): an inject looking for the domain's channels watches for 1 s
/// (runtime::ChannelScout::kWatch), four of these periods.
inline constexpr std::chrono::milliseconds kDoorAnnouncement{250};

/// The transport a short-lived late joiner (`otaform inject`) uses to reach a deployment on
/// `deployment`: kUdpLoopback for kSharedMemory (where the channel service keeps a door for late
/// joiners: channel/channel_node.h), else the same. Over shm each newcomer would take one of the
/// domain's participant ids, whose port files the deployment's processes then hold for their
/// lifetime (after ~114 newcomers none are left); sockets are freed when the newcomer leaves.
Transport late_joiner_transport(Transport deployment);

/// The last DDS domain id: Fast DDS maps domain d to UDP ports 7400 + 250 d + ..., below 65535.
inline constexpr int kMaxDomain = 232;
/// A domain id as text: a decimal integer 0 <= d <= kMaxDomain (no sign, blanks or suffix).
/// Throws std::invalid_argument naming `source`, the text and the range:
/// "OTAFORM_DOMAIN = 'abc', expected an integer 0 <= domain <= 232".
int parse_domain(std::string_view text, std::string_view source);
/// $OTAFORM_DOMAIN by parse_domain, or nullopt when it is unset or empty. The one place that
/// reads it: the launchers and the processes call it before anything starts.
std::optional<int> domain_from_env();
/// $ROS_DOMAIN_ID by parse_domain, or nullopt when it is unset or empty. Read only under --ros2
/// (runtime::Ros2Options), where the otaform domain is the ROS 2 domain; otherwise ignored.
std::optional<int> ros_domain_from_env();
/// $OTAFORM_TRANSPORT, or kDefault when unset. Throws std::invalid_argument on unknown names.
Transport transport_from_env();

/// How much of Fast DDS's own log a process prints (on its stdout: a launched process's log
/// file). Fast DDS's default is errors only; its warnings name, for instance, a shared-memory
/// port it found unhealthy and made anew, or a failed DDS Security handshake step.
enum class DdsLog { kError, kWarning, kInfo };
/// $OTAFORM_DDS_LOG: "error" (the default), "warning" or "info"; unset or empty: kError.
/// Throws std::invalid_argument naming the variable, its value and the names expected.
DdsLog dds_log_from_env();
/// Every transport, in the order options and messages list them.
inline constexpr std::array<Transport, 4> kTransports{Transport::kDefault, Transport::kUdpLoopback,
                                                      Transport::kSharedMemory, Transport::kUdp};
/// transport_name(t) -> t ("default", "udp_loopback", "shm", "udp"); throws
/// std::invalid_argument otherwise.
Transport parse_transport(const std::string& name);
/// Whether participants on `transport` talk over shared memory (shm, and default's shm part).
bool uses_shared_memory(Transport transport);
const char* transport_name(Transport transport);
/// $OTAFORM_SECURITY_DIR, or "" when unset.
std::string security_dir_from_env();
/// "10.0.0.1, host-b" -> {"10.0.0.1", "host-b"}; "" -> {}. Throws std::invalid_argument on an
/// empty entry ("a,,b").
std::vector<std::string> parse_peers(const std::string& list);
/// $OTAFORM_PEERS parsed by parse_peers, or {} when unset.
std::vector<std::string> peers_from_env();
/// The IPv4 address of every peer: itself when it is one, else its host name's first IPv4
/// address. Throws std::invalid_argument naming the peer that has none.
std::vector<std::string> resolve_peers(const std::vector<std::string>& peers);

/// A host name or IPv4 address -> its first IPv4 address, or nullopt with `why` set.
using HostResolver = std::function<std::optional<std::string>(const std::string&, std::string&)>;
/// The system resolver (getaddrinfo, IPv4), what resolve_peers uses.
std::optional<std::string> resolve_host(const std::string& host, std::string& why);
/// resolve_peers that waits: names that do not resolve yet are tried again every 200 ms until
/// `timeout`, and `on_wait` is told once which ones it waits for. Throws std::invalid_argument
/// (as resolve_peers) naming the first one that still has no address at the end. `what` names
/// the list in messages ("peers", "discovery servers").
std::vector<std::string> resolve_hosts_waiting(
    const std::vector<std::string>& hosts, std::chrono::milliseconds timeout,
    const std::string& what, const std::function<void(const std::string&)>& on_wait = {},
    const HostResolver& resolver = resolve_host);

/// One discovery server as a client reaches it.
struct DiscoveryServerAddress {
  std::string host;  ///< IPv4 address or host name; 0.0.0.0 only for a server's own listening
  int port = 0;      ///< 1..65535
  std::string text() const { return host + ":" + std::to_string(port); }
};
/// The default discovery-server port (Fast DDS's and `fastdds discovery`'s).
inline constexpr int kDefaultDiscoveryServerPort = 11811;
/// "ADDR:PORT" -> address. Throws std::invalid_argument naming `source`, the text and the form:
/// "--discovery-server = '10.0.0.1', expected ADDR:PORT (an IPv4 address or host name, a port
/// 1..65535)".
DiscoveryServerAddress parse_discovery_server(const std::string& text, std::string_view source);
/// "a:1,b:2" -> addresses (entry i is server id i); empty entries throw.
std::vector<DiscoveryServerAddress> parse_discovery_servers(const std::string& list,
                                                            std::string_view source);
/// $ROS_DISCOVERY_SERVER ("IP:PORT;IP:PORT", the port defaulting to 11811) as "ADDR:PORT"
/// entries, or nullopt when it is unset or empty. Throws std::invalid_argument on a bad entry
/// or an empty one (a placeholder for a server id otaform does not take).
std::optional<std::vector<std::string>> ros_discovery_server_from_env();
/// The address a process on this host reaches a discovery server listening on 0.0.0.0 at, over
/// `transport`: 127.0.0.1 (default, udp_loopback), else this host's first network address
/// (throws std::invalid_argument as transport udp does when there is none).
std::string local_server_address(Transport transport);

}  // namespace otaform::idl
