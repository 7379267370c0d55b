#pragma once
/// The ROS 2 messages otaform speaks with --ros2 (docs/ros2.md), as plain C++ structs with ROS 2's
/// field names: what the processes write and receive through idl/ros2_node.h. The generated
/// types of idl/ros2/ros2_types.idl stay inside otaform_idl. Also here: ROS 2's naming rules for
/// a namespace and otaform's topic names, stamps of run time t, planar poses.

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "core/types.h"

namespace otaform::idl::ros2 {

/// builtin_interfaces/Time.
struct Time {
  std::int32_t sec = 0;
  std::uint32_t nanosec = 0;  ///< 0 <= nanosec < 1e9
};
inline bool operator==(Time a, Time b) { return a.sec == b.sec && a.nanosec == b.nanosec; }
inline bool operator!=(Time a, Time b) { return !(a == b); }
inline bool operator<(Time a, Time b) {
  return a.sec < b.sec || (a.sec == b.sec && a.nanosec < b.nanosec);
}
/// The largest run time a stamp holds: int32 seconds.
inline constexpr double kMaxStampSeconds = 2147483647.0;
/// Run time t (t_k, seconds from the run's start) as a stamp, rounded to the nanosecond:
/// ns = llround(t * 1e9), sec = ns / 1e9, nanosec = ns % 1e9. t finite, 0 <= t <= kMaxStampSeconds
/// (what a schedule holds); outside that the nearest end.
Time stamp_of(double t);
/// "12.000000300 s (t = 12.0000003)": a stamp in messages.
std::string describe(Time stamp);

/// geometry_msgs/Point and Vector3.
struct Vector3 {
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;
};
/// geometry_msgs/Quaternion (x, y, z, w); the identity by default.
struct Quaternion {
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;
  double w = 1.0;
};
/// geometry_msgs/Pose.
struct Pose {
  Vector3 position;
  Quaternion orientation;
};
/// std_msgs/Header.
struct Header {
  Time stamp;
  std::string frame_id;
};
/// geometry_msgs/PoseStamped.
struct PoseStampedMsg {
  Header header;
  Pose pose;
};
/// geometry_msgs/PoseArray.
struct PoseArrayMsg {
  Header header;
  std::vector<Pose> poses;
};
/// geometry_msgs/Twist: linear and angular velocity in the body frame.
struct TwistMsg {
  Vector3 linear;
  Vector3 angular;
};
/// nav_msgs/Odometry: pose in header.frame_id, twist in child_frame_id; row-major 6 x 6
/// covariances of (x, y, z, rotation about x, y, z).
struct OdometryMsg {
  Header header;
  std::string child_frame_id;
  Pose pose;
  std::array<double, 36> pose_covariance{};
  TwistMsg twist;
  std::array<double, 36> twist_covariance{};
};

/// The frame of every position otaform publishes and of the odometry it takes: the formation's
/// plane, z up.
inline constexpr const char* kWorldFrame = "world";
/// Agent i's body frame ("agent_3"): the child frame of its odometry.
std::string body_frame(int agent);

/// Position p in the plane (z = 0), facing `heading` (a rotation by heading about z:
/// (0, 0, sin(heading / 2), cos(heading / 2))).
Pose planar_pose(const core::Vec2& p, double heading);
/// The rotation of q about z (its yaw): atan2(2 (w z + x y), 1 - 2 (y^2 + z^2)).
double yaw_of(const Quaternion& q);

/// A ROS 2 namespace as --ros2 takes it: names of letters, digits and '_' separated by '/', none
/// empty, none starting with a digit, no "__" (ROS 2's rules); one leading '/' is dropped.
/// Returns it without the leading '/'; throws std::invalid_argument naming `source`, the text and
/// the rule it breaks: "--ros2 = 'lab//swarm', expected a ROS 2 namespace: ... (an empty name)".
std::string parse_namespace(std::string_view text, std::string_view source);
/// The DDS topic of ROS 2 name /<ns>/<name>: "rt/<ns>/<name>".
std::string topic_name(const std::string& ns, const std::string& name);
/// Agent i's ROS 2 name for `what` ("pose", "reference", "odom", "cmd_vel"): "agent_<i>/<what>".
std::string agent_name(int agent, std::string_view what);
/// The formation's ROS 2 name: "formation".
inline constexpr const char* kFormationName = "formation";

/// The ROS 2 type names (the DDS type names ROS 2 gives them) and their package names, for logs.
template <class Msg>
struct Ros2Type;
template <>
struct Ros2Type<PoseStampedMsg> {
  static constexpr const char* kName = "geometry_msgs/msg/PoseStamped";
};
template <>
struct Ros2Type<PoseArrayMsg> {
  static constexpr const char* kName = "geometry_msgs/msg/PoseArray";
};
template <>
struct Ros2Type<TwistMsg> {
  static constexpr const char* kName = "geometry_msgs/msg/Twist";
};
template <>
struct Ros2Type<OdometryMsg> {
  static constexpr const char* kName = "nav_msgs/msg/Odometry";
};

}  // namespace otaform::idl::ros2
