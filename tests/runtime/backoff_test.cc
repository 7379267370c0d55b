#include "runtime/backoff.h"

#include <gtest/gtest.h>

#include <chrono>
#include <vector>

namespace {

using otaform::runtime::Backoff;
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

TEST(Backoff, PauseSleepsAtLeastThePauseItAnnounced) {
  Backoff backoff(milliseconds(16));
  for (int i = 0; i < 4; ++i) backoff.pause();  // 1 + 2 + 4 + 8 ms
  const milliseconds announced = backoff.next();
  const auto start = std::chrono::steady_clock::now();
  backoff.pause();
  EXPECT_GE(std::chrono::steady_clock::now() - start, announced);
}

}  // namespace
