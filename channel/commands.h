#pragma once
/// The channel service's answers to channel commands (otaform inject), apart from DDS: whether a
/// command is accepted and from which round (decide_command), and the answers kept for a command
/// that comes again (CommandAnswers). Protocol: docs/runtime.md#channel-commands.

#include <cstddef>
#include <cstdint>
#include <deque>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/scenario.h"
#include "idl/messages.h"
#include "idl/validate.h"

namespace otaform::channel {

/// An accepted command: its event and how the report names it ({issuer, seq, event}); also the
/// channel's own events (departures, returns: {issuer "channel", seq, cause, agent, event}).
struct Injection {
  core::ChannelEvent event;
  nlohmann::json record;
};

/// Each accepted command rebuilds the run's channel model with one more event: bounded.
inline constexpr std::size_t kMaxInjectionsPerRun = 256;

/// The answer to `msg` while round `current` is the next to run, `accepted` commands of that
/// run having been accepted before: refused (ack.reason says why: no run in progress, the run's
/// kMaxInjectionsPerRun taken, a command that is not a channel event this run can take), or
/// accepted from the round it names or `current` (ack.applied_round and applied_t), with the
/// injection to add to the run's timeline. Trace files are relative to `base_dir`.
struct CommandDecision {
  idl::ChannelCommandAckMsg ack;
  std::optional<Injection> injection;  ///< set when accepted
};
CommandDecision decide_command(const idl::ChannelCommandMsg& msg, const core::Scenario& scenario,
                               idl::RoundId current, std::size_t accepted,
                               const std::filesystem::path& base_dir);

/// What a channel service that rejoins (--rejoin) takes over from the orchestrator's accepted
/// answer: the lost service's timeline events as the run's injections (their records as it
/// reported them), the answers its commands got (a command that comes again is answered as
/// before), who its own events took out of the run and brought back, and how many of them there
/// were (the seq of its next own event follows). `error` says why the answer cannot be taken:
/// a run or round not in the scenario, events that are not a JSON array or not events of the run.
struct Takeover {
  std::vector<Injection> injections;
  std::vector<idl::ChannelCommandAckMsg> answers;
  std::vector<std::pair<std::size_t, int>> departures;  ///< (agent, the round it is out from)
  std::vector<std::pair<std::size_t, int>> returns;     ///< (agent, the round it is back from)
  std::uint32_t own_events = 0;
  std::string error;
};
Takeover take_over(const idl::ChannelRestoreMsg& msg, const core::Scenario& scenario,
                   const std::filesystem::path& base_dir);

/// The answers by (issuer, seq), the oldest forgotten beyond `kept` (bounded memory under a
/// flood of commands; a repeat older than that is answered anew, and refused if it was applied
/// to a round that has passed).
class CommandAnswers {
 public:
  using Key = std::pair<std::string, std::uint32_t>;
  explicit CommandAnswers(std::size_t kept = 4096) : kept_(kept) {}

  /// The answer given to `key`, if it is still kept.
  const idl::ChannelCommandAckMsg* find(const Key& key) const;
  /// Keeps `ack` as the answer to `key` (unless one is kept already), forgetting the oldest
  /// beyond `kept`. Returns the answer kept.
  const idl::ChannelCommandAckMsg& remember(const Key& key, idl::ChannelCommandAckMsg ack);
  std::size_t size() const { return answers_.size(); }

 private:
  std::size_t kept_;
  std::map<Key, idl::ChannelCommandAckMsg> answers_;
  std::deque<Key> order_;
};

}  // namespace otaform::channel
