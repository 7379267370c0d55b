#pragma once
/// otaform-agent: one agent of the swarm as its own process. A thin DDS adapter around
/// core::FormationAgent, the very object the simulator runs:
///   Tick(run, 0)      initialise run `run`, publish AgentReport(0) and Broadcast(0) = p~_i,0
///   Aggregate(k)      jump r_i = d_i + zeta_i,k, flow over (t_k, t_{k+1}], publish Broadcast(k+1)
///                     (to the channel) and AgentReport(k+1) (to the orchestrator)
///   LinkMessage(k)    node-to-node: collect the round's link messages, combine, then as above
///   Tick(final)       report this run's DDS traffic in the Status ("run-done")
///   Control shutdown  exit
/// Deadline clock (Tick.slot_deadline > 0): a Tick(k') that arrives while the aggregate of an
/// earlier round k < k' is still awaited ends round k without it: the agent holds its reference,
/// flows over (t_k, t_{k+1}] and reports the round as held (AgentReport(k+1).held); an aggregate
/// that comes after that is dropped.

#include <atomic>
#include <map>
#include <memory>
#include <optional>
#include <variant>
#include <vector>

#include "core/formation_agent.h"
#include "core/scenario.h"
#include "core/schedule.h"
#include "core/wmac.h"
#include "idl/messages.h"
#include "idl/participant.h"
#include "runtime/exit_codes.h"
#include "runtime/inbox.h"
#include "runtime/lifecycle.h"
#include "runtime/process_options.h"

namespace otaform::agent {

class AgentNode {
 public:
  AgentNode(const runtime::ProcessOptions& options, int id);
  /// Serves until a shutdown or abort Control (or a signal); returns the process exit code:
  /// runtime::kExitAborted after "abort", else kExitOk.
  int run();

 private:
  using Event = std::variant<idl::TickMsg, idl::AggregateMsg, idl::LinkMsg>;

  void on_tick(const idl::TickMsg& tick);
  void on_aggregate(const idl::AggregateMsg& msg);
  void on_link(const idl::LinkMsg& msg);
  /// Jump with zeta (when valid; nullptr: hold, the aggregate came too late), flow over
  /// (t, t_next], broadcast round + 1.
  void step(std::uint32_t round, double t, double t_next, const core::Aggregate* aggregate);
  void broadcast(std::uint32_t round);
  /// End-of-interval report of instant `round` at time t.
  void report(std::uint32_t round, double t, int steps, double flow_us, bool held = false);
  bool expected(std::uint32_t run, std::uint32_t round, const char* what) const;
  /// Valid (idl/validate.h) and of the awaited round; logs and counts what it drops.
  template <class Msg>
  bool accept(const Msg& msg, const char* what);

  int id_;
  core::Scenario scenario_;
  runtime::Inbox<Event> inbox_;
  std::optional<std::uint32_t> run_;  ///< run in progress
  std::uint32_t next_round_ = 0;      ///< round whose aggregate is awaited
  std::unique_ptr<core::FormationAgent> agent_;
  std::unique_ptr<core::Schedule> schedule_;  ///< t_k of the run in progress
  std::uint64_t late_aggregates_ = 0;         ///< aggregates that came after the agent held
  std::vector<core::DecodedLink> links_;      ///< node-to-node messages of next_round_
  std::uint64_t rejected_ = 0;
  runtime::Lifecycle lifecycle_;  ///< Control, signals, the orchestrator's watch: the exit code
  // Declared last: its callbacks capture the members above and stop before they go.
  std::unique_ptr<idl::Participant> node_;
  idl::Writer<idl::BroadcastMsg>* broadcast_writer_ = nullptr;
  idl::Writer<idl::AgentReportMsg>* report_writer_ = nullptr;
};

}  // namespace otaform::agent
