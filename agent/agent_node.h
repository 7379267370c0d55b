#pragma once
/// One agent of the swarm: a thin DDS adapter around core::FormationAgent, the very object the
/// simulator runs. Its process (agent/agent_host.h: one agent, or several with --ids) hands it
/// its events and gives it the writers it speaks through:
///   Tick(run, 0)      initialise run `run`, publish AgentReport(0) and Broadcast(0) = p~_i,0
///   Aggregate(k)      jump r_i = d_i + zeta_i,k, flow over (t_k, t_{k+1}], publish Broadcast(k+1)
///                     (to the channel) and AgentReport(k+1) (to the orchestrator)
///   LinkMessage(k)    node-to-node: collect the round's link messages, combine, then as above
///   Tick(final)       report this run's DDS traffic in the Status ("run-done")
/// Deadline clock (Tick.slot_deadline > 0): a Tick(k') that arrives while the aggregate of an
/// earlier round k < k' is still awaited ends round k without it: the agent holds its reference,
/// flows over (t_k, t_{k+1}] and reports the round as held (AgentReport(k+1).held); an aggregate
/// that comes after that is dropped.
/// Rejoin (--rejoin, --on-fault continue): an agent started for one whose process was lost
/// announces itself with Status "rejoining" ({"nonce": N}) and takes nothing until the
/// orchestrator's AgentRestore answers: it resumes from the state that agent last reported, at
/// once awaiting that round's aggregate (lockstep and paced clocks: the run waited for it; an
/// aggregate that came before the answer, from the channel's history, is kept for it), or at the
/// next tick's round (deadline clock: the channel takes it back in when its broadcast of that
/// round is in time, and records the state it rejoined with).
/// A timeline restore (DIR/scenario.json of a run in which an agent rejoined) sets this agent's
/// state at the start of its round, before the report and broadcast of that round, as the
/// simulator does.
/// Statuses go out under the agent's own name, agent-<id>, whichever process hosts it.

#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "core/formation_agent.h"
#include "core/scenario.h"
#include "core/schedule.h"
#include "core/wmac.h"
#include "idl/messages.h"
#include "idl/participant.h"

namespace otaform::agent {

class AgentNode {
 public:
  /// What the process's readers hand its agents, in the order they came.
  using Event = std::variant<idl::TickMsg, idl::AggregateMsg, idl::LinkMsg, idl::AgentRestoreMsg>;

  /// Agent `id` of `scenario` (which outlives it; the id is checked by the process).
  /// rejoin: come back into a run in progress (otaform-agent --rejoin) instead of starting one.
  AgentNode(const core::Scenario& scenario, int id, bool rejoin = false);

  /// The participant and writers this agent speaks through: its process's, again each time the
  /// process joins as a new participant. carries_traffic: its run-done and done Statuses carry
  /// the DDS traffic the process sent (one agent of a process does, so that the orchestrator's
  /// sum over names counts each process once).
  void attach(idl::Participant& node, idl::Writer<idl::BroadcastMsg>& broadcast_writer,
              idl::Writer<idl::AgentReportMsg>& report_writer, bool carries_traffic);
  /// One event of the process's inbox: while rejoining, what came before the orchestrator's
  /// answer is kept for it (ticks are not); else acted on.
  void handle(const Event& event);
  /// This agent's Status (name agent-<id>, id).
  void publish_status(const std::string& state, const std::string& detail = {});
  /// The traffic its Statuses report: the process's when it carries it, else none ({}).
  nlohmann::json traffic() const;

  int id() const { return id_; }
  /// Rejoin: the nonce of its Status "rejoining" while the orchestrator's answer is awaited.
  const std::optional<std::uint32_t>& rejoin_nonce() const { return rejoin_nonce_; }
  /// True once it takes part in a run (a rejoin the orchestrator refused never does).
  bool in_run() const { return run_.has_value(); }
  std::uint64_t rejected() const { return rejected_; }
  std::uint64_t late_aggregates() const { return late_aggregates_; }

 private:
  void on_tick(const idl::TickMsg& tick);
  void on_aggregate(const idl::AggregateMsg& msg);
  void on_link(const idl::LinkMsg& msg);
  /// The orchestrator's answer to this agent's rejoin (--rejoin).
  void on_restore(const idl::AgentRestoreMsg& msg);
  /// Run `run` is this agent's from now on: its schedule and this agent's timeline restores.
  void begin_run(std::uint32_t run);
  /// The timeline's restores of this agent at `round` of the run in progress (core::StateRestore).
  void apply_timeline_restore(std::uint32_t round);
  /// Jump with zeta (when valid; nullptr: hold, the aggregate came too late), flow over
  /// (t, t_next], broadcast round + 1.
  void step(std::uint32_t round, double t, double t_next, const core::Aggregate* aggregate);
  void broadcast(std::uint32_t round);
  /// End-of-interval report of instant `round` at time t.
  /// held_over: the reference held over the flow, when the agent's reference has changed since
  /// (a timeline restore at `round`); else its reference.
  void report(std::uint32_t round, double t, int steps, double flow_us, bool held = false,
              const core::Vec2* held_over = nullptr);
  bool expected(std::uint32_t run, std::uint32_t round, const char* what) const;
  /// Valid (idl/validate.h) and of the awaited round; logs and counts what it drops.
  template <class Msg>
  bool accept(const Msg& msg, const char* what);

  int id_;
  std::string name_;  ///< agent-<id>: its Status key
  const core::Scenario& scenario_;
  std::optional<std::uint32_t> run_;  ///< run in progress
  std::uint32_t next_round_ = 0;      ///< round whose aggregate is awaited
  std::unique_ptr<core::FormationAgent> agent_;
  std::unique_ptr<core::Schedule> schedule_;  ///< t_k of the run in progress
  /// The timeline restores of this agent in the run in progress, with their rounds.
  std::vector<std::pair<int, const core::StateRestore*>> restores_;
  std::uint64_t late_aggregates_ = 0;         ///< aggregates that came after the agent held
  std::vector<core::DecodedLink> links_;      ///< node-to-node messages of next_round_
  std::uint64_t rejected_ = 0;
  /// Rejoin: the nonce of this agent's Status "rejoining"; awaiting the restore while set.
  std::optional<std::uint32_t> rejoin_nonce_;
  /// Rejoin: what came before the restore (the channel's history of this receiver's samples).
  std::vector<Event> before_restore_;
  /// Deadline-clock rejoin: resume at the round of the first tick after this one.
  std::optional<std::uint32_t> resume_after_;
  // The process's, set by attach().
  idl::Participant* node_ = nullptr;
  idl::Writer<idl::BroadcastMsg>* broadcast_writer_ = nullptr;
  idl::Writer<idl::AgentReportMsg>* report_writer_ = nullptr;
  bool carries_traffic_ = true;
};

}  // namespace otaform::agent
