#pragma once
/// One process's membership of the otaform DDS domain (RAII). Owns the DomainParticipant, its
/// publisher and subscriber, the topics, every writer and reader made through it, and this
/// process's Status. Generated types never appear here: processes speak idl/messages.h.
///
///   idl::ParticipantOptions opt;
///   opt.name = "agent-3", opt.role = idl::kRoleAgent, opt.id = 3, opt.swarm_size = n;
///   idl::Participant node(opt);
///   auto& out = node.create_writer<idl::BroadcastMsg>();
///   idl::ReaderOptions own;
///   own.receiver = 3;  // only this agent's aggregates reach it
///   node.create_reader<idl::AggregateMsg>(on_aggregate, own);
///   node.publish_status("ready");
///
/// Deployments: every endpoint is in the DDS partition of the participant's deployment
/// (idl/deployment.h), so endpoints of two deployments on one domain never match and none sees
/// the other's samples. The participant's identity (deployment, name, role, pid, host) travels in
/// its user_data QoS: peers() lists every otaform participant on the domain, of any deployment,
/// for the start-up checks of runtime/deployment_check.h; each other deployment is logged once.
///
/// Start-up errors throw (bad options: std::invalid_argument; Fast DDS refusing an entity:
/// std::runtime_error). After that nothing throws: writes return false, callbacks are guarded.

#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "idl/deployment.h"
#include "idl/messages.h"
#include "idl/participant_options.h"
#include "idl/reader.h"
#include "idl/traffic_counter.h"
#include "idl/writer.h"

namespace eprosima::fastdds::dds {
class DomainParticipant;
}

namespace otaform::idl {

struct ReaderOptions {
  /// Deliver only the samples whose receiver field equals this id (a ContentFilteredTopic
  /// "receiver = %0", filtered on the writer side). Aggregate and Link topics only.
  std::optional<int> receiver;
  /// Deliver only the samples whose receiver field is in [first, second] (a ContentFilteredTopic
  /// "receiver >= %0 AND receiver <= %1", filtered on the writer side): one reader for the
  /// agents a process hosts. Aggregate and Link topics only; not with `receiver`.
  std::optional<std::pair<int, int>> receivers;
  /// Deliver only the Ticks an agent that integrates its own model acts on: round 0, the final
  /// one, and those of the deadline clock (slot_deadline > 0), filtered on the writer side
  /// (receiver_filter.h, kAgentTickFilterExpression). Tick topic only.
  bool agent_ticks = false;
  /// Under DDS Security only: read just what the participants of this identity write (a
  /// subscriber in the DDS partition named after it; each secured publisher writes in the
  /// partition of its own identity, and its grant allows no other). Lets a reader bind a sample's
  /// key to the authenticated identity that wrote it. Ignored without security.
  std::optional<std::string> from_identity;
};

class Participant {
 public:
  /// Joins domain options.domain (default $OTAFORM_DOMAIN, else 0). Throws std::invalid_argument
  /// naming the offending option ("ParticipantOptions.swarm_size = 0, expected 1 <= n <= 65535"),
  /// std::runtime_error when Fast DDS cannot create the participant.
  explicit Participant(ParticipantOptions options);
  /// Stops every callback, then deletes every DDS entity of this process.
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  /// A new writer on Msg::kTopic, valid while this Participant lives.
  template <class Msg>
  Writer<Msg>& create_writer();

  /// A new reader on Msg::kTopic calling `on_sample` for every sample (see reader.h for the
  /// threading rules). Throws std::invalid_argument for a receiver filter on another topic.
  template <class Msg>
  Reader<Msg>& create_reader(typename Reader<Msg>::Callback on_sample, ReaderOptions options = {});

