#include "core/backoff.h"

#include <gtest/gtest.h>

#include <chrono>
#include <vector>

namespace {

using otaform::core::Backoff;
using std::chrono::milliseconds;

std::vector<milliseconds> pauses(Backoff& backoff, int count) {
  std::vector<milliseconds> seen;
  for (int i = 0; i < count; ++i) {
    seen.push_back(backoff.next());
    backoff.pause();
  }
  return seen;
}

TEST(Backoff, StartsAtAMillisecondAndDoublesUpToTheCap) {
  Backoff backoff(milliseconds(10));
  EXPECT_EQ(pauses(backoff, 6),
            (std::vector<milliseconds>{milliseconds(1), milliseconds(2), milliseconds(4),
                                       milliseconds(8), milliseconds(10), milliseconds(10)}));
}

TEST(Backoff, TheDefaultCapIsATenthOfASecond) {
  Backoff backoff;
  pauses(backoff, 8);  // 1 + 2 + ... + 64 ms, then 100
  EXPECT_EQ(backoff.next(), milliseconds(100));
  EXPECT_EQ(Backoff::kDefaultCap, milliseconds(100));
}

TEST(Backoff, ResetStartsOverAtAMillisecond) {
  Backoff backoff(milliseconds(8));
  pauses(backoff, 5);
  ASSERT_EQ(backoff.next(), milliseconds(8));
  backoff.reset();
  EXPECT_EQ(pauses(backoff, 3),
            (std::vector<milliseconds>{milliseconds(1), milliseconds(2), milliseconds(4)}));
}

TEST(Backoff, PauseAtMostSleepsNoLongerThanTheLimitAndStillDoubles) {
  Backoff backoff(milliseconds(64));
  for (int i = 0; i < 6; ++i) backoff.pause_at_most(milliseconds(0));  // 1, 2, ..., 32 announced
  EXPECT_EQ(backoff.next(), milliseconds(64));
  const auto start = std::chrono::steady_clock::now();
  backoff.pause_at_most(milliseconds(0));
  EXPECT_LT(std::chrono::steady_clock::now() - start, milliseconds(64));
  EXPECT_EQ(backoff.next(), milliseconds(64));
}

TEST(Backoff, PauseSleepsAtLeastThePauseItAnnounced) {
  Backoff backoff(milliseconds(16));
  for (int i = 0; i < 4; ++i) backoff.pause();  // 1 + 2 + 4 + 8 ms
  const milliseconds announced = backoff.next();
  const auto start = std::chrono::steady_clock::now();
  backoff.pause();
  EXPECT_GE(std::chrono::steady_clock::now() - start, announced);
}

}  // namespace
