#pragma once
/// OrchestratorNode (otaform-orchestrator): drives the sampling clock t_k of a distributed run and
/// writes the same output directory as `otaform sim` (output::RunRecorder). Its round loop does
/// the DDS I/O only: TickClock says when Tick(k) is due, InstantAssembler turns the reports into
/// records, StallWatch, ProcessPlaces and rejoin_policy.h decide about silent and lost processes.
/// (protocol: docs/runtime.md#otaform-orchestrator)

#include <atomic>
#include <chrono>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "core/scenario.h"
#include "core/schedule.h"
#include "idl/messages.h"
#include "idl/participant.h"
#include "idl/ros2_node.h"
#include "orchestrator/process_places.h"
#include "orchestrator/rejoin_answers.h"
#include "orchestrator/traffic_ledger.h"
#include "output/output_directory.h"
#include "runtime/deployment_check.h"
#include "runtime/inbox.h"
#include "runtime/process_options.h"

namespace otaform::orchestrator {

class InstantAssembler;

struct OrchestratorOptions {
  std::filesystem::path out_dir;
  std::chrono::milliseconds discovery_timeout{30000};
  std::chrono::milliseconds round_timeout{10000};
  bool plots = true;
  bool mcap = false;  ///< DIR/<slug>.mcap beside the CSVs (output/run_mcap.h)
  /// The live view the runs stream to (output/live_server.h; it outlives the node), or nullptr.
  output::TopicSink* live = nullptr;
  bool progress = true;
  /// Lockstep: Tick(k+1) once round k is complete. Paced: the same, and Tick(k) no earlier than
  /// start + t_k / real_time_factor (1 = real time, 10 = ten times faster): the results are
  /// lockstep's, and a live deployment gets real time, e.g. to watch it or to change its channel
  /// (otaform inject) while it runs. Deadline: Tick(k) at start + t_k / real_time_factor
  /// whatever came in; the channel closes each slot slot_deadline_s after the tick (0: half
  /// the round's period on the wall clock), and what missed it is recorded (docs/runtime.md).
  runtime::ClockMode clock = runtime::ClockMode::kLockstep;
  double real_time_factor = 0.0;  ///< > 0 for paced and deadline clocks
  double slot_deadline_s = 0.0;
  /// > 0 (--on-fault continue, deadline clock only): the channel takes an agent out of the run
  /// after that many seconds without a broadcast, and the run goes on. 0: a lost agent fails it.
  double agent_lease_s = 0.0;
  /// --on-fault continue: an agent whose process was lost may come back (otaform-agent
  /// --rejoin). Under the deadline clock it is out of the run until then; under lockstep and
  /// paced clocks the run waits for it, up to rejoin_timeout, instead of failing after
  /// round_timeout.
  bool continue_on_fault = false;
  std::chrono::milliseconds rejoin_timeout{120000};
  /// Start beside another deployment's orchestrator on the domain instead of refusing: the two
  /// never see each other's samples (deployment ids), so a user may share a domain on purpose.
  bool share_domain = false;
  /// --ros2 NAMESPACE: every recorded instant's positions also go out as a ROS 2
  /// geometry_msgs/PoseArray on rt/<ns>/formation (docs/ros2.md). Empty: off.
  std::string ros2_namespace;
  /// --ros2-wait-subscribers: the first tick waits (up to discovery_timeout) for a subscriber of
  /// rt/<ns>/formation; the agents wait for theirs before they are ready.
  bool ros2_wait_subscribers = false;
};

class OrchestratorNode {
 public:
  OrchestratorNode(const runtime::ProcessOptions& process, OrchestratorOptions options);
  /// Every run of the scenario; the exit code (runtime/exit_codes.h): kExitOk, kExitRefused when
  /// the handshake fails, kExitFailed when a run does.
  int run();

