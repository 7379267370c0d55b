#include "idl/participant_options.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <string>

#include "idl/qos.h"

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

TEST(DdsLogFromEnv, NamesTheVariableTheValueAndTheLevelsExpected) {
  const char* before = std::getenv("OTAFORM_DDS_LOG");
  const std::optional<std::string> saved =
      before ? std::optional<std::string>(before) : std::nullopt;
  ::unsetenv("OTAFORM_DDS_LOG");
  EXPECT_EQ(otaform::idl::dds_log_from_env(), otaform::idl::DdsLog::kError);
  ::setenv("OTAFORM_DDS_LOG", "warning", 1);
  EXPECT_EQ(otaform::idl::dds_log_from_env(), otaform::idl::DdsLog::kWarning);
  ::setenv("OTAFORM_DDS_LOG", "info", 1);
  EXPECT_EQ(otaform::idl::dds_log_from_env(), otaform::idl::DdsLog::kInfo);
  ::setenv("OTAFORM_DDS_LOG", "loud", 1);
  try {
    otaform::idl::dds_log_from_env();
    ADD_FAILURE() << "OTAFORM_DDS_LOG=loud accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "OTAFORM_DDS_LOG = 'loud', expected error, warning or info (Fast DDS's log)");
  }
  if (saved) {
    ::setenv("OTAFORM_DDS_LOG", saved->c_str(), 1);
  } else {
    ::unsetenv("OTAFORM_DDS_LOG");
  }
}

TEST(UnusedShmParticipantId, SkipsIdsWhosePortsAProcessHoldsOrLeftBehind) {
  const auto dir = std::filesystem::path(::testing::TempDir()) / "otaform_shm_ports";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const auto leave = [&](int port) {
    std::ofstream(dir / ("fastrtps_port" + std::to_string(port)));
  };
  // Domain 150: metatraffic unicast 7400 + 250 * 150 + 10 + 2 id = 44910 + 2 id, user unicast +1.
  EXPECT_EQ(unused_shm_participant_id(150, 0, dir.string()), 0);
  leave(44900);  // the domain's multicast port is nobody's
  EXPECT_EQ(unused_shm_participant_id(150, 0, dir.string()), 0);
  leave(44910);  // id 0's metatraffic port
  leave(44913);  // id 1's user port only
  leave(44914);  // id 2's
  leave(44915);
  EXPECT_EQ(unused_shm_participant_id(150, 0, dir.string()), 3);
  EXPECT_EQ(unused_shm_participant_id(150, 4, dir.string()), 4);
  EXPECT_EQ(unused_shm_participant_id(151, 0, dir.string()), 0);  // another domain's ports
  // Every id taken: none left.
  for (int id = 0; id <= kMaxParticipantId; ++id) leave(44910 + 2 * id);
  EXPECT_EQ(unused_shm_participant_id(150, 0, dir.string()), std::nullopt);
  EXPECT_EQ(unused_shm_participant_id(150, kMaxParticipantId + 1, dir.string()), std::nullopt);
  std::filesystem::remove_all(dir);
}

TEST(UnusedShmParticipantId, OnlyTransportsWithSharedMemoryAskForIt) {
  EXPECT_TRUE(uses_shared_memory(Transport::kSharedMemory));
  EXPECT_TRUE(uses_shared_memory(Transport::kDefault));
  EXPECT_FALSE(uses_shared_memory(Transport::kUdpLoopback));
  EXPECT_FALSE(uses_shared_memory(Transport::kUdp));
}

}  // namespace
}  // namespace otaform::idl
