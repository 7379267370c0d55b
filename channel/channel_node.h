#pragma once
/// otaform-channel: the wireless multiple-access channel as a service. Per round it gathers every
/// agent's Broadcast, draws the round's channel from the scenario's model (core::ChannelModel,
/// the same object the simulator uses), superposes slot by slot (normalization slot included)
/// and publishes one Aggregate per receiver, or, for the node-to-node baseline, one LinkMessage
/// per active link; then a ChannelReport with the round's counts and H_k.
///
/// Channel commands (otaform inject) change the channel of the run in progress: a command is
/// validated like a timeline entry, added to the run's timeline from the next round the channel
/// has not yet drawn (or the later round it names), and answered with a ChannelCommandAck; the
/// ChannelReport of the round where it takes effect carries it, so the metrics name that round.
/// The run is then exactly the run of the scenario with that event in its timeline.

#include <atomic>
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

#include "core/channel_round.h"
#include "core/scenario.h"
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
  explicit ChannelNode(const runtime::ProcessOptions& options);
  /// Serves until a shutdown or abort Control (or a signal); returns the process exit code:
  /// runtime::kExitAborted after "abort", else kExitOk.
  int run();

 private:
  using Event = std::variant<idl::TickMsg, idl::BroadcastMsg, idl::ChannelCommandMsg>;
  /// An accepted command: its event and how the report names it ({issuer, seq, event}).
  struct Injection {
    core::ChannelEvent event;
    nlohmann::json record;
  };
  struct PendingRound {
    std::optional<idl::TickMsg> tick;
    std::vector<std::optional<idl::BroadcastMsg>> broadcasts;
    int received = 0;
  };

  void on_tick(const idl::TickMsg& tick);
  void on_broadcast(const idl::BroadcastMsg& msg);
  void on_command(const idl::ChannelCommandMsg& msg);
  /// The ack of a new command: validates it against the run in progress and, when accepted,
  /// adds it to that run's timeline.
  idl::ChannelCommandAckMsg apply_command(const idl::ChannelCommandMsg& msg);
  PendingRound& pending(idl::RoundId id);
  /// True (logged, counted) for a round beyond what lockstep can have in flight.
  bool too_far_ahead(idl::RoundId id, const char* what);
  static constexpr std::uint32_t kLookahead = 2;
  /// Runs every round whose tick and broadcasts are all in, in order.
  void advance();
  void start_run(std::uint32_t run);
  void superpose_round(const idl::TickMsg& tick, const PendingRound& round);

  core::Scenario scenario_;
  runtime::Inbox<Event> inbox_;
  idl::RoundId current_{};                  ///< the next round to run
  std::optional<std::uint32_t> round_run_;  ///< the run round_ belongs to
  /// The channel round (core/channel_round.h) of run round_run_, its injections included.
  std::unique_ptr<core::ChannelRound> round_;
  core::RoundOutcome outcome_;  ///< the last round's, its storage reused
  std::map<std::uint32_t, std::vector<Injection>> injections_;  ///< accepted, by run
  /// Answers by (issuer, seq), the oldest forgotten beyond kAnswersKept (bounded memory under a
  /// flood of commands; a repeat older than that is answered anew, and refused if it was applied
  /// to a round that has passed).
  std::map<std::pair<std::string, std::uint32_t>, idl::ChannelCommandAckMsg> answered_;
  std::deque<std::pair<std::string, std::uint32_t>> answer_order_;
  static constexpr std::size_t kAnswersKept = 4096;
  /// Each accepted command rebuilds the run's channel model with one more event: bounded.
  static constexpr std::size_t kMaxInjectionsPerRun = 256;
  std::filesystem::path base_dir_;  ///< trace files of commands are relative to the scenario
  std::map<std::pair<std::uint32_t, std::uint32_t>, PendingRound> pending_;
  std::uint64_t rejected_ = 0;
  std::atomic<std::uint64_t> impostors_{0};  ///< samples of one agent written by another
  runtime::Lifecycle lifecycle_;  ///< Control, signals, the orchestrator's watch: the exit code
  std::unique_ptr<idl::Participant> node_;
  idl::Writer<idl::AggregateMsg>* aggregate_writer_ = nullptr;
  idl::Writer<idl::LinkMsg>* link_writer_ = nullptr;
  idl::Writer<idl::ChannelReportMsg>* report_writer_ = nullptr;
  idl::Writer<idl::ChannelCommandAckMsg>* ack_writer_ = nullptr;
};

}  // namespace otaform::channel
