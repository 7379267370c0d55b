#pragma once
/// Whether a run that hears nothing is still fine, waits for a lost process to rejoin, or has
/// stalled: the orchestrator's round-timeout rule, apart from DDS and the clock's own pacing.
///
/// Progress is any sample taken in, and under the lockstep and paced clocks any tick sent (a
/// deadline clock ticks whatever comes back, so its ticks are no progress). Silence for less than
/// the round timeout is waiting. Past it the run has stalled, unless lost processes may rejoin
/// (--on-fault continue with a lockstep or paced clock): then it waits up to the rejoin timeout
/// after the last progress, saying so once per silence, and stalls after that.

#include <chrono>
#include <optional>

namespace otaform::orchestrator {

class StallWatch {
 public:
  using Clock = std::chrono::steady_clock;
  using Duration = Clock::duration;

  enum class Verdict {
    kWaiting,            ///< nothing to do
    kAwaitingRejoinNow,  ///< the round timeout has just passed: say that the run waits
    kAwaitingRejoin,     ///< still waiting for a rejoin (said already)
    kStalled,            ///< the run has failed: nothing for stall_after()
  };

  /// rejoin_timeout: set when lost processes may rejoin.
  StallWatch(Duration round_timeout, std::optional<Duration> rejoin_timeout,
             Clock::time_point start)
      : round_timeout_(round_timeout), rejoin_timeout_(rejoin_timeout), last_progress_(start) {}

  /// Something came in, or a tick went out (not under the deadline clock).
  void progress(Clock::time_point now) {
    last_progress_ = now;
    told_ = false;
  }

  /// Nothing came in until `now`; pacing: a released tick waits for its time (silence on the
  /// wire is then the clock's, never a stall).
  Verdict silent(Clock::time_point now, bool pacing) {
    if (pacing || now - last_progress_ < round_timeout_) return Verdict::kWaiting;
    if (rejoin_timeout_ && now - last_progress_ < *rejoin_timeout_) {
      if (told_) return Verdict::kAwaitingRejoin;
      told_ = true;
      return Verdict::kAwaitingRejoinNow;
    }
    return Verdict::kStalled;
  }

  /// How long a silence lasts before it is a stall.
  Duration stall_after() const { return rejoin_timeout_ ? *rejoin_timeout_ : round_timeout_; }

 private:
  Duration round_timeout_;
  std::optional<Duration> rejoin_timeout_;
  Clock::time_point last_progress_;
  bool told_ = false;
};

}  // namespace otaform::orchestrator
