#pragma once
/// Which deployment a participant belongs to, and who it is, as every participant on a DDS domain
/// can tell: several deployments may share a domain (a user forgetting --domain), and each must
/// see only its own samples. Pure: no DDS here (idl/participant.cc puts the identity in the
/// participant's user_data QoS and the deployment id in the DDS partition of its endpoints).

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace otaform::idl {

/// 64 bits; 16 lowercase hex digits in messages, records and on the command line.
using DeploymentId = std::uint64_t;

/// "00c0ffee00c0ffee": always 16 digits.
std::string deployment_id_hex(DeploymentId id);
/// 1 to 16 hex digits (either case) -> id. Throws std::invalid_argument naming `source`, the text
/// and what was expected: "--deployment-id = 'xyz', expected 1 to 16 hexadecimal digits".
DeploymentId parse_deployment_id(std::string_view text, std::string_view source);
/// A fresh id from std::random_device: one per `otaform run`.
DeploymentId random_deployment_id();
/// The default of hand-started processes and `otaform host`: FNV-1a (64 bit) of
/// "otaform/<scenario hash>/<domain>", so that every host of a deployment agrees on it without
/// configuration, while deployments of other scenarios on the same domain get other ids.
DeploymentId derived_deployment_id(std::string_view scenario_hash, int domain);

/// The DDS partition of every writer and reader of deployment `id` (without DDS Security):
/// "otaform/<id hex>". Endpoints of other deployments never match, so their samples never arrive.
std::string deployment_partition(DeploymentId id);
/// Under DDS Security each publisher writes in the partition of its identity, so that readers can
/// bind a sample to the authenticated identity that wrote it: "otaform/<id hex>/<identity>".
/// identity "*" is the pattern of a reader of every identity of the deployment.
std::string deployment_partition(DeploymentId id, std::string_view identity);

/// The grant of a secured publisher, `otaform security init`'s permissions: this prefix and its
/// identity, "otaform/*/agent-3", the partition of that identity in any deployment.
inline constexpr const char* kSecurePublishPartitionPrefix = "otaform/*/";

/// Who a participant is: carried in its participant user_data QoS, which discovery delivers to
/// every participant of the domain whatever its deployment (partitions only separate endpoints).
struct PeerIdentity {
  DeploymentId deployment = 0;
  std::string name;  ///< e.g. "agent-3", "orchestrator"; unique within a deployment
  std::string role;  ///< "agent", "channel", "orchestrator", "inject", ...
  std::uint32_t pid = 0;
  std::string host;
  std::string scenario_hash;
  /// Wall clock (ns since the epoch) when the participant joined: of two that claim one place
  /// (a name, or the domain's one orchestrator) the one that came first keeps it.
  std::int64_t joined_ns = 0;
  /// The participant's DDS GUID prefix in hex: not on the wire (discovery gives it); tells apart
  /// two participants that claim the same name and breaks ties of joined_ns.
  std::string guid;
  /// The agents of a process that hosts several (otaform-agent --ids, ascending): their names
  /// agent-<i> are this participant's as well as `name` (claimed_names). Empty for every other
  /// process, a one-agent process included (its name is its agent's).
  std::vector<int> agents;
};

/// PeerIdentity as user_data bytes: JSON {"otaform": 1, "deployment": "<hex>", "name", "role",
/// "pid", "host", "scenario_hash", "joined_ns"} and, when it hosts several agents, "agents":
/// "0-4" (idl/agent_ids.h; guid is not included).
std::vector<std::uint8_t> encode_identity(const PeerIdentity& identity);
/// The identity in user_data, or nullopt when the bytes are not otaform's (another DDS
/// application on the domain, an otaform without deployment ids, garbage). `guid` stays empty.
std::optional<PeerIdentity> decode_identity(const std::vector<std::uint8_t>& user_data);

/// The names a participant holds in its deployment: its own and, for a process hosting several
/// agents, agent-<i> of each of them.
std::vector<std::string> claimed_names(const PeerIdentity& peer);
/// Whether `peer` holds `name` (one of claimed_names).
bool claims(const PeerIdentity& peer, const std::string& name);
/// The agents a participant hosts, ascending: `agents` for a process of several, the agent of a
/// one-agent process (role "agent", name agent-<i>), none for the other roles.
std::vector<int> hosted_agents(const PeerIdentity& peer);

/// Whether `peer` claims `self`'s place: the same deployment and a name in common (claimed_names),
/// from another process (a participant an earlier attempt of the same process left behind,
/// runtime/secured_join.h, is no namesake; pid and host tell processes apart).
bool namesake_of(const PeerIdentity& peer, const PeerIdentity& self);
/// Whether `a` joined the domain before `b` (joined_ns, then guid: a strict order).
bool joined_before(const PeerIdentity& a, const PeerIdentity& b);
/// "agent-1 (pid 4242 on host lab-3, deployment 00c0ffee00c0ffee)".
std::string describe(const PeerIdentity& peer);

}  // namespace otaform::idl
