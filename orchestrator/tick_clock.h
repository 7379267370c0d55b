#pragma once
/// When Tick(k) of a run goes out: the orchestrator's sampling clock, apart from DDS.
///
/// A tick is first released, then due. Lockstep (real_time_factor = 0): Tick(0) at the start,
/// Tick(k+1) once round k is complete (its ChannelReport is in), due at once: as fast as rounds
/// complete. Paced (real_time_factor f > 0): released the same way, due no earlier than
/// start + (t_k - t_0) / f (1 = real time, 10 = ten times faster). The numbers are the same either
/// way. Deadline: every tick is released at the start and due at start + (t_k - t_0) / f, whether
/// the reports are in or not. The round loop only asks take_due() what to send now and
/// next_due() when to wake up: the clocks differ in what is released when, not in the loop.

#include <chrono>
#include <optional>

#include "core/schedule.h"

namespace otaform::orchestrator {

class TickClock {
 public:
  using Clock = std::chrono::steady_clock;

  /// `schedule` (t_0..t_K, K = schedule.rounds()) must outlive the clock.
  /// real_time_factor >= 0 (0: lockstep); deadline: every tick due on time (needs a factor > 0).
  TickClock(const core::Schedule& schedule, double real_time_factor, bool deadline = false);

  /// The run starts at `at`: Tick(0) is released, due at `at`.
  void start(Clock::time_point at);
  /// Round k is complete (ChannelReport(k) is in): releases Tick(k+1). Any other round than that
  /// of the last released tick (one already complete, one not begun, k >= K) changes nothing.
  void round_complete(int k);

  /// The next released tick whose time has come at `now`, marked sent; nullopt when none is.
  /// Ticks come out in order, each once.
  std::optional<int> take_due(Clock::time_point now);
  /// When the next released, unsent tick is due (maybe already past); nullopt when none is
  /// released, i.e. the clock waits for a report. While a tick waits for its time, silence on
  /// the wire is the pacing, not a stall.
  std::optional<Clock::time_point> next_due() const;
  /// start + (t_k - t_0) / real_time_factor; the start itself in lockstep.
  Clock::time_point due_at(int k) const;
  /// Every tick, Tick(K) included, has gone out.
  bool all_sent() const { return sent_ == schedule_.rounds(); }

 private:
  const core::Schedule& schedule_;
  double real_time_factor_;
  bool deadline_;
  Clock::time_point start_{};
  int released_ = -1;  ///< the last tick released (-1: not started)
  int sent_ = -1;      ///< the last tick sent
};

/// Half of round k's period on the wall clock, (t_{k+1} - t_k) / 2 / real_time_factor (the final
/// instant, k = K: half the last period; no rounds: `minimum`), at least `minimum`: a deadline
/// clock's slot deadline unless one is given.
double half_period(const core::Schedule& schedule, int k, double real_time_factor, double minimum);

}  // namespace otaform::orchestrator
