// otaform-channel --scenario FILE [--rejoin]: the wireless multiple-access channel service.
#include <CLI/CLI.hpp>

#include "channel/channel_node.h"
#include "runtime/process_options.h"

int main(int argc, char** argv) {
  CLI::App app{"otaform-channel: the WMAC model as a Fast DDS service"};
  otaform::runtime::ProcessOptions options;
  bool rejoin = false;
  options.add_to(app);
  app.add_flag("--rejoin", rejoin,
               "Take over the run in progress from a lost channel service, at the first round it "
               "did not report, with the timeline events it reported (the deployment runs with "
               "--on-fault continue)");
  if (const auto code = otaform::runtime::parse_command_line(app, argc, argv)) return *code;
  otaform::runtime::setup_logging("channel", options.log_level);
  otaform::runtime::install_signal_handlers();
  return otaform::runtime::guarded_main("channel", [&] {
    otaform::channel::ChannelNode node(options, rejoin);
    return node.run();
  });
}