 private:
  using Event = std::variant<idl::AgentReportMsg, idl::ChannelReportMsg>;
  using Clock = std::chrono::steady_clock;
  /// Per agent of the run in progress: its latest report (what a rejoin resumes from).
  using LastReport = std::optional<idl::AgentReportMsg>;

  /// Hello, hashes, matching, the domain's other deployments and duplicate names
  /// (runtime/deployment_check.h). nullopt when all is well.
  std::optional<runtime::Refusal> handshake();
  /// Waits until every expected process has said hello and is on the domain as a participant of
  /// this deployment, or a conflict is found, or the discovery timeout. Returns the names still
  /// missing.
  std::vector<std::string> discover(const std::vector<std::string>& names,
                                    std::optional<runtime::Refusal>& conflict);
  /// One run of the scenario; returns an error message, empty on success.
  std::string run_one(std::uint32_t index, output::OutputDirectory& out);
  void send_control(const std::string& command);
  void publish_tick(std::uint32_t run, const core::Schedule& schedule, int k);
  /// Answers every new Status "rejoining" of an agent (otaform-agent --rejoin) or a channel
  /// service as `places` decides (orchestrator/process_places.h: the place's state and
  /// orchestrator/rejoin_policy.h): an agent from its latest report in `last`, a channel service
  /// at the first round not reported with the timeline events reported so far; not answered yet
  /// while it waits (the lease, or a replacement accepted before it). The answers themselves are
  /// orchestrator/rejoin_answers.h's; an accepted rejoin's restart goes to `restarts`, recorded
  /// once it reports.
  void answer_rejoins(std::uint32_t run, const core::Schedule& schedule,
                      const InstantAssembler& assembler, const std::vector<LastReport>& last,
                      ProcessPlaces& places, PendingRestarts& restarts);
  /// The DDS traffic of run `run`, from every process's "run-done" Status but those `gone`.
  nlohmann::json collect_traffic(std::uint32_t run, const std::vector<std::string>& gone);
  /// Adds the injections recorded in run `run`, and the slot outcomes observed in it (late
  /// broadcasts, held references), to ran_'s timeline of that run.
  void add_to_record(std::uint32_t run, const nlohmann::json& injections,
                     const std::vector<core::ChannelEvent>& observed);
  /// Tick(k).slot_deadline: 0 unless the clock is a deadline clock.
  double slot_deadline(const core::Schedule& schedule, int k) const;
  /// With --ros2: instant k's positions p_i,k (and headings), agent by agent, stamped t_k.
  void publish_formation(const output::InstantRecord& instant);

  runtime::ProcessOptions process_;
  OrchestratorOptions options_;
  core::Scenario scenario_;
  /// What ran: scenario_ with every injected event in its run's timeline (DIR/scenario.json).
  core::Scenario ran_;
  runtime::Inbox<Event> inbox_;
  std::uint32_t control_seq_ = 0;
  bool interrupted_ = false;                 ///< the run ended on SIGINT / SIGTERM
  std::atomic<std::uint64_t> impostors_{0};  ///< reports of one agent written by another
  TrafficLedger traffic_;  ///< each run's DDS traffic from the processes' cumulative counters
  std::unique_ptr<idl::Participant> node_;
  Clock::time_point joined_;  ///< when node_ joined the domain
  idl::Writer<idl::TickMsg>* tick_writer_ = nullptr;
  idl::Writer<idl::ControlMsg>* control_writer_ = nullptr;
  idl::Writer<idl::AgentRestoreMsg>* restore_writer_ = nullptr;
  idl::Writer<idl::ChannelRestoreMsg>* channel_restore_writer_ = nullptr;
  std::unique_ptr<idl::Ros2Node> ros2_;  ///< --ros2, on node_: goes before it
  idl::Ros2Writer<idl::ros2::PoseArrayMsg>* formation_writer_ = nullptr;
  RejoinAnswers rejoins_;  ///< the rejoins answered, and those told to wait
};

}  // namespace otaform::orchestrator
