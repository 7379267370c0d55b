#pragma once
/// The orchestrator's answers to rejoins, apart from DDS: which Status asks, what an accepted or
/// refused agent or channel service is told, what summary.json's `restarts` records of it, and
/// when an answer goes out again. orchestrator/rejoin_policy.h decides; this says it.

#include <chrono>
#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <variant>

#include "core/schedule.h"
#include "idl/messages.h"
#include "orchestrator/process_places.h"
#include "orchestrator/rejoin_policy.h"

namespace otaform::orchestrator {

/// A rejoin: the asking process's Status name and the nonce of its Status "rejoining".
using RejoinKey = std::pair<std::string, std::uint32_t>;

/// The nonce of a Status "rejoining" whose detail is {"nonce": N} (N unsigned); nullopt for any
/// other Status, or one whose detail says no nonce.
std::optional<std::uint32_t> rejoin_nonce(const idl::StatusMsg& status);

/// Agent `agent`'s answer in run `run`. Accepted, it resumes from `last` (its latest report:
/// round, t, state, reference), at the next tick under a deadline clock (`deadline`); refused
/// (or told to wait), the decision's reason. `last` may be null only when not accepted.
idl::AgentRestoreMsg agent_restore_answer(std::uint32_t run, std::uint32_t nonce, int agent,
                                          const RejoinDecision& decision,
                                          const idl::AgentReportMsg* last, bool deadline);

/// The channel service's answer in run `run`. Accepted, it takes over at the first round not
/// reported (`first_unreported`) with the timeline events reported so far (`reported_events`, a
/// JSON array, as ChannelReportMsg::injected has them); refused, the decision's reason.
idl::ChannelRestoreMsg channel_restore_answer(std::uint32_t run, std::uint32_t nonce,
                                              const RejoinDecision& decision, int first_unreported,
                                              const nlohmann::json& reported_events);

/// What summary.json's `restarts` lists for an accepted answer once its process reports:
/// {agent, round, t} for an agent under a lockstep or paced clock, nullopt under a deadline clock
/// (the run went on without it; its return is in `returns`); {process "channel", round, t} for
/// the channel service, t from `schedule`.
std::optional<nlohmann::json> restart_record(const idl::AgentRestoreMsg& accepted);
nlohmann::json restart_record(const idl::ChannelRestoreMsg& accepted,
                              const core::Schedule& schedule);

/// The answers sent, by rejoin, and when each last went out: one goes out again while its
/// process still says "rejoining" kResendAfter later (an answer to a participant not yet fully
/// discovered can be lost). And the rejoins told to wait, each said once.
class RejoinAnswers {
 public:
  using Clock = std::chrono::steady_clock;
  using Answer = std::variant<idl::AgentRestoreMsg, idl::ChannelRestoreMsg>;
  static constexpr std::chrono::seconds kResendAfter{1};

  bool answered(const RejoinKey& key) const { return sent_.count(key) != 0; }
  /// `key`'s answer if it was answered at least kResendAfter before `now` (then marked sent at
  /// `now`); nullptr if it was not answered, or too recently.
  const Answer* resend_due(const RejoinKey& key, Clock::time_point now);
  /// `answer` went out for `key` at `now`.
  void sent(const RejoinKey& key, Answer answer, Clock::time_point now);
  /// True the first time `key` is told to wait (to say so once), false after.
  bool first_wait(const RejoinKey& key) { return waiting_.insert(key).second; }

 private:
  struct Sent {
    Answer answer;
    Clock::time_point at;
  };
  std::map<RejoinKey, Sent> sent_;
  std::set<RejoinKey> waiting_;
};

/// summary.json's `restarts`: each accepted replacement's restart, recorded once it reports (per
/// place the latest accepted: one that died before it reported records nothing).
class PendingRestarts {
 public:
  /// A replacement of `place` was accepted; `record` is its restart (restart_record).
  void accepted(Place place, nlohmann::json record) { pending_[place] = std::move(record); }
  /// `place`'s replacement reported (ProcessPlaces::reported said so): its restart is recorded.
  void took_place(Place place);
  const nlohmann::json& restarts() const { return restarts_; }

 private:
  std::map<Place, nlohmann::json> pending_;
  nlohmann::json restarts_ = nlohmann::json::array();
};

}  // namespace otaform::orchestrator
