/// runtime::ClockOptions: what --discovery-timeout, --round-timeout and --real-time-factor take
/// (run, host and the orchestrator share the one check).

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "runtime/process_options.h"

namespace {

using otaform::runtime::ClockOptions;
using otaform::runtime::real_time_factor_error;
using otaform::runtime::seconds_error;

TEST(RealTimeFactor, LockstepOrAFactorInRangeIsTaken) {
  for (const char* f : {"0", "1", "2.5", "0.001", "1e6", "1000000"}) {
    EXPECT_EQ(real_time_factor_error(f), "") << f;
  }
}

TEST(RealTimeFactor, AnythingElseIsRefusedNamingTheValueAndTheExpectation) {
  EXPECT_EQ(real_time_factor_error("-1"),
            "--real-time-factor = -1, expected 0 (lockstep) or a factor in [0.001, 1e6] (1: real "
            "time)");
  // 1e-300 would be a paced clock that never ticks (it used to be taken as lockstep silently).
  for (const char* f : {"1e-300", "0.0009", "1e7", "nan", "inf", "1e999", "2x", "", " 1"}) {
    EXPECT_NE(real_time_factor_error(f), "") << f;
  }
}

TEST(Seconds, TimeoutsInRangeAreTaken) {
  for (const char* s : {"0.1", "1", "10", "86400"}) {
    EXPECT_EQ(seconds_error("--round-timeout", s), "") << s;
  }
}

TEST(Seconds, TimeoutsOutOfRangeAreRefusedWithTheOptionAndTheRange) {
  EXPECT_EQ(seconds_error("--round-timeout", "1e-9"),
            "--round-timeout = 1e-9, expected a number of seconds in [0.1, 86400]");
  EXPECT_EQ(seconds_error("--discovery-timeout", "1e308"),
            "--discovery-timeout = 1e308, expected a number of seconds in [0.1, 86400]");
  for (const char* s : {"0", "-1", "0.09", "86401", "nan", "inf", "1e999", "10s", ""}) {
    EXPECT_NE(seconds_error("--round-timeout", s), "") << s;
  }
}

TEST(ClockOptions, TheCommandLineTakesThemChecked) {
  CLI::App app;
  ClockOptions clock;
  clock.add_to(app);
  std::vector<std::string> args = {"--real-time-factor",  "10", "--round-timeout", "2.5",
                                   "--discovery-timeout", "60"};
  std::reverse(args.begin(), args.end());  // CLI11 takes the arguments back to front

  app.parse(args);

  EXPECT_EQ(clock.real_time_factor, 10);
  EXPECT_EQ(clock.round_timeout_s, 2.5);
  EXPECT_EQ(clock.discovery_timeout_s, 60);
  CLI::App bad;
  ClockOptions refused;
  refused.add_to(bad);
  std::vector<std::string> tiny = {"1e-9", "--round-timeout"};
  EXPECT_THROW(bad.parse(tiny), CLI::ValidationError);
}

}  // namespace
