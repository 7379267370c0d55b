// otaform-agent --scenario FILE --id I [--rejoin] [--ros2 NS [--ros2-odometry]]: one agent of
// the swarm.
#include <CLI/CLI.hpp>

#include "agent/agent_node.h"
#include "runtime/process_options.h"
#include "runtime/ros2_options.h"

int main(int argc, char** argv) {
  CLI::App app{"otaform-agent: one agent of an OTA formation over Fast DDS"};
  otaform::runtime::ProcessOptions options;
  otaform::runtime::Ros2Options ros2;
  int id = -1;
  bool rejoin = false;
  bool on_robot = false;
  options.add_to(app);
  app.add_option("--id", id, "This agent's id, 0..n-1")->required();
  app.add_flag("--rejoin", rejoin,
               "Come back into the run in progress in place of this agent's lost process, from "
               "the state it last reported (the deployment runs with --on-fault continue)");
  CLI::Option* ros2_option = ros2.add_to(app);
  app.add_flag("--ros2-odometry", on_robot,
               "Drive a ROS 2 robot: take this agent's position from its nav_msgs/Odometry on "
               "rt/NAMESPACE/agent_<id>/odom and send it the law's velocity commands on "
               ".../cmd_vel (geometry_msgs/Twist) instead of integrating the model "
               "(docs/ros2.md)")
      ->needs(ros2_option);
  ros2.add_odometry_to(app, ros2_option);
  if (const auto code = otaform::runtime::parse_command_line(app, argc, argv)) return *code;
  if (const auto code = otaform::runtime::resolve_ros2(app, ros2, options)) return *code;
  const std::string name = "agent-" + std::to_string(id);
  otaform::runtime::setup_logging(name, options.log_level);
  otaform::runtime::install_signal_handlers();
  return otaform::runtime::guarded_main(name, [&] {
    otaform::agent::AgentNode node(options, id, rejoin, ros2, on_robot);
    return node.run();
  });
}
