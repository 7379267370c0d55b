#pragma once
/// Agent i's ROS 2 side (--ros2, docs/ros2.md): it publishes its pose (p_i,k, heading) and its
/// reference r_i,k+ as geometry_msgs/PoseStamped in frame "world", stamped t_k, on
/// rt/<ns>/agent_<i>/pose and .../reference. On a robot (--ros2-odometry) it also reads the
/// robot's nav_msgs/Odometry on .../odom and sends geometry_msgs/Twist commands on .../cmd_vel.
/// Received odometry is validated (idl::reject_reason) and kept by stamp, the newest 64; when to
/// wait for which one is AgentNode's protocol.

#include <functional>
#include <map>
#include <optional>
#include <string>

#include "core/types.h"
#include "core/velocity_command.h"
#include "idl/participant.h"
#include "idl/ros2_node.h"
#include "idl/validate.h"
#include "runtime/ros2_options.h"

namespace otaform::agent {

class Ros2Agent {
 public:
  using OnOdometry = std::function<void(const idl::ros2::OdometryMsg&)>;

  /// Endpoints on `node` (which must outlive this). on_robot: also the odometry reader, whose
  /// samples go to on_odometry on a Fast DDS thread, and the command writer.
  /// options.wait_subscribers: missing() also waits for a subscriber of the pose and reference.
  Ros2Agent(idl::Participant& node, const runtime::Ros2Options& options, int id, bool on_robot,
            OnOdometry on_odometry);

  void publish_pose(double t, const core::Vec2& position, double heading);
  void publish_reference(double t, const core::Vec2& reference);

  bool on_robot() const { return odometry_ != nullptr; }
  /// Empty once the ROS 2 peers this agent waits for are matched: on a robot, a writer on
  /// .../odom and a reader on .../cmd_vel; with wait_subscribers, a reader of .../pose and of
  /// .../reference. Else what is still missing, for the log.
  std::string missing() const;
  /// Sends `command` on .../cmd_vel: linear (x, y, 0), angular (0, 0, yaw rate).
  void command(const core::VelocityCommand& command);
  /// Sends a zero command unless the last one sent was zero (or none was): the robot stops.
  void stop();

  /// Takes an odometry sample (on the agent's thread): nullopt when kept, else why it was
  /// refused (invalid, or a second sample of a stamp with another pose).
  idl::Rejection take(const idl::ros2::OdometryMsg& msg);
  /// The kept odometry stamped `stamp`, or nullptr.
  const idl::ros2::OdometryMsg* at(idl::ros2::Time stamp) const;
  /// The kept odometry with the latest stamp, or nullptr.
  const idl::ros2::OdometryMsg* newest() const;
  const std::string& odometry_topic() const;

  /// "rt/ns/agent_3/pose: 41 sent, ..." for the exit line.
  std::string traffic() const;

 private:
  int id_;
  bool wait_subscribers_;
  idl::Ros2Node ros_;
  idl::Ros2Writer<idl::ros2::PoseStampedMsg>* pose_ = nullptr;
  idl::Ros2Writer<idl::ros2::PoseStampedMsg>* reference_ = nullptr;
  idl::Ros2Reader<idl::ros2::OdometryMsg>* odometry_ = nullptr;
  idl::Ros2Writer<idl::ros2::TwistMsg>* cmd_vel_ = nullptr;
  bool moving_ = false;  ///< the last command sent was not zero
  std::map<idl::ros2::Time, idl::ros2::OdometryMsg> kept_;
};

}  // namespace otaform::agent
