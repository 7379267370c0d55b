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

/// ClockOptions parsed from `args` (in order): the CLI11 error's message, else conflict().
std::string parse(ClockOptions& clock, std::vector<std::string> args) {
  CLI::App app;
  clock.add_to(app);
  std::reverse(args.begin(), args.end());
  try {
    app.parse(args);
  } catch (const CLI::ParseError& e) {
    return e.what();
  }
  return clock.conflict();
}

TEST(ClockOptions, AFactorAloneIsPacedAndPacedOrDeadlineRunInRealTimeByDefault) {
  ClockOptions lockstep;
  EXPECT_EQ(parse(lockstep, {}), "");
  EXPECT_EQ(lockstep.mode(), otaform::runtime::ClockMode::kLockstep);
  EXPECT_EQ(lockstep.factor(), 0.0);
  ClockOptions paced;
  EXPECT_EQ(parse(paced, {"--real-time-factor", "4"}), "");
  EXPECT_EQ(paced.mode(), otaform::runtime::ClockMode::kPaced);
  EXPECT_EQ(paced.factor(), 4.0);
  ClockOptions deadline;
  EXPECT_EQ(parse(deadline, {"--clock", "deadline"}), "");
  EXPECT_EQ(deadline.mode(), otaform::runtime::ClockMode::kDeadline);
  EXPECT_EQ(deadline.factor(), 1.0);
  EXPECT_EQ(deadline.orchestrator_args(),
            (std::vector<std::string>{"--discovery-timeout", "30", "--round-timeout", "10",
                                      "--clock", "deadline"}));
  ClockOptions fixed;
  EXPECT_EQ(
      parse(fixed, {"--clock", "deadline", "--real-time-factor", "10", "--slot-deadline", "0.002"}),
      "");
  EXPECT_EQ(fixed.slot_deadline_s, 0.002);
  EXPECT_EQ(fixed.orchestrator_args(),
            (std::vector<std::string>{"--discovery-timeout", "30", "--round-timeout", "10",
                                      "--clock", "deadline", "--real-time-factor", "10",
                                      "--slot-deadline", "0.002"}));
}

TEST(ClockOptions, OptionsThatDoNotGoTogetherAreRefusedSayingWhy) {
  ClockOptions a;
  EXPECT_EQ(parse(a, {"--clock", "lockstep", "--real-time-factor", "2"}),
            "--real-time-factor = 2 with --clock lockstep, expected --clock paced or deadline "
            "(lockstep runs as fast as rounds complete)");
  ClockOptions b;
  EXPECT_EQ(parse(b, {"--real-time-factor", "2", "--slot-deadline", "0.01"}),
            "--slot-deadline = 0.01 needs --clock deadline (the other clocks wait for every "
            "broadcast)");
  ClockOptions c;
  EXPECT_NE(parse(c, {"--clock", "wall"}).find("wall"), std::string::npos);
  ClockOptions d;
  EXPECT_EQ(parse(d, {"--clock", "deadline", "--slot-deadline", "0"}),
            "--slot-deadline: --slot-deadline = 0, expected a number of seconds in [1e-05, 86400]");
}

TEST(ClockOptions, TheDeadlineClockContinuesWithoutALostAgentTheOthersAbort) {
  ClockOptions lockstep;
  EXPECT_EQ(parse(lockstep, {}), "");
  EXPECT_FALSE(lockstep.continue_on_fault());
  ClockOptions deadline;
  EXPECT_EQ(parse(deadline, {"--clock", "deadline", "--agent-lease", "0.5"}), "");
  EXPECT_TRUE(deadline.continue_on_fault());
  EXPECT_EQ(deadline.agent_lease_s, 0.5);
  EXPECT_EQ(deadline.orchestrator_args(),
            (std::vector<std::string>{"--discovery-timeout", "30", "--round-timeout", "10",
                                      "--clock", "deadline", "--agent-lease", "0.5"}));
  ClockOptions strict;
  EXPECT_EQ(parse(strict, {"--clock", "deadline", "--on-fault", "abort"}), "");
  EXPECT_FALSE(strict.continue_on_fault());
  // Lockstep and paced clocks continue by waiting for the lost agent to rejoin.
  ClockOptions paced;
  EXPECT_EQ(
      parse(paced, {"--real-time-factor", "2", "--on-fault", "continue", "--rejoin-timeout", "30"}),
      "");
  EXPECT_TRUE(paced.continue_on_fault());
  EXPECT_EQ(paced.orchestrator_args(),
            (std::vector<std::string>{"--discovery-timeout", "30", "--round-timeout", "10",
                                      "--real-time-factor", "2", "--on-fault", "continue",
                                      "--rejoin-timeout", "30"}));
  ClockOptions refused;
  EXPECT_EQ(parse(refused, {"--clock", "deadline", "--rejoin-timeout", "30"}),
            "--rejoin-timeout = 30 needs --on-fault continue with --clock lockstep or paced (a "
            "deadline run goes on without a lost agent)");
  ClockOptions aborting;
  EXPECT_EQ(parse(aborting, {"--rejoin-timeout", "30"}),
            "--rejoin-timeout = 30 needs --on-fault continue with --clock lockstep or paced (a "
            "deadline run goes on without a lost agent)");
  ClockOptions bad;
  EXPECT_NE(parse(bad, {"--clock", "deadline", "--agent-lease", "0"}).find("--agent-lease = 0"),
            std::string::npos);
}

}  // namespace
