#pragma once
/// ChannelNode (otaform-channel): the wireless multiple-access channel as a service. A DDS
/// adapter around core::ChannelRound (the simulator's round: core::ChannelModel draws, slot-by-slot
/// superposition): per round it gathers the Broadcasts and publishes the Aggregates (or
/// LinkMessages) and a ChannelReport; it also takes otaform inject's ChannelCommands.
/// (protocol: docs/runtime.md#otaform-channel)

#include <atomic>
#include <chrono>
#include <deque>
#include <filesystem>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "channel/commands.h"
#include "channel/round_messages.h"
#include "channel/slot_policy.h"
#include "core/channel_round.h"
#include "core/scenario.h"
#include "core/schedule.h"
#include "idl/messages.h"
#include "idl/participant.h"
#include "idl/validate.h"
#include "runtime/exit_codes.h"
#include "runtime/inbox.h"
#include "runtime/lifecycle.h"
#include "runtime/process_options.h"

namespace otaform::channel {

class ChannelNode {
 public:
  /// rejoin: take over the run in progress from a lost channel service (otaform-channel --rejoin).
  explicit ChannelNode(const runtime::ProcessOptions& options, bool rejoin = false);
  /// Serves until a shutdown or abort Control (or a signal); returns the process exit code:
  /// runtime::kExitAborted after "abort", else kExitOk.
  int run();

 private:
  using Event =
      std::variant<idl::TickMsg, idl::BroadcastMsg, idl::ChannelCommandMsg, idl::ChannelRestoreMsg>;
  using Clock = SteadyClock;
  struct PendingRound {
    std::optional<idl::TickMsg> tick;
    std::vector<std::optional<idl::BroadcastMsg>> broadcasts;
    int received = 0;
    std::optional<Clock::time_point> closes_at;  ///< deadline clock: when the slot closes
  };

  /// Joins the domain as a new participant (the one before, if any, leaves first): its
  /// writers, its readers and Status "starting".
  void join();
  /// Over shm, a second participant on UDP loopback with the command reader and an answer
  /// writer: the door for late joiners (`otaform inject`, idl::late_joiner_transport), so that
  /// they take none of the domain's shared-memory participant ids. Fast DDS 2.9 cannot be asked
  /// to do it with one participant: given shm and UDP it listens for participant announcements
  /// on UDP multicast only, so the deployment's shm-only processes would never find it.
  void open_door();
  void on_tick(const idl::TickMsg& tick);
  void on_broadcast(const idl::BroadcastMsg& msg);
  void on_command(const idl::ChannelCommandMsg& msg);
  /// The orchestrator's answer to this process's rejoin (--rejoin): the round and the events to
  /// take over. Returns whether it took over (else it logged why).
  bool on_restore(const idl::ChannelRestoreMsg& msg);
  /// The ack of a new command: validates it against the run in progress and, when accepted,
  /// adds it to that run's timeline.
  idl::ChannelCommandAckMsg apply_command(const idl::ChannelCommandMsg& msg);
  PendingRound& pending(idl::RoundId id);
  /// t_0..t_K of run `run` (kept for the latest run asked for).
  const core::Schedule& schedule_of(std::uint32_t run);
  /// True (logged, counted) for a round beyond what lockstep can have in flight.
  bool too_far_ahead(idl::RoundId id, const char* what);
  static constexpr std::uint32_t kLookahead = 2;
  static constexpr std::uint32_t kDeadlineLookahead = 256;
  /// Deadline clock, a tick of round `next` in: the rounds of the current run before it whose
  /// ticks never came (lost while this process was stopped or starved: the tick history keeps
  /// only the latest) get their tick from the schedule, their slots closed at once. When `next`
  /// is of a later run, that is every round left, the final one included.
  void close_skipped(idl::RoundId next, double slot_deadline);
  /// Runs every round whose tick and broadcasts are all in (or whose slot has closed), in order.
  void advance();
  /// Whether the slot of `round` (its tick in) is closed at `now`.
  bool closed(const PendingRound& round, Clock::time_point now) const;
  /// When the slot of the current round closes (nullopt: no deadline is running).
  std::optional<Clock::time_point> next_close() const;
  void start_run(std::uint32_t run);
  /// --on-fault continue (Tick.agent_lease > 0), closing the slot of `tick`: the agents whose
  /// lease ran out (AgentLeases::expire) leave the run from the next round, as timeline events
  /// named in that round's ChannelReport (issuer "channel", with its cause), like an injection.
  void depart_silent(const idl::TickMsg& tick);
  /// A broadcast of an agent that is away, in time for its round's slot: it is back from that
  /// round (a timeline join with the state it broadcast).
  void take_back(const idl::BroadcastMsg& msg);
  /// A timeline event of the channel's own (a departure or a return), recorded like an
  /// injection: {issuer "channel", seq, cause, agent, event}.
  void record_own_event(std::uint32_t run, const core::ChannelEvent& event, std::size_t agent,
                        const std::string& cause);
  void superpose_round(const idl::TickMsg& tick, const PendingRound& round);

