// otaform-agent --scenario FILE --id I [--rejoin] [--ros2 NS [--ros2-odometry]]: one agent of
// the swarm.
// otaform-agent --scenario FILE --ids 0-9,20 [--rejoin] [--ros2 NS [--ros2-odometry]]: several,
// in one process (one DDS participant), each with its own state, dynamics and streams.
#include <CLI/CLI.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "agent/agent_host.h"
#include "idl/agent_ids.h"
#include "idl/participant_options.h"
#include "runtime/process_options.h"
#include "runtime/ros2_options.h"

int main(int argc, char** argv) {
  CLI::App app{"otaform-agent: one agent (or several) of an OTA formation over Fast DDS"};
  otaform::runtime::ProcessOptions options;
  otaform::runtime::Ros2Options ros2;
  int id = -1;
  std::string ids_text;
  bool rejoin = false;
  bool on_robot = false;
  options.add_to(app);
  auto* one = app.add_option("--id", id, "This agent's id, 0..n-1");
  auto* several = app.add_option(
      "--ids", ids_text,
      "The agents this process hosts, ids and ranges (e.g. 0-9,20,30-39): one DDS participant for "
      "all of them, each with its own state and streams");
  one->excludes(several);
  app.add_flag("--rejoin", rejoin,
               "Come back into the run in progress in place of the lost process of these "
               "agents, from the state each last reported (the deployment runs with --on-fault "
               "continue)");
  CLI::Option* ros2_option = ros2.add_to(app);
  app.add_flag("--ros2-odometry", on_robot,
               "Drive ROS 2 robots: take each hosted agent's position from its nav_msgs/Odometry "
               "on rt/NAMESPACE/agent_<id>/odom and send it the law's velocity commands on "
               ".../cmd_vel (geometry_msgs/Twist) instead of integrating the model "
               "(docs/ros2.md)")
      ->needs(ros2_option);
  ros2.add_odometry_to(app, ros2_option);
  std::vector<int> ids;
  app.callback([&] {
    if (one->count() == 0 && several->count() == 0) {
      throw CLI::RequiredError("--id or --ids is required: the agent(s) this process runs",
                               CLI::ExitCodes::RequiredError);
    }
    try {
      ids = one->count() != 0 ? std::vector<int>{id}
                              : otaform::idl::parse_agent_ids(ids_text, "--ids");
    } catch (const std::invalid_argument& e) {
      throw CLI::ValidationError(e.what());
    }
    const std::string security =
        options.security.empty() ? otaform::idl::security_dir_from_env() : options.security;
    if (ids.size() > 1 && !security.empty()) {
      throw CLI::ValidationError(
          "--ids = " + ids_text + " with DDS Security (" + security +
          "): each agent authenticates as its own identity agent-<i>, and the channel and the "
          "orchestrator take an agent's broadcasts and reports only from that identity; expected "
          "one agent per secured process (--id I)");
    }
  });
  if (const auto code = otaform::runtime::parse_command_line(app, argc, argv)) return *code;
  if (const auto code = otaform::runtime::resolve_ros2(app, ros2, options)) return *code;
  const std::string name = otaform::idl::agents_process_name(ids);
  otaform::runtime::setup_logging(name, options.log_level);
  otaform::runtime::install_signal_handlers();
  return otaform::runtime::guarded_main(name, [&] {
    otaform::agent::AgentHost host(options, ids, rejoin, one->count() != 0 ? "--id" : "--ids", ros2,
                                   on_robot);
    return host.run();
  });
}
