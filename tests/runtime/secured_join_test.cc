#include "runtime/secured_join.h"

#include <gtest/gtest.h>

#include <chrono>

namespace {

using otaform::runtime::secured_join_window;
using std::chrono::milliseconds;

TEST(SecuredJoin, EachAttemptWaitsTwiceAsLongAsTheOneBeforeUpTo32s) {
  EXPECT_EQ(secured_join_window(1), milliseconds(8000));
  EXPECT_EQ(secured_join_window(2), milliseconds(16000));
  EXPECT_EQ(secured_join_window(3), milliseconds(32000));
  EXPECT_EQ(secured_join_window(4), milliseconds(32000));
  EXPECT_EQ(secured_join_window(1000), milliseconds(32000));
}

TEST(SecuredJoin, ALateJoinerJoinsAgainAfter3sThen6And12UnsecuredAndAsSecuredOnesDoUnderSecurity) {
  using otaform::runtime::late_join_window;
  EXPECT_EQ(late_join_window(false, 1), milliseconds(3000));
  EXPECT_EQ(late_join_window(false, 2), milliseconds(6000));
  EXPECT_EQ(late_join_window(false, 3), milliseconds(12000));
  EXPECT_EQ(late_join_window(false, 5), milliseconds(32000));
  EXPECT_EQ(late_join_window(false, 1000), milliseconds(32000));
  for (int attempt : {1, 2, 3, 9}) {
    EXPECT_EQ(late_join_window(true, attempt), secured_join_window(attempt));
  }
}

TEST(SecuredJoin, AnUnsecuredProcessNeverJoinsAgain) {
  otaform::runtime::SecuredJoin unsecured(false, "agent 0");
  EXPECT_FALSE(unsecured.due("the channel service"));
  otaform::runtime::SecuredJoin secured(true, "agent 0");
  EXPECT_FALSE(secured.due("the channel service"));  // its first window has just begun
}

}  // namespace