  core::Scenario scenario_;
  runtime::Inbox<Event> inbox_;
  idl::RoundId current_{};                  ///< the next round to run
  std::optional<std::uint32_t> round_run_;  ///< the run round_ belongs to
  /// The channel round (core/channel_round.h) of run round_run_, its injections included.
  std::unique_ptr<core::ChannelRound> round_;
  core::RoundOutcome outcome_;  ///< the last round's, its storage reused
  /// The receivers each Aggregate sample is for (runtime::aggregate_samples of the agent
  /// processes' receiver readers when the service became ready): one sample per group a round.
  std::vector<std::pair<int, int>> aggregate_groups_;
  std::map<std::uint32_t, std::vector<Injection>> injections_;  ///< accepted, by run
  CommandAnswers answers_;  ///< by (issuer, seq): a command that comes again is answered as before
  std::filesystem::path base_dir_;  ///< trace files of commands are relative to the scenario
  std::map<std::pair<std::uint32_t, std::uint32_t>, PendingRound> pending_;
  std::unique_ptr<core::Schedule> schedule_;
  std::uint32_t schedule_run_ = 0;
  std::optional<idl::RoundId> latest_tick_;  ///< the latest tick that arrived
  bool deadline_ = false;                    ///< the latest tick carried a slot deadline
  std::uint64_t rejected_ = 0;
  std::uint64_t late_arrivals_ = 0;  ///< broadcasts that came after their slot closed
  AgentLeases leases_;               ///< the agents of run round_run_: heard, out of the run, back
  std::uint32_t own_events_ = 0;     ///< seq of the channel's own events (departures, returns)
  /// Rejoin: the nonce of this process's Status "rejoining"; awaiting the restore while set.
  std::optional<std::uint32_t> rejoin_nonce_;
  std::vector<Event> before_restore_;           ///< rejoin: what came before the restore, in order
  Clock::time_point last_wake_ = Clock::now();  ///< the serve loop's last pass
  std::atomic<std::uint64_t> impostors_{0};     ///< samples of one agent written by another
  runtime::Lifecycle lifecycle_;  ///< Control, signals, the orchestrator's watch: the exit code
  idl::ParticipantOptions participant_options_;
  std::unique_ptr<idl::Participant> node_;
  idl::Writer<idl::AggregateMsg>* aggregate_writer_ = nullptr;
  idl::Writer<idl::LinkMsg>* link_writer_ = nullptr;
  idl::Writer<idl::ChannelReportMsg>* report_writer_ = nullptr;
  idl::Writer<idl::ChannelCommandAckMsg>* ack_writer_ = nullptr;
  std::unique_ptr<idl::Participant> door_;  ///< open_door; null on other transports
  idl::Writer<idl::ChannelCommandAckMsg>* door_ack_writer_ = nullptr;
};

}  // namespace otaform::channel
