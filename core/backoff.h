#pragma once
/// Pauses of a loop that polls for something to happen (discovery: the matches a process waits
/// for before it says ready): the first pause a millisecond, each next one twice the last, up to
/// a cap. A match that comes at once is seen at once; a process that waits long wakes once a
/// cap (10 times a second at the default). The processes' wait loops use it, and
/// idl::detail::poll_until (capped at 20 ms) for the endpoint waits.
///
/// The cap is what matters at scale: a hundred agent processes that wait for their matches wake
/// 1000 times a second between them, not 5000 as with the fixed 20 ms polls before. Measured on
/// this 2-core machine, one agent waiting for its channel service (perf stat, 10 s): 0.69 ms of
/// CPU and 11 context switches a second, against 1.77 ms and 50 with 20 ms polls. (The discovery
/// of 100 agent processes took as long either way, 11-17 s: Fast DDS's own traffic dominates;
/// bench/README.md.)

#include <algorithm>
#include <chrono>
#include <thread>

namespace otaform::core {

class Backoff {
 public:
  static constexpr std::chrono::milliseconds kDefaultCap{100};

  explicit Backoff(std::chrono::milliseconds cap = kDefaultCap) : cap_(cap) {}

  /// The pause the next pause() sleeps.
  std::chrono::milliseconds next() const { return next_; }

  /// Sleeps next(), then doubles it (up to the cap).
  void pause() { pause_at_most(next_); }

  /// Sleeps next() or `limit` if that is shorter (the time left before a deadline), then
  /// doubles next() (up to the cap).
  void pause_at_most(std::chrono::steady_clock::duration limit) {
    std::this_thread::sleep_for(std::min<std::chrono::steady_clock::duration>(next_, limit));
    next_ = std::min(next_ * 2, cap_);
  }

  /// Back to a millisecond: something happened, the next change may come soon too.
  void reset() { next_ = std::chrono::milliseconds(1); }

 private:
  std::chrono::milliseconds cap_;
  std::chrono::milliseconds next_{1};
};

}  // namespace otaform::core
