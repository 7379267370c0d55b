#pragma once
/// What a process that joins a DDS domain must do about the participants already there (pure:
/// `self` and `peers` are what idl::Participant::identity() and peers() report). Deployments are
/// kept apart on the wire by their ids (idl/deployment.h); these rules turn the user errors that
/// ids cannot fix into clear refusals at start-up, without disturbing whoever came first:
///  - two processes of one deployment that claim one name (a stray `otaform-agent --id 1`): the one
///    that joined later steps back, and an orchestrator still in its handshake refuses;
///  - a second orchestrator on the domain: of the same deployment (two identical `otaform host`
///    groups), it steps back without a word to the first one's processes; of another deployment
///    (two `otaform run` on one domain), it refuses unless told to share the domain.

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "idl/deployment.h"

namespace otaform::runtime {

/// A participant of self's deployment with self's name that joined before self: self must not
/// take part (two agent-1 would answer every round twice). nullopt: the name is self's alone.
std::optional<idl::PeerIdentity> older_namesake(const idl::PeerIdentity& self,
                                                const std::vector<idl::PeerIdentity>& peers);

/// What an agent or the channel service says and does (exit kExitRefused, before it takes part)
/// when older_namesake finds its name taken: "refusing to join deployment D on DDS domain 7 as
/// agent-1: agent-1 (pid 4242 on host lab-3, ...) joined first; ...". nullopt: go on.
std::optional<std::string> step_back_reason(const idl::PeerIdentity& self,
                                            const std::vector<idl::PeerIdentity>& peers,
                                            int domain);

/// Why an orchestrator refuses to start, and whether it should tell its deployment's processes
/// to abort: not when the deployment belongs to an orchestrator that came first.
struct Refusal {
  std::string reason;
  bool abort_deployment = true;
};

/// The orchestrator's check, in its handshake on domain `domain`: an orchestrator that joined
/// first, of this deployment or (unless `share_domain`) of another; then every name of this
/// deployment claimed by two participants or more, naming each (pid, host), first come first.
/// nullopt: start.
std::optional<Refusal> orchestrator_refusal(const idl::PeerIdentity& self,
                                            const std::vector<idl::PeerIdentity>& peers, int domain,
                                            bool share_domain);

/// Participants of other deployments named like one of `missing` (processes this deployment
/// waits for), joined order: e.g. an agent started with another scenario file, whose hash derived
/// another deployment id. Inject clients are not counted.
std::vector<idl::PeerIdentity> namesakes_elsewhere(const idl::PeerIdentity& self,
                                                   const std::vector<idl::PeerIdentity>& peers,
                                                   const std::vector<std::string>& missing);

/// How many agent processes (pid and host, role agent) of self's deployment are among `peers`:
/// the writers an AgentReport or Broadcast reader must have matched before round 0.
std::size_t agent_processes(const idl::PeerIdentity& self,
                            const std::vector<idl::PeerIdentity>& peers);

/// How many processes (pid and host) of self's deployment among `peers` hold one of `names`
/// (idl::claims): what the orchestrator's Tick must match, one reader per process whether it
/// hosts one agent or several.
std::size_t processes_holding(const idl::PeerIdentity& self,
                              const std::vector<idl::PeerIdentity>& peers,
                              const std::vector<std::string>& names);

/// How many receiver readers (Aggregate, and LinkMessage) the agent processes of self's
/// deployment among `peers` have: one per contiguous range of the agents each hosts
/// (idl::id_ranges; a one-agent process has one), a process counted once (the participant it
/// joined with last). nullopt while one of the agents 0..n-1 has no process among them. What the
/// channel's writers must match before its first round.
std::optional<int> receiver_readers(const idl::PeerIdentity& self,
                                    const std::vector<idl::PeerIdentity>& peers, int n);
/// The ranges of those readers (as many as receiver_readers counts), nullopt as there; with
/// `every_agent` false, the ranges of the agent processes there are, however many agents have
/// none (a channel service that rejoins goes on without an agent killed while none ran).
std::optional<std::vector<std::pair<int, int>>> receiver_ranges(
    const idl::PeerIdentity& self, const std::vector<idl::PeerIdentity>& peers, int n,
    bool every_agent = true);
/// The receivers 0..n-1 cut at both ends of every range of `ranges`, in order: the groups the
/// channel sends one Aggregate sample each for. A reader's range is then a union of groups, so
/// each of its processes gets one sample per contiguous range it hosts and none for receivers
/// it does not (with one agent per process: one group per receiver).
std::vector<std::pair<int, int>> aggregate_groups(const std::vector<std::pair<int, int>>& ranges,
                                                  int n);
/// The most aggregates a round that the channel has the agent processes' readers take in all
/// (readers x n) for one sample of every receiver's aggregate to be sent: then each reader takes
/// the one sample and its process keeps its own receivers'. At n = 25 and 50 with one agent a
/// process the raw floor's round took 30-42 % less than with a sample per receiver
/// (bench/README.md, dds_floor --delivery); the samples grow with n, the deliveries with the
/// readers, so beyond this the receivers are cut into groups (aggregate_groups).
inline constexpr long kOneAggregateSampleEntries = 16384;
/// The groups the channel sends one Aggregate sample each for: all of 0..n-1 in one when
/// ranges.size() * n <= kOneAggregateSampleEntries, else aggregate_groups(ranges, n).
std::vector<std::pair<int, int>> aggregate_samples(const std::vector<std::pair<int, int>>& ranges,
                                                   int n);

/// The deployments other than self's on the domain, each once, by the participant to name it by
/// (its orchestrator when it has one on the domain, else the first that joined).
std::vector<idl::PeerIdentity> other_deployments(const idl::PeerIdentity& self,
                                                 const std::vector<idl::PeerIdentity>& peers);

}  // namespace otaform::runtime
