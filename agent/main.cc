// otaform-agent --scenario FILE --id I [--rejoin]: one agent of the swarm.
#include <CLI/CLI.hpp>

#include "agent/agent_node.h"
#include "runtime/process_options.h"

int main(int argc, char** argv) {
  CLI::App app{"otaform-agent: one agent of an OTA formation over Fast DDS"};
  otaform::runtime::ProcessOptions options;
  int id = -1;
  bool rejoin = false;
  options.add_to(app);
  app.add_option("--id", id, "This agent's id, 0..n-1")->required();
  app.add_flag("--rejoin", rejoin,
               "Come back into the run in progress in place of this agent's lost process, from "
               "the state it last reported (the deployment runs with --on-fault continue)");
  if (const auto code = otaform::runtime::parse_command_line(app, argc, argv)) return *code;
  const std::string name = "agent-" + std::to_string(id);
  otaform::runtime::setup_logging(name, options.log_level);
  otaform::runtime::install_signal_handlers();
  return otaform::runtime::guarded_main(name, [&] {
    otaform::agent::AgentNode node(options, id, rejoin);
    return node.run();
  });
}
