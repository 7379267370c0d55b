#include "runtime/stopped_gap.h"

#include <gtest/gtest.h>

#include <chrono>
#include <vector>

namespace otaform::runtime {
namespace {

using Clock = std::chrono::steady_clock;
using std::chrono::seconds;

TEST(StoppedGap, TimesFromBeforeTheGapMoveByItAndRecentOnesStay) {
  const Clock::time_point t0{};
  const Clock::time_point last_pass = t0 + seconds(10);
  const Clock::time_point now = t0 + seconds(34);  // stopped for 24 s
  // Heard at 9 s and 2 s (before the gap), at 33 s (handled late in this pass, after the gap).
  std::vector<Clock::time_point> heard = {t0 + seconds(9), t0 + seconds(2), t0 + seconds(33)};

  forgive_stopped_gap<Clock>(heard, last_pass, now);

  EXPECT_EQ(heard[0], t0 + seconds(33)) << "silent 1 s before the gap: 1 s now";
  EXPECT_EQ(heard[1], t0 + seconds(26));
  EXPECT_EQ(heard[2], t0 + seconds(33)) << "heard after the gap: it must not move into the future";
  for (const auto& t : heard) EXPECT_LE(t, now);
}

}  // namespace
}  // namespace otaform::runtime
