#pragma once
/// A process's loop that was stopped or starved (SIGSTOP, a CPU hog) for a gap must not blame the
/// peers it heard nothing from over the gap: the times it last heard them move forward by it
/// (the channel's agent lease, channel/slot_policy.h). Only times from before the gap move:
/// one refreshed while the loop was away (a sample handled late in the same pass) is already
/// recent, and moving it too would put it in the future ("-24.07 s after it was last heard").

#include <algorithm>
#include <chrono>
#include <vector>

namespace otaform::runtime {

/// The loop ran at `last_pass` and again at `now`: every time in `heard` from before
/// `last_pass` moves forward by the gap (never past `now`).
template <class Clock>
void forgive_stopped_gap(std::vector<typename Clock::time_point>& heard,
                         typename Clock::time_point last_pass, typename Clock::time_point now) {
  const auto gap = now - last_pass;
  for (auto& t : heard) {
    if (t < last_pass) t = std::min(t + gap, now);
  }
}

}  // namespace otaform::runtime
