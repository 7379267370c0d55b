#include "idl/participant_options.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <optional>
#include <stdexcept>
#include <string>

namespace otaform::idl {
namespace {

/// The message parse_domain throws for `text`, or "" when it does not throw.
std::string domain_error(const std::string& text) {
  try {
    parse_domain(text, "OTAFORM_DOMAIN");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(ParseDomain, AcceptsEveryDomainFromZeroTo232) {
  for (int d = 0; d <= kMaxDomain; ++d) EXPECT_EQ(parse_domain(std::to_string(d), "x"), d);
  EXPECT_EQ(kMaxDomain, 232);
  EXPECT_EQ(parse_domain("007", "x"), 7);
}

TEST(ParseDomain, RefusalNamesTheSourceTheValueAndTheRange) {
  EXPECT_EQ(domain_error("abc"), "OTAFORM_DOMAIN = 'abc', expected an integer 0 <= domain <= 232");
  EXPECT_EQ(domain_error("500"), "OTAFORM_DOMAIN = '500', expected an integer 0 <= domain <= 232");
}

TEST(ParseDomain, RefusesWhatIsNotAnIntegerInRange) {
  for (const std::string text :
       {"", "233", "-1", "-0", "+5", " 5", "5 ", "5abc", "1e2", "3.0", "0x10",
        "4294967296",           // 2^32: would wrap to 0 in a 32-bit int
        "9223372036854775808",  // past long long
        "99999999999999999999999"}) {
    EXPECT_NE(domain_error(text), "") << "'" << text << "' accepted";
  }
}

class DomainFromEnv : public ::testing::Test {
 protected:
  void SetUp() override {
    if (const char* v = std::getenv("OTAFORM_DOMAIN")) saved_ = v;
  }
  void TearDown() override {
    if (saved_) {
      ::setenv("OTAFORM_DOMAIN", saved_->c_str(), 1);
    } else {
      ::unsetenv("OTAFORM_DOMAIN");
    }
  }
  std::optional<std::string> saved_;
};

TEST_F(DomainFromEnv, UnsetOrEmptyIsNoDomain) {
  ::unsetenv("OTAFORM_DOMAIN");
  EXPECT_EQ(domain_from_env(), std::nullopt);
  ::setenv("OTAFORM_DOMAIN", "", 1);
  EXPECT_EQ(domain_from_env(), std::nullopt);
}

TEST_F(DomainFromEnv, ReadsAndChecksTheVariable) {
  ::setenv("OTAFORM_DOMAIN", "42", 1);
  EXPECT_EQ(domain_from_env(), 42);
  ::setenv("OTAFORM_DOMAIN", "500", 1);
  EXPECT_THROW(domain_from_env(), std::invalid_argument);
  try {
    ::setenv("OTAFORM_DOMAIN", "abc", 1);
    domain_from_env();
    ADD_FAILURE() << "OTAFORM_DOMAIN=abc accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "OTAFORM_DOMAIN = 'abc', expected an integer 0 <= domain <= 232");
  }
}

}  // namespace
}  // namespace otaform::idl
