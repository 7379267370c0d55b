/// The --ros2 options (runtime/ros2_options.h): the DDS domain is the ROS 2 domain under --ros2
/// and only then, DDS Security is refused with it, and which agents a robot can drive.

#include "runtime/ros2_options.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <optional>
#include <string>

#include "config/scenario_loader.h"

namespace otaform::runtime {
namespace {

/// Saves and restores the variables the options read.
class Ros2Environment : public ::testing::Test {
 protected:
  void SetUp() override {
    for (const char* name : {"ROS_DOMAIN_ID", "OTAFORM_SECURITY_DIR"}) {
      if (const char* v = std::getenv(name)) saved_.emplace_back(name, v);
      ::unsetenv(name);
    }
  }
  void TearDown() override {
    ::unsetenv("ROS_DOMAIN_ID");
    ::unsetenv("OTAFORM_SECURITY_DIR");
    for (const auto& [name, value] : saved_) ::setenv(name.c_str(), value.c_str(), 1);
  }
  static std::string refusal(const Ros2Options& options, std::optional<int> domain,
                             const std::string& security = "") {
    try {
      options.resolve(domain, security);
    } catch (const CLI::ValidationError& e) {
      return e.what();
    }
    return "accepted";
  }
  std::vector<std::pair<std::string, std::string>> saved_;
};

Ros2Options on() {
  Ros2Options options;
  options.ns = "swarm";
  return options;
}

TEST_F(Ros2Environment, OffTheDomainIsAsGivenAndRosDomainIdIsNotRead) {
  ::setenv("ROS_DOMAIN_ID", "abc", 1);
  EXPECT_EQ(Ros2Options{}.resolve(std::nullopt, ""), std::nullopt);
  EXPECT_EQ(Ros2Options{}.resolve(7, ""), 7);
}

TEST_F(Ros2Environment, OnTheDomainIsTheGivenOneElseRosDomainIdElseZero) {
  EXPECT_EQ(on().resolve(std::nullopt, ""), 0);  // ROS 2's default domain
  EXPECT_EQ(on().resolve(7, ""), 7);
  ::setenv("ROS_DOMAIN_ID", "42", 1);
  EXPECT_EQ(on().resolve(std::nullopt, ""), 42);
  EXPECT_EQ(on().resolve(42, ""), 42);
}

TEST_F(Ros2Environment, ADifferentOrBadRosDomainIdIsRefusedNamingBoth) {
  ::setenv("ROS_DOMAIN_ID", "5", 1);
  EXPECT_EQ(refusal(on(), 7),
            "ROS_DOMAIN_ID = '5' with DDS domain 7 (--domain or $OTAFORM_DOMAIN) under --ros2, "
            "expected one domain: the otaform domain is the ROS 2 domain; unset ROS_DOMAIN_ID or "
            "give the same domain");
  ::setenv("ROS_DOMAIN_ID", "233", 1);
  EXPECT_EQ(refusal(on(), std::nullopt),
            "ROS_DOMAIN_ID = '233', expected an integer 0 <= domain <= 232");
}

TEST_F(Ros2Environment, DdsSecurityIsRefusedWithTheRos2Topics) {
  EXPECT_NE(refusal(on(), 1, "sec").find("--ros2: given with DDS Security (sec)"),
            std::string::npos);
  ::setenv("OTAFORM_SECURITY_DIR", "/etc/otaform/sec", 1);
  EXPECT_NE(refusal(on(), 1).find("given with DDS Security (/etc/otaform/sec)"), std::string::npos);
  EXPECT_EQ(Ros2Options{}.resolve(1, "sec"), 1);  // off: nothing to refuse
}

TEST(Ros2Args, AChildGetsTheOptionsItNeeds) {
  EXPECT_TRUE(Ros2Options{}.args(true).empty());
  Ros2Options options = on();
  EXPECT_EQ(options.args(false), (std::vector<std::string>{"--ros2", "swarm"}));
  options.wait_subscribers = true;
  options.odometry_sync = "latest";
  options.odometry_timeout_s = 2.5;
  EXPECT_EQ(options.args(true),
            (std::vector<std::string>{"--ros2", "swarm", "--ros2-wait-subscribers",
                                      "--ros2-odometry", "--ros2-odometry-sync", "latest",
                                      "--ros2-odometry-timeout", "2.5"}));
}

TEST(Ros2Odometry, OnlyVelocityCommandedAgentsOfEveryRunWithALockstepOrPacedClock) {
  const core::Scenario two_runs =
      config::load_scenario(std::string(RUNTIME_SCENARIO_DIR) + "/runtime_short.json");
  const core::Scenario one_run =
      config::load_scenario(std::string(RUNTIME_SCENARIO_DIR) + "/runtime_ros2.json");
  Ros2Options latest = on();
  latest.odometry_sync = "latest";
  EXPECT_EQ(odometry_error(two_runs, {}, Ros2Options{}, false), "");  // no robot: nothing to say
  EXPECT_EQ(odometry_error(one_run, {0, 1, 2}, on(), false), "");
  EXPECT_EQ(odometry_error(two_runs, {0, 1, 3}, latest, false), "");
  EXPECT_EQ(odometry_error(one_run, {1}, Ros2Options{}, false),
            "--ros2-odometry needs --ros2 NAMESPACE");
  EXPECT_EQ(odometry_error(two_runs, {2}, latest, false),
            "--ros2-odometry: agent 2 of run 'fixed' is a double_integrator, expected a platform "
            "driven by velocity commands (single_integrator, unicycle, differential_drive, "
            "car_like)");
  EXPECT_EQ(odometry_error(one_run, {3}, on(), false),
            "--ros2-odometry: agent 3 is not in run 'run' (3 agents)");
  EXPECT_EQ(odometry_error(two_runs, {1}, on(), false),
            "--ros2-odometry-sync stamp with a scenario of 2 runs, expected one run (the robot's "
            "odometry is stamped from t_0 = 0 once) or --ros2-odometry-sync latest");
  EXPECT_NE(odometry_error(one_run, {1}, on(), true).find("with --clock deadline"),
            std::string::npos);
}

}  // namespace
}  // namespace otaform::runtime
