#pragma once
/// How a process joins the otaform DDS domain: who it is, how large the swarm is (which sizes the
/// instance limits), which domain and which transports. Validated when the Participant is made.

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
  std::string name;           ///< unique per process, e.g. "agent-3": participant and Status key
  std::string role;           ///< "agent", "channel" or "orchestrator" (see messages.h)
  int id = -1;                ///< agent id, -1 for the other roles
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
  /// Take a participant id whose shared-memory ports no process holds or left behind
  /// (idl/qos.h: unused_shm_participant_id): for a process started in place of a killed one on
  /// a transport with shared memory. Otherwise Fast DDS picks the lowest free id.
  bool fresh_participant_id = false;
};

/// The last DDS domain id: Fast DDS maps domain d to UDP ports 7400 + 250 d + ..., below 65535.
inline constexpr int kMaxDomain = 232;
/// A domain id as text: a decimal integer 0 <= d <= kMaxDomain (no sign, blanks or suffix).
/// Throws std::invalid_argument naming `source`, the text and the range:
/// "OTAFORM_DOMAIN = 'abc', expected an integer 0 <= domain <= 232".
int parse_domain(std::string_view text, std::string_view source);
/// $OTAFORM_DOMAIN by parse_domain, or nullopt when it is unset or empty. The one place that
/// reads it: the launchers and the processes call it before anything starts.
std::optional<int> domain_from_env();
/// $OTAFORM_TRANSPORT, or kDefault when unset. Throws std::invalid_argument on unknown names.
Transport transport_from_env();
/// "default", "udp_loopback", "shm", "udp" -> Transport; throws std::invalid_argument otherwise.
Transport parse_transport(const std::string& name);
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

}  // namespace otaform::idl
