// otaform-orchestrator --scenario FILE --out DIR: drives the clock and writes the metrics.
#include <CLI/CLI.hpp>

#include "orchestrator/orchestrator_node.h"
#include "runtime/process_options.h"

int main(int argc, char** argv) {
  CLI::App app{"otaform-orchestrator: the sampling clock and metrics of a distributed run"};
  otaform::runtime::ProcessOptions options;
  options.add_to(app);
  std::string out;
  otaform::runtime::ClockOptions clock;
  bool no_plots = false, no_progress = false;
  app.add_option("--out", out, "Output directory")->required();
  clock.add_to(app);
  app.add_flag("--no-plots", no_plots, "Skip the PNG figures");
  app.add_flag("--no-progress", no_progress, "No progress bar");
  if (const auto code = otaform::runtime::parse_command_line(app, argc, argv)) return *code;
  otaform::runtime::setup_logging("orchestrator", options.log_level);
  otaform::runtime::install_signal_handlers();
  return otaform::runtime::guarded_main("orchestrator", [&] {
    otaform::orchestrator::OrchestratorOptions o;
    o.out_dir = out;
    o.discovery_timeout = std::chrono::milliseconds(static_cast<long>(clock.discovery_timeout_s * 1000));
    o.round_timeout = std::chrono::milliseconds(static_cast<long>(clock.round_timeout_s * 1000));
    o.plots = !no_plots;
    o.real_time_factor = clock.real_time_factor;
    o.progress = !no_progress;
    otaform::orchestrator::OrchestratorNode node(options, o);
    return node.run();
  });
}
