/// runtime::real_time_factor_error: what --real-time-factor takes (run, host, orchestrator).

#include <gtest/gtest.h>

#include "runtime/process_options.h"

namespace {

using otaform::runtime::real_time_factor_error;

TEST(RealTimeFactor, NumbersFromZeroUpAreTaken) {
  EXPECT_EQ(real_time_factor_error("0"), "");
  EXPECT_EQ(real_time_factor_error("1"), "");
  EXPECT_EQ(real_time_factor_error("2.5"), "");
}

TEST(RealTimeFactor, AnythingElseIsRefusedNamingTheValueAndTheExpectation) {
  EXPECT_EQ(real_time_factor_error("-1"),
            "--real-time-factor = -1, expected a number >= 0 (0: lockstep, 1: real time)");
  EXPECT_NE(real_time_factor_error("nan"), "");
  EXPECT_NE(real_time_factor_error("inf"), "");
  EXPECT_NE(real_time_factor_error("2x"), "");
  EXPECT_NE(real_time_factor_error(""), "");
}

}  // namespace
