#pragma once
/// Joining again when DDS Security's handshakes stall. Fast DDS 2.9's PKI-DH handshake can stall
/// for good between two participants on a loaded machine: seen on 2 cores with a CPU hog and
/// three secured deployments side by side, a deployment whose orchestrator heard 4 of its 5
/// processes in 30 s, and an insider whose broadcasts the channel never matched in 20 s. A new
/// participant (a new GUID) starts new handshakes with every other one, and those do complete.
/// So a secured process that has not matched what it needs within its attempt's window leaves
/// the domain and joins again, as often as it takes; an unsecured one waits as before (its
/// discovery does not stall, and a new participant would only cost discovery time). The window
/// doubles from attempt to attempt (8, 16, then 32 s each): a new participant costs every other
/// one a handshake, and on a starved machine a fixed window shorter than the handshakes would
/// restart them for ever.
/// Used by the agent and channel processes before they are ready, and by `otaform inject`.

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <string>
#include <utility>

namespace otaform::runtime {

/// How long a secured participant's first attempt waits for its matches before it joins again:
/// well above a secured start on a loaded machine (2–4 s for 6 processes on 2 cores beside a CPU
/// hog).
inline constexpr std::chrono::milliseconds kSecuredJoinAttempt{8000};
/// The longest window of a later attempt.
inline constexpr std::chrono::milliseconds kSecuredJoinAttemptMax{32000};

/// The window of attempt `attempt` (1, 2, ...): kSecuredJoinAttempt doubled each attempt, at
/// most kSecuredJoinAttemptMax.
/// `first` doubled for each attempt after the first (1, 2, ...), at most kSecuredJoinAttemptMax.
inline std::chrono::milliseconds doubled_window(std::chrono::milliseconds first, int attempt) {
  std::chrono::milliseconds window = first;
  for (int i = 1; i < attempt && window < kSecuredJoinAttemptMax; ++i) window *= 2;
  return std::min(window, kSecuredJoinAttemptMax);
}

inline std::chrono::milliseconds secured_join_window(int attempt) {
  return doubled_window(kSecuredJoinAttempt, attempt);
}

/// A late joiner's first window over shared memory without security (`otaform inject`), doubled
/// each attempt up to kSecuredJoinAttemptMax. Fast DDS 2.9's shared-memory transport leaves a
/// newcomer unreached at times: of 16 injects started at once against a running deployment,
/// 0 to 3 found no channel within 10 s (measured: 6 of 128 over 8 crowds on an idle machine, 64 of
/// 512 beside a CPU hog), while a new participant (a new GUID, another participant id and its
/// ports) is reached in the usual 0.3 s. Plain discovery takes 0.3 s, 1–2 s on a loaded machine.
inline constexpr std::chrono::milliseconds kLateJoinAttempt{3000};

/// The window of attempt `attempt` of a late joiner: secured_join_window under DDS Security,
/// else kLateJoinAttempt doubled each attempt, at most kSecuredJoinAttemptMax.
inline std::chrono::milliseconds late_join_window(bool secured, int attempt) {
  return secured ? secured_join_window(attempt) : doubled_window(kLateJoinAttempt, attempt);
}

/// The attempts of one process to be matched: due() says when the current one is over (and
/// tells the log of a wait that is long).
class SecuredJoin {
 public:
  using Clock = std::chrono::steady_clock;

  /// secure: whether the participant runs under DDS Security (else due() is never true).
  /// who: names the process in the log line ("agent 3", "channel").
  SecuredJoin(bool secure, std::string who) : secure_(secure), who_(std::move(who)) {}

  /// True when a secured attempt has lasted its window (secured_join_window): it is logged
  /// (with `missing`, what did not match) and the next attempt begins; the caller then joins
  /// again.
  /// Unsecured, a wait that lasts kSlowJoin is logged once (with `missing`), and it goes on.
  bool due(const std::string& missing) {
    if (!secure_) {
      if (!told_ && Clock::now() >= started_ + kSlowJoin) {
        spdlog::info("{}: {} not matched after {} s; still waiting", who_, missing,
                     kSlowJoin.count() / 1000.0);
        told_ = true;
      }
      return false;
    }
    if (Clock::now() < ends_) return false;
    spdlog::warn(
        "{}: {} not matched within {} s (attempt {}; DDS Security handshakes can stall): joining "
        "again as a new participant",
        who_, missing, secured_join_window(attempt_).count() / 1000.0, attempt_);
    ++attempt_;
    ends_ = Clock::now() + secured_join_window(attempt_);
    return true;
  }

 private:
  static constexpr std::chrono::milliseconds kSlowJoin{5000};

  bool secure_;
  std::string who_;
  int attempt_ = 1;
  bool told_ = false;
  Clock::time_point started_ = Clock::now();
  Clock::time_point ends_ = started_ + kSecuredJoinAttempt;
};

}  // namespace otaform::runtime
