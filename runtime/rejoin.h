#pragma once
/// A process started in place of a lost one (otaform-agent / otaform-channel --rejoin): it
/// announces itself with Status "rejoining" ({"nonce": N}) and waits for the orchestrator's
/// answer (AgentRestore, ChannelRestore), in one place for both (docs/runtime.md, "Lost agents").

#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <random>
#include <string>

#include "idl/participant.h"
#include "runtime/exit_codes.h"
#include "runtime/inbox.h"
#include "runtime/lifecycle.h"

namespace otaform::runtime {

/// How long a rejoining process waits for the orchestrator's answer.
inline constexpr std::chrono::seconds kRejoinAnswerTimeout{30};

/// A nonzero random nonce: tells this process's rejoin from an earlier one under the same name.
inline std::uint32_t rejoin_nonce() {
  std::random_device entropy;
  return std::uniform_int_distribution<std::uint32_t>(1)(entropy);
}

/// The detail of a Status "rejoining": {"nonce": N}.
inline std::string rejoin_detail(std::uint32_t nonce) {
  return nlohmann::json{{"nonce", nonce}}.dump();
}

/// The readers by which a process follows the run's clock and keeps its place: the Tick (the
/// lifecycle watches it: an orchestrator gone) and, when `rejoining`, the orchestrator's answers
/// (`Restore`: AgentRestoreMsg, ChannelRestoreMsg); else the lifecycle watches the name (a stray
/// namesake steps back). `push` takes each sample (into the process's inbox); `ticks` filters
/// the Ticks (ReaderOptions::agent_ticks).
template <class Restore, class Push>
void follow_clock(idl::Participant& node, Lifecycle& lifecycle, bool rejoining, const Push& push,
                  const idl::ReaderOptions& ticks = {}) {
  lifecycle.watch(
      node.create_reader<idl::TickMsg>([push](const idl::TickMsg& m) { push(m); }, ticks));
  if (rejoining) {
    node.create_reader<Restore>([push](const Restore& m) { push(m); });
  } else {
    lifecycle.watch_name(node);
  }
}

/// Calls `announce()` (it publishes the Status "rejoining" of each name the process rejoins as,
/// with its nonce: rejoin_detail), again every second until answered (a Status or an answer can
/// be lost to a participant the other side has not fully discovered yet), and hands every event
/// of `inbox` to `on_event` until `answered()`. Returns nullopt once answered, else the exit code
/// to end with: the lifecycle's when it is stopping, kExitRefused after kRejoinAnswerTimeout
/// (logged, naming `who`).
template <class Event, class Announce, class OnEvent, class Answered>
std::optional<int> await_rejoin_answer(idl::Participant& node, Lifecycle& lifecycle,
                                       Inbox<Event>& inbox, const std::string& who,
                                       Announce&& announce, OnEvent&& on_event,
                                       Answered&& answered) {
  using Steady = std::chrono::steady_clock;
  spdlog::info("{} rejoining on domain {}: waiting for the orchestrator's answer", who,
               node.domain());
  const auto until = Steady::now() + kRejoinAnswerTimeout;
  auto announced = Steady::time_point();
  while (!answered()) {
    if (lifecycle.stopping()) return lifecycle.exit_code();
    const auto now = Steady::now();
    if (now >= until) {
      spdlog::error(
          "{}: no answer to the rejoin from an orchestrator of this deployment within {} s (is "
          "the run still going, with --on-fault continue?)",
          who, kRejoinAnswerTimeout.count());
      return kExitRefused;
    }
    if (now - announced >= std::chrono::seconds(1)) {
      announce();
      announced = now;
    }
    if (auto event = inbox.pop_for(std::chrono::milliseconds(100))) on_event(std::move(*event));
  }
  return std::nullopt;
}

}  // namespace otaform::runtime
