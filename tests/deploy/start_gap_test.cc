/// deploy::start_gap: the pause between two process starts of a launch.

#include <gtest/gtest.h>

#include "deploy/local_launcher.h"

namespace {

using otaform::deploy::kSecuredStartGap;
using otaform::deploy::kStartGapAtScale;
using otaform::deploy::kStartGapProcesses;
using otaform::deploy::LaunchOptions;
using otaform::deploy::start_gap;
using std::chrono::milliseconds;

TEST(StartGap, NoneBelowTheScaleThresholdAndTheMeasuredGapFromItOn) {
  const LaunchOptions options;
  EXPECT_EQ(start_gap(options, 1), milliseconds(0));
  EXPECT_EQ(start_gap(options, kStartGapProcesses - 1), milliseconds(0));
  EXPECT_EQ(start_gap(options, kStartGapProcesses), kStartGapAtScale);
  EXPECT_EQ(start_gap(options, 1000), kStartGapAtScale);
}

TEST(StartGap, TheOptionWinsEitherWay) {
  LaunchOptions options;
  options.start_gap_ms = 0;
  EXPECT_EQ(start_gap(options, 100), milliseconds(0));
  options.start_gap_ms = 250;
  EXPECT_EQ(start_gap(options, 2), milliseconds(250));
}

TEST(StartGap, SecuredProcessesStartAtLeastTheHandshakeGapApart) {
  LaunchOptions options;
  options.security_dir = "/some/security";
  EXPECT_EQ(start_gap(options, 2), kSecuredStartGap);
  EXPECT_EQ(start_gap(options, 100), kSecuredStartGap);
  options.start_gap_ms = 0;
  EXPECT_EQ(start_gap(options, 2), kSecuredStartGap);
  options.start_gap_ms = 500;
  EXPECT_EQ(start_gap(options, 2), milliseconds(500));
}

}  // namespace