  /// Writers matched now by this participant's readers of `topic`, summed over them (one
  /// reader per topic, or one per identity or per receiver range). A writer's match says only
  /// that it discovered the reader: a reliable sample it sends before the reader has discovered
  /// it in turn waits for that (an EDP announcement lost and repaired at a builtin heartbeat,
  /// seconds under packet loss). So the processes wait on both sides before round 0.
  int matched_writers(Topic topic) const;

  /// Waits until every sample of this participant's reliable writers has been acknowledged by
  /// every reader matched now, or `budget` passes (shared by all the writers). Returns the
  /// writers still waiting. A process whose part of a run is done calls it before it leaves the
  /// domain: a writer with nothing unacknowledged sends no periodic heartbeat, and in Fast DDS 2.9
  /// a heartbeat that builds the GAPs of a keyed history while the writer releases it can hold
  /// the writer for good (docs/runtime.md, "Leaving the domain").
  std::size_t await_acknowledgments(std::chrono::milliseconds budget);
  /// Publishes this process's Status: name, role, id, scenario hash from the options, its pid,
  /// and `state` ("ready", "failed", "done", ...). Transient-local: late joiners see the latest.
  bool publish_status(const std::string& state, const std::string& detail = {});
  /// The same under another name and id: a process hosting several agents publishes the Status
  /// of each (name "agent-<i>", id i, this process's role, hash and pid). Status is keyed by
  /// name: each name is an instance of its own.
  bool publish_status_as(const std::string& name, int id, const std::string& state,
                         const std::string& detail = {});

  /// Waits until every name in `expected` has published a Status that `accept` likes (any
  /// Status if no predicate), or `timeout` passes. Returns the names still missing, in the order
  /// given: empty means all are there. `accept` runs with the status board locked: it must not
  /// call back into this Participant.
  std::vector<std::string> wait_for_statuses(
      const std::vector<std::string>& expected, std::chrono::milliseconds timeout,
      const std::function<bool(const StatusMsg&)>& accept = {});

  /// The latest Status of every process heard so far, by name (this process's own included).
  std::map<std::string, StatusMsg> statuses();

  /// This participant as the others see it (guid included).
  const PeerIdentity& identity() const;
  /// Every other otaform participant on the domain now, of this deployment and of others, in
  /// the order they were discovered (those that left or lost their lease are gone).
  std::vector<PeerIdentity> peers() const;
  /// Every other deployment seen on the domain since this participant joined, each once, by the
  /// first of its participants that was seen.
  std::vector<PeerIdentity> foreign_deployments() const;
  /// Participants of other deployments discovered since this participant joined.
  std::uint64_t foreign_participants() const;
  /// True once a participant of this deployment with this name that joined before this one has
  /// been discovered (runtime/deployment_check.h: this one must step back). Lock-free: cheap
  /// enough for every turn of a round loop.
  bool older_namesake_seen() const;

  /// What this process sent and received, per topic.
  const TrafficCounter& traffic() const;

  /// The options with domain and transport resolved.
  const ParticipantOptions& options() const;
  int domain() const;
  Transport transport() const;
  DeploymentId deployment() const;
  /// True when the participant runs under DDS Security.
  bool secure() const;
  /// The DDS participant itself, for idl/'s other endpoints on it (idl/ros2_node.h).
  eprosima::fastdds::dds::DomainParticipant* dds_participant() const;

 private:
  /// Creates the Status reader behind statuses() and wait_for_statuses(), once.
  void watch_statuses();

  struct Impl;
  std::unique_ptr<Impl> impl_;
};

#define OTAFORM_EXTERN_ENDPOINTS(Msg, Wire, topic, name)                              \
  extern template Writer<Msg>& Participant::create_writer<Msg>();                     \
  extern template Reader<Msg>& Participant::create_reader<Msg>(Reader<Msg>::Callback, \
                                                               ReaderOptions);
OTAFORM_MESSAGE_TYPES(OTAFORM_EXTERN_ENDPOINTS)
#undef OTAFORM_EXTERN_ENDPOINTS

}  // namespace otaform::idl
