#include "orchestrator/stall_watch.h"

#include <gtest/gtest.h>

#include <chrono>

namespace otaform::orchestrator {
namespace {

using std::chrono::seconds;
using Verdict = StallWatch::Verdict;
const StallWatch::Clock::time_point kWatchStart =
    StallWatch::Clock::time_point() + std::chrono::hours(1);

TEST(StallWatch, SilenceStallsAfterTheRoundTimeoutSinceTheLastProgress) {
  StallWatch watch(seconds(5), std::nullopt, kWatchStart);

  EXPECT_EQ(watch.silent(kWatchStart + seconds(4), false), Verdict::kWaiting);
  EXPECT_EQ(watch.silent(kWatchStart + seconds(5), false), Verdict::kStalled);
  watch.progress(kWatchStart + seconds(3));
  EXPECT_EQ(watch.silent(kWatchStart + seconds(7), false), Verdict::kWaiting);
  EXPECT_EQ(watch.silent(kWatchStart + seconds(8), false), Verdict::kStalled);
  EXPECT_EQ(watch.stall_after(), seconds(5));
}

TEST(StallWatch, ATickWaitingForItsTimeIsNeverAStall) {
  StallWatch watch(seconds(5), std::nullopt, kWatchStart);

  EXPECT_EQ(watch.silent(kWatchStart + seconds(60), true), Verdict::kWaiting);
  EXPECT_EQ(watch.silent(kWatchStart + seconds(60), false), Verdict::kStalled);
}

TEST(StallWatch, WithRejoinsItWaitsUpToTheRejoinTimeoutAndSaysSoOncePerSilence) {
  StallWatch watch(seconds(5), seconds(120), kWatchStart);

  EXPECT_EQ(watch.silent(kWatchStart + seconds(1), false), Verdict::kWaiting);
  EXPECT_EQ(watch.silent(kWatchStart + seconds(5), false), Verdict::kAwaitingRejoinNow);
  EXPECT_EQ(watch.silent(kWatchStart + seconds(6), false), Verdict::kAwaitingRejoin);
  EXPECT_EQ(watch.silent(kWatchStart + seconds(119), false), Verdict::kAwaitingRejoin);
  EXPECT_EQ(watch.silent(kWatchStart + seconds(120), false), Verdict::kStalled);
  EXPECT_EQ(watch.stall_after(), seconds(120));
  // A rejoin came back: the next silence is said again.
  watch.progress(kWatchStart + seconds(30));
  EXPECT_EQ(watch.silent(kWatchStart + seconds(34), false), Verdict::kWaiting);
  EXPECT_EQ(watch.silent(kWatchStart + seconds(35), false), Verdict::kAwaitingRejoinNow);
  EXPECT_EQ(watch.silent(kWatchStart + seconds(149), false), Verdict::kAwaitingRejoin);
  EXPECT_EQ(watch.silent(kWatchStart + seconds(150), false), Verdict::kStalled);
}

}  // namespace
}  // namespace otaform::orchestrator
