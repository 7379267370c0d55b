#pragma once
/// otaform-channel: the wireless multiple-access channel as a service. Per round it gathers every
/// agent's Broadcast, draws the round's channel from the scenario's model (core::ChannelModel,
/// the same object the simulator uses), superposes slot by slot (normalization slot included)
/// and publishes one Aggregate per receiver, or, for the node-to-node baseline, one LinkMessage
/// per active link; then a ChannelReport with the round's counts and H_k.

#include <atomic>
#include <map>
#include <memory>
#include <optional>
#include <variant>
#include <vector>

#include "core/channel_model.h"
#include "core/scenario.h"
#include "idl/messages.h"
#include "idl/participant.h"
#include "idl/validate.h"
#include "runtime/inbox.h"
#include "runtime/process_options.h"

namespace otaform::channel {

class ChannelNode {
 public:
  explicit ChannelNode(const runtime::ProcessOptions& options);
  int run();

 private:
  using Event = std::variant<idl::TickMsg, idl::BroadcastMsg>;
  struct PendingRound {
    std::optional<idl::TickMsg> tick;
    std::vector<std::optional<idl::BroadcastMsg>> broadcasts;
    int received = 0;
  };

  void on_tick(const idl::TickMsg& tick);
  void on_broadcast(const idl::BroadcastMsg& msg);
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
  idl::RoundId current_{};  ///< the next round to run
  std::optional<std::uint32_t> model_run_;
  std::unique_ptr<core::ChannelModel> model_;
  std::map<std::pair<std::uint32_t, std::uint32_t>, PendingRound> pending_;
  std::uint64_t rejected_ = 0;
  std::atomic<bool> shutdown_{false};  ///< set by a shutdown/abort Control (DDS thread)
  std::unique_ptr<idl::Participant> node_;
  idl::Writer<idl::AggregateMsg>* aggregate_writer_ = nullptr;
  idl::Writer<idl::LinkMsg>* link_writer_ = nullptr;
  idl::Writer<idl::ChannelReportMsg>* report_writer_ = nullptr;
};

}  // namespace otaform::channel
