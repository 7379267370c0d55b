/// The ROS 2 side of the wire that needs no domain (idl/ros2_messages.h, the odometry check of
/// idl/validate.h, the ROS 2 QoS of idl/qos.h): stamps of run time, planar poses and their yaw,
/// ROS 2's naming rules, topic names, and every refusal of a robot's odometry.

#include "idl/ros2_messages.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "idl/qos.h"
#include "idl/validate.h"

namespace otaform::idl::ros2 {
namespace {

constexpr double kPi = 3.14159265358979323846;

TEST(Ros2Stamp, RunTimeBecomesSecondsAndNanosecondsRoundedToTheNanosecond) {
  EXPECT_EQ(stamp_of(0.0), (Time{0, 0}));
  // 3 * 0.1 is 0.30000000000000004 in doubles, as the schedule's t_3 = k T is.
  EXPECT_EQ(stamp_of(3 * 0.1), (Time{0, 300'000'000}));
  EXPECT_EQ(stamp_of(2.5), (Time{2, 500'000'000}));
  EXPECT_EQ(stamp_of(1.9999999996), (Time{2, 0}));  // the carry into the seconds
  EXPECT_EQ(stamp_of(12.0000000014), (Time{12, 1}));
  EXPECT_EQ(describe(stamp_of(0.4)), "0.400000000 s");
}

TEST(Ros2Stamp, TimesOutsideAStampTakeTheNearestEnd) {
  EXPECT_EQ(stamp_of(-1.0), (Time{0, 0}));
  EXPECT_EQ(stamp_of(std::numeric_limits<double>::quiet_NaN()), (Time{0, 0}));
  EXPECT_EQ(stamp_of(1e12), (Time{2147483647, 0}));
}

TEST(Ros2Stamp, StampsOrderByTime) {
  EXPECT_LT((Time{1, 999'999'999}), (Time{2, 0}));
  EXPECT_LT((Time{2, 0}), (Time{2, 1}));
  EXPECT_FALSE((Time{2, 1}) < (Time{2, 1}));
}

TEST(Ros2Pose, APlanarPoseIsARotationAboutZWhoseYawIsTheHeading) {
  for (double heading : {0.0, 0.5, -2.0, 3.0, kPi / 2, -kPi / 2}) {
    const Pose pose = planar_pose(core::Vec2(1.5, -2.0), heading);
    EXPECT_EQ(pose.position.x, 1.5);
    EXPECT_EQ(pose.position.y, -2.0);
    EXPECT_EQ(pose.position.z, 0.0);
    EXPECT_EQ(pose.orientation.x, 0.0);
    EXPECT_EQ(pose.orientation.y, 0.0);
    EXPECT_NEAR(std::hypot(pose.orientation.z, pose.orientation.w), 1.0, 1e-15);
    EXPECT_NEAR(yaw_of(pose.orientation), heading, 1e-12) << heading;
  }
  // Heading 0 is the identity quaternion exactly: a robot at heading 0 reads back 0 exactly.
  const Quaternion identity = planar_pose(core::Vec2::Zero(), 0.0).orientation;
  EXPECT_EQ(identity.z, 0.0);
  EXPECT_EQ(identity.w, 1.0);
  EXPECT_EQ(yaw_of(identity), 0.0);
}

TEST(Ros2Pose, TheYawOfATiltedQuaternionIsItsRotationAboutZ) {
  // Roll 0.3 about x, then yaw 1.1 about z (q = q_z * q_x): the yaw is 1.1.
  const double r = 0.3 / 2, y = 1.1 / 2;
  const Quaternion q{std::cos(y) * std::sin(r), std::sin(y) * std::sin(r),
                     std::sin(y) * std::cos(r), std::cos(y) * std::cos(r)};
  EXPECT_NEAR(yaw_of(q), 1.1, 1e-12);
}

TEST(Ros2Names, ANamespaceFollowsRos2sRulesAndLosesItsLeadingSlash) {
  EXPECT_EQ(parse_namespace("swarm", "--ros2"), "swarm");
  EXPECT_EQ(parse_namespace("/lab/swarm_2", "--ros2"), "lab/swarm_2");
  EXPECT_EQ(topic_name("lab/swarm_2", agent_name(3, "pose")), "rt/lab/swarm_2/agent_3/pose");
  EXPECT_EQ(topic_name("swarm", kFormationName), "rt/swarm/formation");
  EXPECT_EQ(body_frame(3), "agent_3");
}

TEST(Ros2Names, ARefusedNamespaceNamesTheOptionTheTextAndTheRuleItBreaks) {
  const auto why = [](const char* text) {
    try {
      parse_namespace(text, "--ros2");
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(why("lab//swarm"),
            "--ros2 = 'lab//swarm', expected a ROS 2 namespace: names of letters, digits and '_' "
            "separated by '/', e.g. swarm or lab/swarm (an empty name)");
  EXPECT_NE(why("").find("(it is empty)"), std::string::npos);
  EXPECT_NE(why("/").find("(it is empty)"), std::string::npos);
  EXPECT_NE(why("swarm/").find("(an empty name)"), std::string::npos);
  EXPECT_NE(why("9lives").find("('9lives' starts with a digit)"), std::string::npos);
  EXPECT_NE(why("lab-1").find("('-' is not a letter, digit or '_')"), std::string::npos);
  EXPECT_NE(why("a b").find("(' ' is not a letter, digit or '_')"), std::string::npos);
  EXPECT_NE(why("my__ns").find("('my__ns' has '__', which ROS 2 reserves)"), std::string::npos);
}

OdometryMsg odometry(int agent) {
  OdometryMsg m;
  m.header.stamp = stamp_of(0.3);
  m.header.frame_id = kWorldFrame;
  m.child_frame_id = body_frame(agent);
  m.pose = planar_pose(core::Vec2(4.0, -2.0), 0.7);
  return m;
}

TEST(Ros2Odometry, ARobotsOdometryInTheWorldFrameIsTaken) {
  EXPECT_EQ(reject_reason(odometry(1), 1), std::nullopt);
  OdometryMsg float32 = odometry(1);  // a driver's float32 quaternion, not quite of norm 1
  float32.pose.orientation.w = static_cast<float>(float32.pose.orientation.w);
  float32.pose.orientation.z = static_cast<float>(float32.pose.orientation.z) * (1 + 1e-7);
  EXPECT_EQ(reject_reason(float32, 1), std::nullopt);
  OdometryMsg edge = odometry(1);
  edge.pose.position.x = -kMaxOdometryCoordinate;
  EXPECT_EQ(reject_reason(edge, 1), std::nullopt);
}

TEST(Ros2Odometry, EveryRefusalNamesTheFieldWhatCameAndWhatWasExpected) {
  struct Case {
    void (*spoil)(OdometryMsg&);
    const char* reason;
  };
  const Case cases[] = {
      {[](OdometryMsg& m) { m.header.frame_id = "odom"; },
       "Odometry.header.frame_id = 'odom', expected 'world' (the formation's frame)"},
      {[](OdometryMsg& m) { m.child_frame_id = "base_link"; },
       "Odometry.child_frame_id = 'base_link', expected 'agent_1' (this agent's body frame)"},
      {[](OdometryMsg& m) { m.header.stamp.nanosec = 1'000'000'000; },
       "Odometry.header.stamp.nanosec = 1000000000, expected 0 <= header.stamp.nanosec <= "
       "999999999"},
      {[](OdometryMsg& m) { m.pose.position.x = std::numeric_limits<double>::quiet_NaN(); },
       "Odometry.pose.pose.position.x = nan, expected a finite number"},
      {[](OdometryMsg& m) { m.pose.position.z = -std::numeric_limits<double>::infinity(); },
       "Odometry.pose.pose.position.z = -inf, expected a finite number"},
      {[](OdometryMsg& m) { m.pose.orientation.w = std::numeric_limits<double>::quiet_NaN(); },
       "Odometry.pose.pose.orientation.w = nan, expected a finite number"},
      {[](OdometryMsg& m) { m.pose_covariance[35] = std::numeric_limits<double>::infinity(); },
       "Odometry.pose.covariance[35] = inf, expected a finite number"},
      {[](OdometryMsg& m) { m.twist.angular.z = std::numeric_limits<double>::quiet_NaN(); },
       "Odometry.twist.twist.angular.z = nan, expected a finite number"},
      {[](OdometryMsg& m) { m.twist_covariance[0] = std::numeric_limits<double>::quiet_NaN(); },
       "Odometry.twist.covariance[0] = nan, expected a finite number"},
      {[](OdometryMsg& m) { m.pose.position.y = 2e9; },
       "Odometry.pose.pose.position.y = 2e+09, expected within +-1e+09"},
      {[](OdometryMsg& m) {
         m.pose.orientation = {0.0, 0.0, 0.0, 0.0};
       },
       "Odometry.pose.pose.orientation has norm 0, expected a unit quaternion (within 0.001 of "
       "1)"},
      {[](OdometryMsg& m) { m.pose.orientation.w *= 1.01; },
       "Odometry.pose.pose.orientation has norm"},
  };
  for (const Case& c : cases) {
    OdometryMsg m = odometry(1);
    c.spoil(m);
    const auto why = reject_reason(m, 1);
    ASSERT_TRUE(why.has_value()) << c.reason;
    EXPECT_EQ(why->rfind(c.reason, 0), 0u) << *why;
  }
  EXPECT_EQ(reject_reason(odometry(2), 1),
            "Odometry.child_frame_id = 'agent_2', expected 'agent_1' (this agent's body frame)");
}

TEST(Ros2Qos, Ros2TopicsHaveRos2sDefaultQosAndNoDataSharingOverUdp) {
  namespace dds = eprosima::fastdds::dds;
  const dds::DataWriterQos writer = ros2_writer_qos(Transport::kUdpLoopback);
  const dds::DataReaderQos reader = ros2_reader_qos(Transport::kUdpLoopback);
  EXPECT_EQ(writer.reliability().kind, dds::RELIABLE_RELIABILITY_QOS);
  EXPECT_EQ(reader.reliability().kind, dds::RELIABLE_RELIABILITY_QOS);
  EXPECT_EQ(writer.durability().kind, dds::VOLATILE_DURABILITY_QOS);
  EXPECT_EQ(reader.durability().kind, dds::VOLATILE_DURABILITY_QOS);
  EXPECT_EQ(writer.history().kind, dds::KEEP_LAST_HISTORY_QOS);
  EXPECT_EQ(writer.history().depth, 10);
  EXPECT_EQ(reader.history().depth, 10);
  EXPECT_EQ(writer.data_sharing().kind(), dds::OFF);
  EXPECT_EQ(reader.data_sharing().kind(), dds::OFF);
  // A repair within 50 ms, as for otaform's own topics, not Fast DDS's 3 s.
  EXPECT_EQ(writer.reliable_writer_qos().times.heartbeatPeriod,
            eprosima::fastrtps::Duration_t(0, 50'000'000));
}

}  // namespace
}  // namespace otaform::idl::ros2
