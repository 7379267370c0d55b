#include "agent/ros2_agent.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <utility>

namespace otaform::agent {
namespace {

namespace ros2 = idl::ros2;

/// Odometry samples kept by stamp: a lockstep robot repeats its latest until the next command,
/// and a real one streams; the 64 latest stamps cover either.
constexpr std::size_t kKeptOdometry = 64;

ros2::PoseStampedMsg stamped(double t, const ros2::Pose& pose) {
  ros2::PoseStampedMsg msg;
  msg.header.stamp = ros2::stamp_of(t);
  msg.header.frame_id = ros2::kWorldFrame;
  msg.pose = pose;
  return msg;
}

bool same_pose(const ros2::Pose& a, const ros2::Pose& b) {
  return a.position.x == b.position.x && a.position.y == b.position.y &&
         a.position.z == b.position.z && a.orientation.x == b.orientation.x &&
         a.orientation.y == b.orientation.y && a.orientation.z == b.orientation.z &&
         a.orientation.w == b.orientation.w;
}

}  // namespace

Ros2Agent::Ros2Agent(idl::Participant& node, const runtime::Ros2Options& options, int id,
                     bool on_robot, OnOdometry on_odometry)
    : id_(id), wait_subscribers_(options.wait_subscribers), ros_(node, options.ns) {
  pose_ = &ros_.create_writer<ros2::PoseStampedMsg>(ros2::agent_name(id, "pose"));
  reference_ = &ros_.create_writer<ros2::PoseStampedMsg>(ros2::agent_name(id, "reference"));
  if (!on_robot) return;
  odometry_ =
      &ros_.create_reader<ros2::OdometryMsg>(ros2::agent_name(id, "odom"), std::move(on_odometry));
  cmd_vel_ = &ros_.create_writer<ros2::TwistMsg>(ros2::agent_name(id, "cmd_vel"));
}

void Ros2Agent::publish_pose(double t, const core::Vec2& position, double heading) {
  pose_->write(stamped(t, ros2::planar_pose(position, heading)));
}

void Ros2Agent::publish_reference(double t, const core::Vec2& reference) {
  // A reference has no heading: the identity orientation.
  reference_->write(stamped(t, ros2::planar_pose(reference, 0.0)));
}

std::string Ros2Agent::missing() const {
  std::string missing;
  const auto add = [&missing](bool matched, const std::string& what) {
    if (!matched) missing += (missing.empty() ? "" : ", ") + what;
  };
  if (on_robot()) {
    add(odometry_->matched_writers() > 0,
        "no publisher of nav_msgs/msg/Odometry on " + odometry_->topic() + " (its robot)");
    add(cmd_vel_->matched_readers() > 0,
        "no subscriber of geometry_msgs/msg/Twist on " + cmd_vel_->topic() + " (its robot)");
  }
  if (wait_subscribers_) {
    for (const auto* writer : {pose_, reference_}) {
      add(writer->matched_readers() > 0,
          "no subscriber of geometry_msgs/msg/PoseStamped on " + writer->topic());
    }
  }
  return missing;
}

void Ros2Agent::command(const core::VelocityCommand& command) {
  ros2::TwistMsg twist;
  twist.linear = {command.linear.x(), command.linear.y(), 0.0};
  twist.angular = {0.0, 0.0, command.angular};
  cmd_vel_->write(twist);
  moving_ = !command.linear.isZero(0.0) || command.angular != 0.0;
}

void Ros2Agent::stop() {
  if (!on_robot() || !moving_) return;
  command(core::VelocityCommand{});
  // The process may leave the domain next: the robot must have the stop first (beside a CPU hog
  // the robot's last command was once the moving one).
  if (!cmd_vel_->wait_for_acknowledgments(std::chrono::milliseconds(1000))) {
    spdlog::warn("agent {}: the stop command on {} was not acknowledged within 1 s", id_,
                 cmd_vel_->topic());
  }
}

idl::Rejection Ros2Agent::take(const ros2::OdometryMsg& msg) {
  if (auto why = idl::reject_reason(msg, id_)) return why;
  const auto [kept, fresh] = kept_.emplace(msg.header.stamp, msg);
  if (!fresh) {
    if (same_pose(kept->second.pose, msg.pose)) return std::nullopt;  // a repeat
    return "a second Odometry stamped " + ros2::describe(msg.header.stamp) +
           " with another pose (kept the first)";
  }
  if (kept_.size() > kKeptOdometry) kept_.erase(kept_.begin());
  return std::nullopt;
}

const ros2::OdometryMsg* Ros2Agent::at(ros2::Time stamp) const {
  const auto it = kept_.find(stamp);
  return it == kept_.end() ? nullptr : &it->second;
}

const ros2::OdometryMsg* Ros2Agent::newest() const {
  return kept_.empty() ? nullptr : &kept_.rbegin()->second;
}

const std::string& Ros2Agent::odometry_topic() const { return odometry_->topic(); }

std::string Ros2Agent::traffic() const {
  std::string text;
  for (const idl::Ros2Traffic& t : ros_.traffic()) {
    text += fmt::format("{}{}: {} sent, {} received", text.empty() ? "" : "; ", t.topic, t.sent,
                        t.received);
  }
  return text;
}

}  // namespace otaform::agent
