#pragma once
/// otaform-agent: the process of one agent (--id I) or of several (--ids 0-9,20: like a ROS 2
/// component container). One DDS participant for all of them: one Tick reader, one Control
/// reader, one Broadcast and one AgentReport writer shared by its agents (agent/agent_node.h)
/// through one outbox (agent/outbox.h: one sample a round for all of them),
/// and their Aggregate (or LinkMessage) readers, filtered on the writer side to the receivers it
/// hosts. The DDS listener threads push every sample into one inbox; the main thread hands each
/// to the agents it is for:
///   Tick               every hosted agent, in ascending id order
///   Aggregate          the agents msg.receiver..msg.last(), each its own (one sample for the
///                      receivers of a contiguous range the process hosts: ChannelNode)
///   Link               the agent msg.receiver
///   AgentRestore       the agent msg.agent
///   Control shutdown   exit (runtime/lifecycle.h)
/// Each agent publishes its own Status (agent-<i>); the participant's identity lists the agents
/// it hosts, so the orchestrator and the deployment checks know whose names it holds. A process
/// hosting several agents is named agents-<ids> (agents-0-9,20); hosting one, it is exactly the
/// one-agent process agent-<i>.

#include <memory>
#include <string>
#include <vector>

#include "agent/agent_node.h"
#include "agent/outbox.h"
#include "core/scenario.h"
#include "idl/participant.h"
#include "runtime/inbox.h"
#include "runtime/lifecycle.h"
#include "runtime/process_options.h"

namespace otaform::agent {

class AgentHost {
 public:
  /// ids: the agents this process hosts, ascending and unique (idl::parse_agent_ids). Throws
  /// std::invalid_argument naming `option` (--id, --ids) for an id the scenario does not have,
  /// and for several agents under DDS Security (each agent authenticates as its own identity).
  /// ros2, on_robot: as AgentNode's, for every hosted agent.
  AgentHost(const runtime::ProcessOptions& options, std::vector<int> ids, bool rejoin,
            const std::string& option, const runtime::Ros2Options& ros2 = {},
            bool on_robot = false);
  /// The agents' ROS 2 endpoints go before the participant they are on.
  ~AgentHost();
  AgentHost(const AgentHost&) = delete;
  AgentHost& operator=(const AgentHost&) = delete;
  /// Serves until a shutdown or abort Control (or a signal); returns the process exit code:
  /// runtime::kExitAborted after "abort", else kExitOk.
  int run();

 private:
  /// Joins the domain as a new participant (the one before, if any, leaves first): its
  /// writers, its readers and every hosted agent's Status "starting".
  void join();
  /// The hosted agent `id`, or nullptr.
  AgentNode* agent(int id);
  /// Hands one event of the inbox to the agents it is for (deliver), then sends the run-done
  /// Statuses that have come due (AgentNode::run_done_due).
  void dispatch(const AgentNode::Event& event);
  void deliver(const AgentNode::Event& event);
  /// Rejoin: waits for the orchestrator's answer to every agent. nullopt to go on serving the
  /// agents it took back (the refused ones are dropped), else the exit code.
  std::optional<int> rejoin();
  /// Gives every agent the participant's writers; the last one carries the traffic.
  void attach_agents();
  /// What the hosted agents still wait for on ROS 2 (empty: nothing), for the log.
  std::string ros2_missing() const;
  /// "agent 3" or "agents 0-4" (log lines).
  std::string who() const;

  std::vector<int> ids_;
  core::Scenario scenario_;
  runtime::Ros2Options ros2_options_;
  bool on_robot_;  ///< its agents are on robots (--ros2-odometry): they take every Tick
  runtime::Inbox<AgentNode::Event> inbox_;
  std::vector<std::unique_ptr<AgentNode>> agents_;  ///< ascending ids
  std::uint64_t misdelivered_ = 0;                  ///< samples for no hosted agent
  std::uint64_t rejected_ = 0;    ///< malformed samples of several receivers' aggregates
  runtime::Lifecycle lifecycle_;  ///< Control, signals, the orchestrator's watch: the exit code
  // Declared last: its callbacks capture the members above and stop before they go.
  idl::ParticipantOptions participant_options_;
  std::unique_ptr<idl::Participant> node_;
  /// The participant's writers: one Broadcast and one AgentReport sample a round for all its
  /// agents (dispatch() holds them while it hands an event to the agents).
  std::unique_ptr<Outbox> outbox_;
  idl::Writer<idl::BroadcastMsg>* broadcast_writer_ = nullptr;
  idl::Writer<idl::AgentReportMsg>* report_writer_ = nullptr;
};

}  // namespace otaform::agent
